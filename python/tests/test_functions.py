"""braking_interval, vehicle_braking_intervals and ssch_distance against known values."""

import math

import numpy as np
import pytest

import kinsweep

TIGHT = 1e-14


def test_braking_interval_closed_form():
    # a = 4/2 = 2: D = v·L + v²/(2a) = 2·0.1 + 4/4 = 1.2 (docs/braking.md).
    lo, hi = kinsweep.braking_interval(0.0, 2.0, latency=0.1, deceleration=4.0, safety_factor=2.0)
    assert lo == 0.0 and hi == pytest.approx(1.2, abs=TIGHT) and hi >= 1.2
    lo, hi = kinsweep.braking_interval(0.0, -2.0, latency=0.1, deceleration=4.0, safety_factor=2.0)
    assert lo == pytest.approx(-1.2, abs=TIGHT) and hi == 0.0
    # At rest and exact: the point itself.
    assert kinsweep.braking_interval(0.7, 0.0, latency=0.1, deceleration=4.0) == (0.7, 0.7)
    lo, hi = kinsweep.braking_interval(0.7, 0.0, position_uncertainty=0.01)
    assert lo <= 0.69 and lo == pytest.approx(0.69, abs=TIGHT) and hi >= 0.71
    # Latency acceleration 2 over 0.5 s from 1 m/s: 0.75 + 2²/2 = 2.75.
    lo, hi = kinsweep.braking_interval(0.0, 1.0, latency=0.5, latency_acceleration=2.0)
    assert (lo, hi) == (0.0, pytest.approx(2.75, abs=TIGHT))
    # Velocity uncertainty: 1 ± 0.5 m/s, a = 1: from -0 to 1.5²/2.
    lo, hi = kinsweep.braking_interval(0.0, 1.0, velocity_uncertainty=0.5)
    assert lo == 0.0 and hi == pytest.approx(1.125, abs=TIGHT)


def test_braking_interval_limits():
    free = kinsweep.braking_interval(1.0, 2.0, latency=0.02, deceleration=4.0)
    clipped = kinsweep.braking_interval(1.0, 2.0, latency=0.02, deceleration=4.0, limits=(-1.5, 1.5))
    assert clipped == (free[0], 1.5)
    assert kinsweep.braking_interval(0.0, 1.0, limits=[0.0, 0.0]) == (0.0, 0.0)


@pytest.mark.parametrize("kwargs, name", [
    (dict(q=math.nan, v=0.0), "position"),
    (dict(q=0.0, v=math.inf), "velocity"),
    (dict(q=0.0, v=0.0, latency=-1e-3), "latency"),
    (dict(q=0.0, v=0.0, deceleration=0.0), "deceleration"),
    (dict(q=0.0, v=0.0, safety_factor=0.5), "safety_factor"),
    (dict(q=0.0, v=0.0, velocity_uncertainty=-1.0), "velocity_uncertainty"),
    (dict(q=0.0, v=0.0, limits=(1.0, 0.0)), "limits"),
])
def test_braking_interval_errors_name_the_parameter(kwargs, name):
    with pytest.raises(kinsweep.Error, match=name):
        kinsweep.braking_interval(**kwargs)


def test_vehicle_braking_closed_form():
    # t_b = max(2/1, 1/2) = 2, t = 0.1 + t_b/2 = 1.1: s = 2.2, α = 1.1.
    (s0, s1), (a0, a1) = kinsweep.vehicle_braking_intervals(2.0, 1.0, latency=0.1, linear_deceleration=1.0,
                                                             angular_deceleration=2.0)
    for x, expected in ((s0, 2.2), (s1, 2.2), (a0, 1.1), (a1, 1.1)):
        assert x == pytest.approx(expected, abs=TIGHT)
    assert s0 <= 2.2 <= s1 and a0 <= 1.1 <= a1
    # Turning on the spot.
    (s0, s1), (_, a1) = kinsweep.vehicle_braking_intervals(0.0, 1.0, angular_deceleration=1.0, safety_factor=2.0)
    assert (s0, s1) == (0.0, 0.0) and a1 == pytest.approx(1.0, abs=TIGHT)
    # Straddling ω: 0 and |ω| = 3 both count.
    (s0, s1), (a0, a1) = kinsweep.vehicle_braking_intervals(1.0, 0.0, angular_velocity_uncertainty=3.0)
    assert s0 == pytest.approx(0.5, abs=TIGHT) and s1 == pytest.approx(1.5, abs=TIGHT)
    assert a0 == pytest.approx(-4.5, abs=1e-13) and a1 == pytest.approx(4.5, abs=1e-13)
    with pytest.raises(kinsweep.Error, match="linear_deceleration"):
        kinsweep.vehicle_braking_intervals(1.0, 0.0, linear_deceleration=0.0)
    with pytest.raises(kinsweep.Error, match="angular_velocity"):
        kinsweep.vehicle_braking_intervals(1.0, math.nan)


def test_vehicle_latency_acceleration():
    # A drive that accelerates during the latency: the box of (v, ω) widens by A·L, and the
    # path strays from the arcs by path_deviation + heading_deviation·ρ (docs/braking.md).
    kw = dict(latency=0.1, linear_deceleration=1.0, angular_deceleration=2.0)
    held = kinsweep.vehicle_braking_intervals(1.0, 0.5, **kw, with_deviation=True)
    assert held[2:] == (0.0, 0.0)
    s, alpha, path, heading = kinsweep.vehicle_braking_intervals(
        1.0, 0.5, **kw, latency_linear_acceleration=2.0, latency_angular_acceleration=3.0, with_deviation=True)
    wide = kinsweep.vehicle_braking_intervals(1.0, 0.5, **kw, linear_velocity_uncertainty=0.2,
                                              angular_velocity_uncertainty=0.3)
    assert s == pytest.approx(wide[0], rel=1e-15) and alpha == pytest.approx(wide[1], rel=1e-15)
    pos = 0.5 * 2.0 * 0.01 + 1.2 * 3.0 * 0.001 / 3.0
    assert heading == pytest.approx(0.5 * 3.0 * 0.01, rel=1e-14)
    assert path == pytest.approx(pos + heading * (max(abs(s[0]), abs(s[1])) + pos), rel=1e-14)
    with pytest.raises(kinsweep.Error, match="latency_angular_acceleration"):
        kinsweep.vehicle_braking_intervals(1.0, 0.5, latency_angular_acceleration=-1.0)


def test_vehicle_slip_adds_its_slide_to_the_path_deviation():
    # A base that slides off its arc at up to 0.05 m/s until (v, ω) stop: every point
    # strays by 0.05 times the stop time more, the heading not at all (docs/braking.md#slip).
    kw = dict(latency=0.1, linear_deceleration=1.0, angular_deceleration=2.0)
    s, alpha, path, heading = kinsweep.vehicle_braking_intervals(1.0, 0.5, **kw, slip_speed=0.05,
                                                                 with_deviation=True)
    assert (s, alpha) == kinsweep.vehicle_braking_intervals(1.0, 0.5, **kw)
    assert heading == 0.0
    t_stop = 0.1 + max(1.0 / 1.0, 0.5 / 2.0)  # the latency, then v and ω braked together
    assert path == pytest.approx(0.05 * t_stop, rel=1e-14)
    with pytest.raises(kinsweep.Error, match="slip_speed"):
        kinsweep.vehicle_braking_intervals(1.0, 0.5, slip_speed=-1.0)


def test_ssch_distance_known_values():
    # Two capsules along x, 3 m apart between axes' ends, radii 0.5 and 0.25.
    a = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    b = np.array([[4.0, 0.0, 0.0], [5.0, 1.0, 0.0]])
    d = kinsweep.ssch_distance(a, 0.5, b, 0.25)
    assert d["status"] == "converged"
    assert d["core_distance"] == pytest.approx(3.0, abs=1e-12)
    assert d["distance"] == pytest.approx(2.25, abs=1e-12)
    np.testing.assert_allclose(d["witness_a"], [1.5, 0, 0], atol=1e-12)
    np.testing.assert_allclose(d["witness_b"], [3.75, 0, 0], atol=1e-12)
    np.testing.assert_allclose(d["direction"], [1, 0, 0], atol=1e-12)
    assert d["lower_bound"] <= d["distance"]
    # Swapping A and B mirrors the direction.
    e = kinsweep.ssch_distance(b, 0.25, a, 0.5)
    assert e["distance"] == pytest.approx(d["distance"], abs=1e-12)
    np.testing.assert_allclose(e["direction"], -d["direction"], atol=1e-12)
    # A single point (3,) is accepted; overlap gives 0.
    o = kinsweep.ssch_distance([0.5, 0.0, 0.0], 0.0, a, 0.1)
    assert o["distance"] == 0.0 and o["status"] == "overlap"


def test_ssch_distance_errors():
    with pytest.raises(kinsweep.Error, match="points_a"):
        kinsweep.ssch_distance(np.zeros((0, 3)), 0.0, np.zeros((1, 3)), 0.0)
    with pytest.raises(kinsweep.Error, match="points_b"):
        kinsweep.ssch_distance(np.zeros((2, 3)), 0.0, np.zeros((2, 2)), 0.0)
    with pytest.raises(kinsweep.Error, match="NaN"):
        kinsweep.ssch_distance([[0.0, math.nan, 0.0]], 0.0, np.zeros((1, 3)), 0.0)
    with pytest.raises(kinsweep.Error, match="radius_b"):
        kinsweep.ssch_distance(np.zeros((1, 3)), 0.0, np.ones((1, 3)), -0.1)


def test_fit_ssch_contains_every_vertex():
    rng = np.random.default_rng(3)
    vertices = rng.normal(size=(300, 3)) * np.array([0.1, 0.05, 0.2])
    fit = kinsweep.fit_ssch(vertices, max_points=8)
    assert fit["points"].shape[1] == 3 and 1 <= fit["points"].shape[0] <= 8
    for v in vertices[:60]:
        d = kinsweep.ssch_distance(fit["points"], fit["radius"], v, 0.0)["distance"]
        assert d <= 1e-9
    with pytest.raises(kinsweep.Error):
        kinsweep.fit_ssch(np.full((4, 3), np.nan))
