"""Monitor.distance_jacobians: static distance gradients as numpy arrays (docs/jacobians.md)."""

import json
import os
import subprocess

import numpy as np
import pytest

import kinsweep
from conftest import DATA, PANDA_READY, panda_state

JUSTIN = DATA / "justin_like" / "justin_like.urdf"


def test_shapes_names_and_flags(monitor, panda):
    r = monitor.distance_jacobians(panda_state())
    pairs, n = len(panda.pairs), len(r["coordinates"])
    assert r["coordinates"][:7] == list(PANDA_READY)
    assert r["jacobian"].shape == (pairs, n) and r["jacobian"].dtype == np.float64
    assert r["distances"].shape == (pairs,) and r["defined"].dtype == np.bool_
    assert r["witness_a"].shape == r["witness_b"].shape == r["direction"].shape == (pairs, 3)
    assert r["defined"].sum() > pairs // 2
    assert len(r["status"]) == pairs
    for k in range(pairs):
        row = r["jacobian"][k]
        if r["defined"][k]:
            assert r["status"][k] == "defined"
            assert np.all(np.isfinite(row))
            assert np.isclose(np.linalg.norm(r["witness_a"][k] - r["witness_b"][k]), r["distances"][k], atol=1e-12)
        else:
            assert r["status"][k] != "defined" and np.all(np.isnan(row))


def test_matches_central_differences(monitor):
    rng = np.random.default_rng(4)
    q0 = np.array(list(PANDA_READY.values()) + [0.02])
    q0[:7] += rng.uniform(-0.3, 0.3, 7)
    r = monitor.distance_jacobians(q=q0)
    h = 1e-5
    checked = 0
    for k in range(len(q0)):
        e = np.zeros_like(q0)
        e[k] = h
        up, down = monitor.distance_jacobians(q=q0 + e), monitor.distance_jacobians(q=q0 - e)
        ok = r["defined"] & up["defined"] & down["defined"]
        fd = (up["distances"] - down["distances"]) / (2 * h)
        g = r["jacobian"][:, k]
        err = np.abs(g - fd)[ok] / np.maximum.reduce([np.abs(g[ok]), np.abs(fd[ok]), np.full(ok.sum(), 1e-3)])
        assert err.max() <= 1e-6, (k, err.max())
        checked += ok.sum()
    assert checked > 0.9 * len(q0) * r["defined"].sum()


def test_state_and_q_agree(monitor):
    q = np.array(list(PANDA_READY.values()) + [0.02])
    state = {"joints": {name: {"position": x} for name, x in PANDA_READY.items()}}
    state["joints"]["panda_finger_joint1"] = {"interval": [0.0, 0.04]}  # its midpoint
    a, b = monitor.distance_jacobians(state), monitor.distance_jacobians(q=q)
    np.testing.assert_array_equal(a["defined"], b["defined"])
    np.testing.assert_allclose(a["jacobian"][a["defined"]], b["jacobian"][b["defined"]], rtol=1e-12, atol=1e-15)


def test_refined_pairs_follow_the_cycle(monitor):
    monitor.cycle(panda_state(), refine_below=0.05)
    refined = monitor.distance_jacobians(refined=True)
    every = monitor.distance_jacobians()
    assert "not_computed" in refined["status"]
    assert refined["defined"].sum() < every["defined"].sum()


def test_planar_base_coordinates():
    monitor = kinsweep.Monitor(kinsweep.load_model(JUSTIN))
    r = monitor.distance_jacobians({"joints": {"vehicle": {"pose": [0.3, -0.2, 0.4]}}})
    names = r["coordinates"]
    assert {"vehicle.x", "vehicle.y", "vehicle.theta"} <= set(names)
    x = names.index("vehicle.x")
    # Some pair of a robot body and the room moves with the base.
    assert np.any(np.abs(r["jacobian"][r["defined"], x]) > 1e-3)


def test_nan_names_the_joint_and_wrong_shape(monitor):
    q = np.array(list(PANDA_READY.values()) + [0.02])
    q[2] = np.nan
    with pytest.raises(kinsweep.Error, match="joint 'panda_joint3': NaN or infinite value"):
        monitor.distance_jacobians(q=q)
    with pytest.raises(kinsweep.Error, match=r"expected shape \(8,\)"):
        monitor.distance_jacobians(q=np.zeros(3))


@pytest.mark.skipif("KINSWEEP_CLI" not in os.environ, reason="the kinsweep executable is not built")
def test_cli_reports_the_same_gradients(monitor, tmp_path):
    state = panda_state()
    path = tmp_path / "state.json"
    path.write_text(json.dumps(state))
    args = [os.environ["KINSWEEP_CLI"], "sweep", str(DATA / "panda" / "panda.urdf"), "--srdf",
            str(DATA / "panda" / "panda.srdf"), "--state", str(path), "--json"]
    out = subprocess.run(args + ["--jacobians"], capture_output=True, text=True)
    plain = subprocess.run(args, capture_output=True, text=True)
    assert out.returncode == plain.returncode and out.returncode in (0, 3), out.stderr
    doc = json.loads(out.stdout)
    # The rest of the document is plain sweep --json's.
    rest = json.loads(out.stdout)
    for entry in rest["pairs"]:
        for key in ("static_distance", "jacobian_status", "jacobian", "swept_jacobian_status",
                    "swept_distance_is_cycle", "swept_jacobian"):
            del entry[key]
    assert rest == json.loads(plain.stdout)
    monitor.cycle(state)
    r = monitor.distance_jacobians(refined=True)
    names = r["coordinates"]
    for k, entry in enumerate(doc["pairs"]):
        assert entry["jacobian_status"] == r["status"][k]
        if entry["jacobian"] is None:
            continue
        assert entry["static_distance"] == pytest.approx(r["distances"][k], abs=1e-12)
        for name, value in entry["jacobian"].items():
            assert value == pytest.approx(r["jacobian"][k, names.index(name)], abs=1e-12)
    # The swept gradients, of a state in which every joint moves: the same as the binding's.
    moving = moving_panda_state(np.linspace(-0.3, 0.3, 7))
    path.write_text(json.dumps(moving))
    out = subprocess.run(args + ["--jacobians"], capture_output=True, text=True)
    assert out.returncode in (0, 3), out.stderr
    doc = json.loads(out.stdout)
    monitor.cycle(moving)
    swept = monitor.swept_distance_jacobians()
    defined = 0
    for k, entry in enumerate(doc["pairs"]):
        assert entry["swept_jacobian_status"] == swept["status"][k]
        if entry["swept_jacobian"] is None:
            continue
        defined += 1
        for part, key in (("position", "d_position"), ("velocity", "d_velocity")):
            for name, value in entry["swept_jacobian"][part].items():
                assert value == pytest.approx(swept[key][k, swept["inputs"].index(name)], abs=1e-12)
    assert defined >= 5  # 8: the pairs the CLI's cycle refines that have a gradient


def moving_panda_state(velocities):
    joints = {name: {"position": q, "velocity": v} for (name, q), v in zip(PANDA_READY.items(), velocities)}
    joints["panda_finger_joint1"] = {"position": 0.02, "velocity": 0.01}
    return {"joints": joints}


def test_swept_jacobians_match_differences_of_the_cycle(monitor, panda):
    rng = np.random.default_rng(5)
    v0 = rng.uniform(-0.4, 0.4, 7)
    monitor.cycle(moving_panda_state(v0))
    r = monitor.swept_distance_jacobians()
    pairs, n = len(panda.pairs), len(r["inputs"])
    assert r["d_position"].shape == r["d_velocity"].shape == (pairs, n)
    assert r["inputs"][:7] == list(PANDA_READY)
    assert len(r["status"]) == pairs and r["defined"].sum() > pairs // 2
    for k in range(pairs):
        assert np.all(np.isfinite(r["d_velocity"][k])) == bool(r["defined"][k])
    # ∂d/∂v of joint 4 against central differences of the cycle's swept distances.
    h = 1e-5
    d = []
    for sign in (1, -1):
        v = v0.copy()
        v[3] += sign * h
        monitor.cycle(moving_panda_state(v))
        d.append(monitor.swept_distance_jacobians()["distances"])
    fd = (d[0] - d[1]) / (2 * h)
    rows = r["defined"] & r["is_cycle_distance"]
    assert rows.sum() > 10
    np.testing.assert_allclose(r["d_velocity"][rows, 3], fd[rows], rtol=1e-5, atol=1e-8)
    assert np.any(np.abs(fd[rows]) > 1e-4)  # the joint moves some of them
