"""help() shows the docstrings of every public name."""

import pydoc

import kinsweep


def test_help_shows_docstrings():
    for obj, words in [
        (kinsweep, ["load_model", "Monitor", "braking_interval"]),
        (kinsweep.load_model, ["srdf", "revolute_op", "kinsweep.Error"]),
        (kinsweep.Monitor, ["set_state", "set_arrays", "cycle", "volumes", "sweep_json", "one Monitor per thread",
                            "GIL"]),
        (kinsweep.Monitor.set_arrays, ["positions", "intervals", "keep_others"]),
        (kinsweep.CycleResult, ["verdict", "min_distance", "witness_a", "lower_bound_only"]),
        (kinsweep.Model, ["bodies", "pairs", "safety_distance"]),
        (kinsweep.braking_interval, ["latency", "deceleration", "docs/braking.md"]),
        (kinsweep.vehicle_braking_intervals, ["omega", "alpha"]),
        (kinsweep.ssch_distance, ["witness_a", "status"]),
        (kinsweep.Error, ["joint"]),
    ]:
        text = pydoc.render_doc(obj, renderer=pydoc.plaintext)
        for w in words:
            assert w in text, (obj, w)
    assert issubclass(kinsweep.Error, ValueError)
    assert kinsweep.Monitor.__module__ == "kinsweep"
