"""Monitor.speed_scale: the certified fraction of the velocities (docs/speed-scaling.md)."""

import math

import pytest

import kinsweep
from conftest import panda_state


def scaled(state, scale):
    joints = {name: dict(spec) for name, spec in state["joints"].items()}
    for spec in joints.values():
        if "velocity" in spec:
            spec["velocity"] *= scale
    return {"joints": joints}


def test_safe_state_keeps_full_speed_in_one_cycle(monitor):
    r = monitor.speed_scale(panda_state(0.4))
    assert r == {"scale": 1.0, "verdict": "safe", "stop": False, "cycles": 1, "out_of_budget": False,
                 "min_distance": r["min_distance"], "error": None}
    assert r["min_distance"] > monitor.model.safety_distance


def test_returned_scale_is_certified_by_its_own_cycle(monitor):
    state = panda_state(4.0)
    assert monitor.cycle(state).verdict == "stop"
    r = monitor.speed_scale(state)
    assert r["verdict"] == "safe" and 0.0 < r["scale"] < 1.0
    assert 1 < r["cycles"] <= 8
    assert monitor.cycle(scaled(state, r["scale"])).verdict == "safe"


def test_warm_start_and_reset(monitor):
    state = panda_state(4.0)
    cold = monitor.speed_scale(state)
    warm = monitor.speed_scale(state)
    assert warm["scale"] == cold["scale"] and warm["cycles"] < cold["cycles"]
    monitor.reset_speed_scale()
    again = monitor.speed_scale(state)
    assert (again["scale"], again["cycles"]) == (cold["scale"], cold["cycles"])


def test_cycle_budget_is_respected(monitor):
    r = monitor.speed_scale(panda_state(8.0), max_cycles=3, tolerance=0.0)
    assert r["cycles"] == 3 and r["out_of_budget"]


def test_nothing_certified_stops(monitor):
    # Whole-range intervals reach the arm at every λ: they carry no velocity to scale.
    state = {"joints": {"panda_joint2": {"interval": [-1.76, 1.76]},
                        "panda_joint4": {"interval": [-3.07, -0.07]},
                        "panda_joint6": {"interval": [-0.017, 3.75]}}}
    r = monitor.speed_scale(state)
    assert r["verdict"] == "stop" and r["stop"] and r["scale"] == 0.0 and r["error"] is None
    assert r["cycles"] == 1  # no velocity: λ changes nothing


def test_nan_velocity_stops_naming_the_joint(monitor):
    monitor.set_arrays(["panda_joint2"], positions=[0.0], velocities=[math.nan])
    r = monitor.speed_scale()
    assert r["verdict"] == "stop" and r["scale"] == 0.0
    assert r["error"] == "joint 'panda_joint2': NaN or infinite value"


def test_volumes_need_a_cycle_after_the_search(monitor):
    monitor.speed_scale(panda_state(4.0))
    with pytest.raises(kinsweep.Error):
        monitor.volumes("panda_link3")
    monitor.cycle()
    assert monitor.volumes("panda_link3")
