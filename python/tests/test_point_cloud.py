"""Monitor.set_point_cloud: sensed points checked every cycle, read without a copy."""

import math
import os
from pathlib import Path

import numpy as np
import pytest

import kinsweep
from conftest import panda_state

SOURCE = Path(__file__).resolve().parents[2]
JUSTIN = SOURCE / "models" / "justin_like" / "justin_like.yaml"
ARMS_FORWARD = {"joints": {"left_arm_j1": {"interval": [1.2, 1.2]}, "right_arm_j1": {"interval": [1.2, 1.2]}}}


@pytest.fixture(scope="module")
def justin():
    return kinsweep.load_model(JUSTIN)


@pytest.fixture()
def justin_monitor(justin):
    m = kinsweep.Monitor(justin)
    m.set_state(ARMS_FORWARD)
    return m


def test_far_cloud_is_safe_near_cloud_stops(justin_monitor):
    far = np.array([[0.0, 0.0, 3.5], [0.5, 0.5, 3.2], [math.nan, 0.0, 0.0]])
    justin_monitor.set_point_cloud(far)  # root frame, identity pose
    r = justin_monitor.cycle()
    assert r.verdict == "safe" and r.error is None
    info = justin_monitor.point_cloud_info()
    assert info["frame"] == info["check_frame"] == "world"
    assert len(r.cloud_pairs) == len(info["checked_bodies"]) > 0
    for p in r.cloud_pairs:
        assert p["frame"] == "world" and p["distance"] > 0.5 and not p["lower_bound_only"]
        assert p["witness_body"].shape == (3,) and p["witness_cloud"].shape == (3,)
    assert r.cloud_min_distance == pytest.approx(min(p["distance"] for p in r.cloud_pairs))
    env = justin_monitor.sweep_json()["environment"]
    assert env["points_in"] == 3 and env["non_finite"] == 1 and env["points_used"] == 2

    # Above the head, moving at 2 m/s for 0.5 s: within reach.
    justin_monitor.set_point_cloud(np.array([[0.0, 0.0, 2.6]]), speed=2.0, age=0.5)
    r = justin_monitor.cycle()
    assert r.verdict == "stop" and r.error is None
    assert r.cloud_min_distance <= justin_monitor.model.safety_distance
    justin_monitor.clear_point_cloud()
    assert justin_monitor.cycle().cloud_pairs == []


def test_head_sensor_is_checked_below_the_base(justin_monitor):
    pose = np.eye(4)
    pose[:3, 3] = [0.1, 0.0, 0.05]
    justin_monitor.set_point_cloud(np.array([[5.0, 0.0, 0.0]]), frame="head", pose=pose)
    info = justin_monitor.point_cloud_info()
    assert info["frame"] == "head" and info["check_frame"] == "vehicle/orientation"
    r = justin_monitor.cycle()
    assert all(p["frame"] == "vehicle/orientation" for p in r.cloud_pairs)


def test_points_are_read_in_place_and_other_layouts_refused(justin_monitor):
    pts = np.zeros((4, 3))
    pts[:, 2] = 4.0
    justin_monitor.set_point_cloud(pts)
    with pytest.raises(kinsweep.Error, match="float64"):
        justin_monitor.set_point_cloud(pts.astype(np.float32))
    with pytest.raises(kinsweep.Error, match=r"\(N, 3\)"):
        justin_monitor.set_point_cloud(np.zeros((4, 2)))
    with pytest.raises(kinsweep.Error, match="C-contiguous"):
        justin_monitor.set_point_cloud(np.asfortranarray(np.zeros((4, 3))))
    with pytest.raises(kinsweep.Error, match="no_such_link"):
        justin_monitor.set_point_cloud(pts, frame="no_such_link")
    bad = np.eye(4)
    bad[0, 3] = math.nan
    with pytest.raises(kinsweep.Error, match="pose"):
        justin_monitor.set_point_cloud(pts, pose=bad)


def test_moving_obstacles_need_a_stop_time(justin_monitor):
    # Intervals have no velocity: with a moving obstacle the cycle needs a horizon.
    justin_monitor.set_state({"joints": {"left_arm_j1": {"interval": [1.1, 1.3]},
                                         "right_arm_j1": {"interval": [1.2, 1.2]}}})
    justin_monitor.set_point_cloud(np.array([[0.0, 0.0, 4.0]]), speed=1.6)
    r = justin_monitor.cycle()
    assert r.verdict == "stop" and "horizon" in r.error
    justin_monitor.set_point_cloud(np.array([[0.0, 0.0, 4.0]]), speed=1.6, horizon=0.2)
    r = justin_monitor.cycle()
    assert r.verdict == "safe" and r.error is None
    assert r.cloud_pairs[0]["inflation"] == pytest.approx(1.6 * 0.2)


def test_stale_cloud_stops(justin_monitor):
    justin_monitor.set_point_cloud(np.array([[0.0, 0.0, 4.0]]), capture_time=10.0, max_age=0.1)
    assert justin_monitor.cycle(now=10.05).verdict == "safe"
    r = justin_monitor.cycle(now=10.5)
    assert r.verdict == "stop" and "older" in r.error


def test_tracked_objects_take_part_in_the_verdict(panda, monitor):
    monitor.set_state(panda_state())
    assert monitor.cycle().verdict == "safe"
    far = {"name": "person", "points": [[3.0, 0.0, 0.0], [3.0, 0.0, 1.7]], "radius": 0.25}
    monitor.set_tracked_objects([far], age=0.0)
    r = monitor.cycle()
    assert r.verdict == "safe" and r.error is None
    assert {p["object"] for p in r.tracked_pairs} == {"person"}
    assert r.tracked_min_distance == pytest.approx(min(p["distance"] for p in r.tracked_pairs))
    assert r.tracked_min_distance > 1.0
    # Walking towards the robot at 1.6 m/s, seen 1.5 s ago: it may be at the robot now.
    # The fingers are given as an interval: a moving object needs their stop time.
    monitor.set_tracked_objects([dict(far, velocity=[-1.6, 0.0, 0.0])], age=1.5)
    r = monitor.cycle()
    assert r.verdict == "stop" and "horizon" in r.error
    monitor.set_tracked_objects([dict(far, velocity=[-1.6, 0.0, 0.0])], age=1.5, horizon=0.1)
    r = monitor.cycle()
    assert r.verdict == "stop" and r.error is None and r.tracked_min_distance <= panda.safety_distance
    monitor.clear_tracked_objects()
    assert monitor.cycle().verdict == "safe" and monitor.cycle().tracked_pairs == []


def test_tracked_object_errors_name_the_field(monitor):
    monitor.set_state(panda_state())
    with pytest.raises(kinsweep.Error, match=r"objects\[0\].points"):
        monitor.set_tracked_objects([{"points": [[np.nan, 0, 0]]}])
    with pytest.raises(kinsweep.Error, match="unknown key 'speed'"):
        monitor.set_tracked_objects([{"points": [[1, 0, 0]], "speed": 1.0}])
    with pytest.raises(kinsweep.Error, match="objects\\[1\\]: 'points' is missing"):
        monitor.set_tracked_objects([{"points": [[1, 0, 0]]}, {"radius": 0.1}])
    with pytest.raises(kinsweep.Error, match="radius"):
        monitor.set_tracked_objects([{"points": [[1, 0, 0]], "radius": -1.0}])
