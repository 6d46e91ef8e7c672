"""kinsweep: real-time, conservative continuous collision detection for kinematic trees.

Every cycle, kinsweep bounds everything each body of a robot can sweep until
standstill (braking from the current velocity, latency and measurement uncertainty)
and checks the exact distances between these swept volumes: the verdict is 'stop'
when any distance falls to the safety distance.

    import kinsweep
    model = kinsweep.load_model("panda.urdf", srdf="panda.srdf")
    monitor = kinsweep.Monitor(model)
    monitor.set_state({"joints": {"panda_joint2": {"position": 0.3, "velocity": 1.0}}})
    result = monitor.cycle()
    if result.stop:
        brake_now()

Units: metres, radians, seconds. Every invalid input raises kinsweep.Error (a
ValueError) with the message the command line prints. See docs/python.md.
"""

try:
    from ._version import __version__
    from ._kinsweep import (
        CycleResult,
        Error,
        Model,
        Monitor,
        braking_interval,
        fit_ssch,
        generate_collision_matrix,
        load_model,
        ssch_distance,
        vehicle_braking_intervals,
        write_srdf,
    )
except ImportError as e:  # pragma: no cover - only without a build
    raise ImportError(
        "kinsweep: the compiled module kinsweep._kinsweep was not found next to "
        f"{__file__}. Build the target kinsweep_python and import the package from the "
        "build tree (PYTHONPATH=build/python), see docs/python.md."
    ) from e

Error.__doc__ = """Invalid input: malformed files, unknown names, NaN or infinite values,
inverted intervals. The message names the file, joint or key, as the command line does."""

# Public names read as kinsweep.X (help(), repr, tracebacks).
for _obj in (CycleResult, Error, Model, Monitor, braking_interval, fit_ssch, load_model, ssch_distance,
             vehicle_braking_intervals):
    try:
        _obj.__module__ = __name__
    except (AttributeError, TypeError):
        pass
del _obj

__all__ = [
    "CycleResult",
    "Error",
    "Model",
    "Monitor",
    "braking_interval",
    "fit_ssch",
    "load_model",
    "ssch_distance",
    "vehicle_braking_intervals",
]
