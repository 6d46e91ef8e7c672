"""Monitor.speed_scale: the certified fraction of the velocities (docs/speed-scaling.md)."""

import json
import math
import os
import subprocess

import pytest

import kinsweep
from conftest import PANDA_SRDF, PANDA_URDF, panda_state


def scaled(state, scale):
    joints = {name: dict(spec) for name, spec in state["joints"].items()}
    for spec in joints.values():
        if "velocity" in spec:
            spec["velocity"] *= scale
    return {"joints": joints}


def test_safe_state_keeps_full_speed_in_one_cycle(monitor):
    r = monitor.speed_scale(panda_state(0.4))
    assert r == {"scale": 1.0, "verdict": "safe", "stop": False, "cycles": 1, "full_cycles": 1, "pair_checks": 0,
                 "ramp": True, "out_of_budget": False, "min_distance": r["min_distance"], "error": None}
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


@pytest.mark.skipif(not os.environ.get("KINSWEEP_CLI"), reason="KINSWEEP_CLI (path of the kinsweep binary) not set")
def test_cli_reports_the_same_scale(monitor, tmp_path):
    state = panda_state(4.0)
    state_file = tmp_path / "state.json"
    state_file.write_text(json.dumps(state))
    common = [str(PANDA_URDF), "--srdf", str(PANDA_SRDF), "--state", str(state_file), "--speed-scale"]
    ours = monitor.speed_scale(state)
    run = subprocess.run([os.environ["KINSWEEP_CLI"], "sweep", *common, "--json"], capture_output=True, text=True,
                         timeout=60)
    assert run.returncode == 3, run.stderr  # the full cycle stops
    doc = json.loads(run.stdout)
    assert doc["stop"] is True
    assert doc["speed_scale"]["scale"] == ours["scale"] and doc["speed_scale"]["cycles"] == ours["cycles"]
    assert doc["speed_scale"]["stop"] is False and doc["speed_scale"]["out_of_budget"] is False
    run = subprocess.run([os.environ["KINSWEEP_CLI"], "check", *common], capture_output=True, text=True, timeout=60)
    assert doc["speed_scale"]["pair_checks"] == ours["pair_checks"] and doc["speed_scale"]["ramp"] is ours["ramp"]
    assert (f"speed scale: {ours['scale']:.4f} of the velocities certified SAFE, and every slower speed "
            f"({ours['cycles']} cycles: {ours['full_cycles']} full, {ours['pair_checks']} pair checks") in run.stdout
    assert run.stdout.rstrip().endswith("verdict: STOP")


def test_verdict_only_cycles_find_the_same_scale(monitor):
    state = panda_state(4.0)
    monitor.reset_speed_scale()
    plain = monitor.speed_scale(state)
    monitor.reset_speed_scale()
    fast = monitor.speed_scale(state, verdict_only=True)
    assert (fast["scale"], fast["cycles"], fast["verdict"]) == (plain["scale"], plain["cycles"], plain["verdict"])


def test_ramp_checks_pairs_alone_and_full_cycles_do_not(monitor):
    state = panda_state(4.0)
    monitor.reset_speed_scale()
    ramp = monitor.speed_scale(state)
    monitor.reset_speed_scale()
    full = monitor.speed_scale(state, ramp=False)
    assert ramp["ramp"] and not full["ramp"]
    assert full["full_cycles"] == full["cycles"] and full["pair_checks"] == 0
    assert ramp["full_cycles"] < full["full_cycles"] and ramp["pair_checks"] > 0
    assert ramp["verdict"] == full["verdict"] == "safe"
    for r in (ramp, full):
        assert monitor.cycle(scaled(state, r["scale"])).verdict == "safe"
    # The ramp's λ holds for every slower speed.
    for fraction in (0.0, 0.25, 0.5):
        assert monitor.cycle(scaled(state, fraction * ramp["scale"])).verdict == "safe"
