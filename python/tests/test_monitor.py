"""Monitor: states from dicts and arrays, the cycle, its pair table and the volumes."""

import math
import threading

import numpy as np
import pytest

import kinsweep
from conftest import PANDA_READY, panda_state


def test_cycle_verdict_and_pair_table(panda, monitor):
    monitor.set_state(panda_state())
    r = monitor.cycle()
    assert r.verdict == "safe" and r.stop is False and r.error is None
    assert len(r.pairs) == len(panda.pairs) == r.pairs_converged + r.pairs_bounded
    assert r.distances.shape == (len(panda.pairs),)
    assert r.min_distance == pytest.approx(r.distances.min())
    assert r.min_distance > panda.safety_distance
    closest = r.pairs[r.closest_pair]
    assert (closest["a"], closest["b"], closest["distance"]) == (r.closest["a"], r.closest["b"], r.min_distance)
    for entry, (a, b, frame), d in zip(r.pairs, panda.pairs, r.distances):
        assert (entry["a"], entry["b"], entry["frame"]) == (a, b, frame)
        assert entry["distance"] == d >= 0
        for key in ("witness_a", "witness_b", "direction"):
            assert entry[key].shape == (3,) and entry[key].dtype == np.float64
        assert entry["status"] in ("converged", "overlap", "iteration_limit", "lower_bound_only")
        assert entry["lower_bound_only"] == (entry["status"] in ("iteration_limit", "lower_bound_only"))
        if entry["status"] == "converged":
            # Witnesses lie on the two SSCH surfaces: their gap is the distance.
            gap = np.linalg.norm(entry["witness_b"] - entry["witness_a"])
            assert gap == pytest.approx(entry["distance"], abs=1e-9)


def test_a_result_is_a_snapshot(monitor):
    r1 = monitor.cycle(panda_state(0.4))
    d1 = r1.distances.copy()
    monitor.cycle(panda_state(3.0))
    np.testing.assert_array_equal(r1.distances, d1)


def test_faster_motion_sweeps_more(monitor):
    slow = monitor.cycle(panda_state(0.1)).distances.copy()
    fast = monitor.cycle(panda_state(2.0)).distances.copy()
    assert np.all(fast <= slow + 1e-12)
    assert fast.sum() < slow.sum()


def test_collision_gives_stop(monitor):
    # Shoulder, elbow and wrist over their whole ranges: the hand reaches the arm.
    r = monitor.cycle({"joints": {"panda_joint2": {"interval": [-1.76, 1.76]},
                                  "panda_joint4": {"interval": [-3.07, -0.07]},
                                  "panda_joint6": {"interval": [-0.017, 3.75]}}})
    assert r.verdict == "stop" and r.stop and r.error is None
    assert r.min_distance <= monitor.model.safety_distance


def test_volumes_as_numpy(panda, monitor):
    with pytest.raises(kinsweep.Error, match="no cycle"):
        monitor.volumes("panda_link7")
    monitor.cycle(panda_state())
    volumes = monitor.volumes("panda_link7")
    # From the body's own link down to the root, one volume per frame on the way.
    assert [f for f, _, _ in volumes] == [f"panda_link{k}" for k in range(7, -1, -1)]
    for frame, radius, points in volumes:
        assert points.ndim == 2 and points.shape[1] == 3 and 1 <= points.shape[0] <= 64
        assert points.dtype == np.float64 and radius >= 0
    np.testing.assert_array_equal(monitor.volumes(panda.bodies.index("panda_link7"))[0][2], volumes[0][2])
    radius, points = monitor.volume("panda_link7")
    np.testing.assert_array_equal(points, volumes[-1][2])
    assert radius == volumes[-1][1]
    radius, points = monitor.volume("panda_link7", frame="panda_link3")
    np.testing.assert_array_equal(points, volumes[4][2])
    with pytest.raises(kinsweep.Error, match="panda_hand"):
        monitor.volume("panda_link7", frame="panda_hand")
    with pytest.raises(kinsweep.Error, match="nope"):
        monitor.volumes("nope")


def test_max_points_per_volume(panda):
    m = kinsweep.Monitor(panda, max_points_per_volume=8)
    m.cycle(panda_state())
    assert all(p.shape[0] <= 8 for _, _, p in m.volumes("panda_hand")[1:])
    with pytest.raises(kinsweep.Error, match="max_points_per_volume"):
        kinsweep.Monitor(panda, max_points_per_volume=2)


def test_set_arrays_equals_set_state(panda):
    names = list(PANDA_READY)
    q = np.array(list(PANDA_READY.values()))
    v = np.zeros(len(names))
    v[1] = 0.4
    a = kinsweep.Monitor(panda)
    a.set_arrays(names + ["panda_finger_joint1"], intervals=np.vstack([np.c_[q, q], [[0.0, 0.04]]]))
    b = kinsweep.Monitor(panda)
    b.set_state({"joints": {n: {"interval": [x, x]} for n, x in zip(names, q)} |
                 {"panda_finger_joint1": {"interval": [0.0, 0.04]}}})
    np.testing.assert_array_equal(a.cycle().distances, b.cycle().distances)

    a.set_arrays(names, positions=q, velocities=v)
    b.set_state({"joints": {n: {"position": x, "velocity": y} for n, x, y in zip(names, q, v)}})
    np.testing.assert_array_equal(a.cycle().distances, b.cycle().distances)
    # keep_others: only joint 2 changes.
    a.set_arrays(["panda_joint2"], positions=[-0.5], keep_others=True)
    state = {"joints": {n: {"position": x, "velocity": y} for n, x, y in zip(names, q, v)}}
    state["joints"]["panda_joint2"] = {"position": -0.5}
    b.set_state(state)
    np.testing.assert_array_equal(a.cycle().distances, b.cycle().distances)


def test_set_arrays_rejects_bad_names_and_shapes(monitor):
    with pytest.raises(kinsweep.Error, match="'elbow': unknown joint"):
        monitor.set_arrays(["elbow"], positions=[0.0])
    with pytest.raises(kinsweep.Error, match="shape"):
        monitor.set_arrays(["panda_joint1", "panda_joint2"], positions=[0.0])
    with pytest.raises(kinsweep.Error, match="shape"):
        monitor.set_arrays(["panda_joint1"], intervals=[0.0, 1.0])
    with pytest.raises(kinsweep.Error, match="not both"):
        monitor.set_arrays(["panda_joint1"], positions=[0.0], intervals=[[0.0, 1.0]])
    with pytest.raises(kinsweep.Error, match="given twice"):
        monitor.set_arrays(["panda_joint1", "panda_joint1"], positions=[0.0, 0.1])
    with pytest.raises(kinsweep.Error, match="panda_finger_joint2"):
        monitor.set_arrays(["panda_finger_joint2"], positions=[0.0])  # a mimic joint


@pytest.mark.parametrize("spec, key", [
    ({"position": math.nan}, "position"),
    ({"velocity": math.inf}, "velocity"),
    ({"interval": [0.5, 0.1]}, "interval"),
    ({"position": "fast"}, "position"),
    ({"speed": 1.0}, "speed"),
])
def test_set_state_raises_naming_joint_and_key(monitor, spec, key):
    monitor.cycle(panda_state())
    with pytest.raises(kinsweep.Error, match=f"joint 'panda_joint3'.*{key}"):
        monitor.set_state({"joints": {"panda_joint3": spec}})
    # Fail-safe: the old state is gone; every cycle stops with the message.
    r = monitor.cycle()
    assert r.verdict == "stop" and "panda_joint3" in r.error and r.pairs == []
    assert r.closest_pair is None and r.distances.shape == (0,)
    with pytest.raises(kinsweep.Error, match="invalid state"):
        monitor.sweep_json()
    monitor.set_state(panda_state())
    assert monitor.cycle().verdict == "safe"


def test_set_state_unknown_joint_and_types(monitor):
    with pytest.raises(kinsweep.Error, match="joint 'elbow': unknown joint"):
        monitor.set_state({"joints": {"elbow": {"position": 0.0}}})
    with pytest.raises(kinsweep.Error, match="unsupported value of type 'set'"):
        monitor.set_state({"joints": {"panda_joint1": {"interval": {0.0, 1.0}}}})
    # numpy values and tuples are accepted.
    monitor.set_state({"joints": {"panda_joint1": {"interval": np.array([0.0, 0.1])},
                                  "panda_joint2": {"position": np.float32(-0.785), "velocity": np.int64(0)},
                                  "panda_joint4": {"interval": (-2.4, -2.3)}}})


def test_nan_in_arrays_gives_stop_naming_the_joint(monitor):
    names = list(PANDA_READY)
    q = np.array(list(PANDA_READY.values()))
    q[3] = np.nan
    monitor.set_arrays(names, positions=q)  # values are checked by the cycle
    r = monitor.cycle()
    assert r.verdict == "stop" and r.stop
    assert r.error == "joint 'panda_joint4': NaN or infinite value"
    monitor.set_arrays(["panda_joint1"], intervals=[[0.3, 0.1]])
    assert "inverted interval" in monitor.cycle().error


def test_cycle_options(panda, monitor):
    monitor.set_state(panda_state())
    full = monitor.cycle()
    few = monitor.cycle(max_refinements=3)
    assert few.pairs_converged <= 3 and few.pairs_bounded >= len(panda.pairs) - 3
    # Lower bounds never exceed the exact distances.
    assert np.all(few.distances <= full.distances + 1e-12)
    assert few.verdict == "safe" or full.verdict == "stop" or few.min_distance <= panda.safety_distance


def test_threads(panda):
    # One monitor per thread; the GIL is released during cycle().
    results = {}

    def run(k):
        m = kinsweep.Monitor(panda)
        results[k] = [m.cycle(panda_state(0.1 * k)).min_distance for _ in range(50)]

    threads = [threading.Thread(target=run, args=(k,)) for k in range(1, 4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(1, 4):
        assert len(set(results[k])) == 1

    # A monitor shared by threads stays consistent (calls are serialised).
    shared = kinsweep.Monitor(panda)
    shared.set_state(panda_state())
    expected = shared.cycle().distances
    errors = []

    def hammer():
        for _ in range(50):
            r = shared.cycle()
            if not np.allclose(r.distances, expected, rtol=1e-9, atol=1e-12):
                errors.append(r)

    threads = [threading.Thread(target=hammer) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors


def test_cycle_releases_the_gil():
    # A pure-Python thread runs while cycle() is inside C++. With a switch interval far
    # longer than the whole loop below, the spinning thread cannot take the GIL from a
    # thread that holds it, so it advances during the loop only if cycle() releases it.
    # The loop runs for up to 1 s, so that a busy machine (ctest -j) still schedules the
    # thread in some cycle.
    import sys
    import time
    from pathlib import Path

    model = kinsweep.load_model(Path(__file__).resolve().parents[2] / "models" / "justin_like" / "justin_like.yaml")
    monitor = kinsweep.Monitor(model)
    monitor.set_state({"joints": {n: {"velocity": 0.3} for n, kind in model.inputs if kind == "one_dof"}})
    monitor.cycle()
    count, done = [0], [False]

    def spin():
        while not done[0]:
            count[0] += 1

    interval = sys.getswitchinterval()
    sys.setswitchinterval(2.0)
    thread = threading.Thread(target=spin)
    thread.start()
    try:
        before = count[0]
        deadline = time.monotonic() + 1.0  # well within the switch interval
        while time.monotonic() < deadline:
            monitor.cycle()
            if count[0] != before:
                break
        advanced = count[0] - before
    finally:
        done[0] = True
        thread.join()
        sys.setswitchinterval(interval)
    assert advanced > 0


def test_subdivision_raises_stopping_pairs_and_reports_them(monitor):
    # Fast enough to stop at the ready pose in one shot; subdivision of the stopping pairs'
    # joint intervals may clear them, never lowers a bound, and says what it did.
    state = panda_state(velocity=6.0)
    one = monitor.cycle(state)
    sub = monitor.cycle(state, subdivide=64, subdivide_cycle=-1)
    assert one.pairs_subdivided == 0 and one.subdivision_boxes == 0
    assert all(p["subdivision_boxes"] == 0 for p in one.pairs)
    if one.stop:
        assert sub.pairs_subdivided >= 1 and sub.subdivision_boxes >= sub.pairs_subdivided
    assert sum(p["subdivision_boxes"] for p in sub.pairs) == sub.subdivision_boxes
    assert np.all(sub.distances >= one.distances - 1e-12)
    assert sub.min_distance >= one.min_distance


def test_every_pair_keeps_the_verdict_and_never_lowers_a_distance(monitor):
    # every_pair goes on past the first pair that confirms 'stop': the same verdict, and
    # each pair's certified distance at least the real-time cycle's.
    state = panda_state(velocity=6.0)
    rt = monitor.cycle(state, subdivide=64, subdivide_cycle=-1)
    every = monitor.cycle(state, subdivide=64, subdivide_cycle=-1, every_pair=True)
    assert every.stop == rt.stop
    assert every.pairs_subdivided >= rt.pairs_subdivided
    assert np.all(every.distances >= rt.distances - 1e-12)


def test_verdict_only_keeps_the_verdict_with_certified_bounds(monitor):
    # verdict_only ends the refinement at the first pair that settles 'stop': the same
    # verdict, and every pair's bound at most the full cycle's exact distance.
    state = panda_state(velocity=6.0)
    full = monitor.cycle(state)
    fast = monitor.cycle(state, verdict_only=True)
    assert fast.stop == full.stop
    assert np.all(fast.distances <= full.distances + 1e-12)
