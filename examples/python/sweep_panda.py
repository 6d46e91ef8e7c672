"""Sweep a moving Franka Panda and plot every body's swept volume.

The arm is in its "ready" pose with three joints moving fast. One monitor cycle bounds
everything each body can sweep until the arm stands still (braking from these
velocities), checks every pair, and prints the nearest pairs and the verdict; then the
same with the elbow also moving, which folds link 5 into link 2: STOP. The
figure shows, in the root frame, the bodies at their measured pose (left), and each
body's swept volume without point reduction (middle) and as the default monitor checks
it (right), drawn as the hull of its points grown by its radius over the measured pose
in grey; the nearest pair is in red.

    PYTHONPATH=build/python python3 examples/python/sweep_panda.py [out.png]
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

import kinsweep  # noqa: E402

try:
    from scipy.spatial import ConvexHull, QhullError
except ImportError:  # without scipy the volumes are drawn as point clouds
    ConvexHull = None

DATA = Path(__file__).resolve().parents[2] / "tests" / "data" / "panda"

# Joint positions [rad] of the ready pose, and the measured velocities [rad/s].
READY = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
VELOCITY = [2.0, -1.0, 0.0, 0.0, 0.0, 0.0, 2.0]
ELBOW_TOO = [2.0, -1.0, 0.0, -1.5, 0.0, 0.0, 2.0]


def state(velocities):
    joints = {f"panda_joint{i + 1}": {"position": q, "velocity": v}
              for i, (q, v) in enumerate(zip(READY, velocities))}
    joints["panda_finger_joint1"] = {"position": 0.03}
    return {"joints": joints}


def sphere_directions(n=48):
    """Unit vectors spread over the sphere (Fibonacci lattice)."""
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    phi = np.pi * (1.0 + 5.0**0.5) * k
    r = np.sqrt(1.0 - z * z)
    return np.c_[r * np.cos(phi), r * np.sin(phi), z]


def draw_ssch(ax, points, radius, color, alpha):
    """The SSCH conv(points) ⊕ ball(radius): hull of the points grown by radius on a
    sphere lattice (a close inner approximation), or the points alone without scipy."""
    if ConvexHull is not None:
        grown = (points[:, None, :] + radius * sphere_directions()[None, :, :]).reshape(-1, 3)
        try:
            hull = ConvexHull(grown)
            ax.add_collection3d(Poly3DCollection(grown[hull.simplices], facecolor=color, edgecolor="none",
                                                 alpha=alpha))
            return
        except QhullError:
            pass  # degenerate (flat) set: fall through to the points
    ax.scatter(*points.T, color=color, s=4, alpha=min(1.0, 3 * alpha))


def main():
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("sweep_panda.png")
    model = kinsweep.load_model(DATA / "panda.urdf", srdf=DATA / "panda.srdf", safety_distance=0.02)

    moving = kinsweep.Monitor(model)
    result = moving.cycle(state(VELOCITY))
    # The same pose at rest, without point reduction: every volume is then exactly the
    # body at its measured pose.
    exact = kinsweep.Monitor(model, max_points_per_volume=0)
    exact.cycle(state([0.0] * 7))

    print(f"model '{model.name}': {len(model.bodies)} bodies, {len(model.pairs)} checked pairs, "
          f"safety distance {model.safety_distance:.3f} m")
    print(f"verdict: {result.verdict.upper()}  (min distance {result.min_distance:.4f} m, "
          f"{result.pairs_converged} exact, {result.pairs_bounded} lower bounds)")
    print("\nnearest pairs:")
    print(f"  {'body a':<20} {'body b':<20} {'frame':<14} {'distance [m]':>12}")
    for p in sorted(result.pairs, key=lambda p: p["distance"])[:8]:
        note = "  (lower bound)" if p["lower_bound_only"] else ""
        print(f"  {p['a']:<20} {p['b']:<20} {p['frame']:<14} {p['distance']:12.4f}{note}")

    # The same motion without point reduction: tighter volumes, more points per cycle.
    unreduced = kinsweep.Monitor(model, max_points_per_volume=0)
    tight = unreduced.cycle(state(VELOCITY))
    print(f"\nwithout point reduction (max_points_per_volume=0): verdict {tight.verdict.upper()}, "
          f"min distance {tight.min_distance:.4f} m")

    palette = [c for i, c in enumerate(plt.cm.tab20.colors) if i not in (6, 7)]  # red marks the nearest pair
    colors = [palette[i % len(palette)] for i in range(len(model.bodies))]
    fig = plt.figure(figsize=(18, 6.8))
    panels = [("measured pose (exact bodies)", None, None),
              ("swept until standstill,\nmax_points_per_volume=0", unreduced, tight),
              ("swept until standstill, as checked\n(default max_points_per_volume=32)", moving, result)]
    limits = None
    for k, (title, monitor, cycle) in enumerate(panels):
        ax = fig.add_subplot(1, len(panels), k + 1, projection="3d")
        nearest = {cycle.closest["a"], cycle.closest["b"]} if cycle and cycle.closest else set()
        all_points = []
        for body, color in zip(model.bodies, colors):
            r0, p0 = exact.volume(body)  # in the root frame
            if monitor is None:
                draw_ssch(ax, p0, r0, color, 0.6)
                continue
            radius, points = monitor.volume(body)
            all_points.append(points)
            draw_ssch(ax, p0, r0, "0.5", 0.5)
            draw_ssch(ax, points, radius, "red" if body in nearest else color, 0.18)
        if limits is None:  # the same box in every panel: the largest volumes'
            pts = np.vstack([moving.volume(b)[1] for b in model.bodies])
            centre, half = (pts.max(0) + pts.min(0)) / 2, (pts.max(0) - pts.min(0)).max() / 2 + 0.05
            limits = [(c - half, c + half) for c in centre]
        ax.set_xlim(*limits[0])
        ax.set_ylim(*limits[1])
        ax.set_zlim(*limits[2])
        ax.set_box_aspect((1, 1, 1))
        ax.view_init(elev=18, azim=-50)
        ax.set_title(title + (f"\nmin distance {cycle.min_distance:.4f} m" if cycle else "\n"))
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("z [m]")
    pair = f"{result.closest['a']} / {result.closest['b']}" if result.closest else "-"
    speeds = ", ".join(f"j{i + 1} {v:+.1f}" for i, v in enumerate(VELOCITY) if v)
    fig.suptitle(f"Panda in frame {model.root}, moving at {speeds} rad/s; grey: measured pose\n"
                 f"verdict {result.verdict.upper()}, nearest pair (red) {pair}: {result.min_distance:.4f} m")
    fig.tight_layout(rect=(0, 0, 1, 0.9))
    fig.savefig(out, dpi=110)
    print(f"\nwrote {out}")

    elbow = moving.cycle(state(ELBOW_TOO))
    print(f"\nwith the elbow also moving at {ELBOW_TOO[3]} rad/s: verdict {elbow.verdict.upper()}, nearest pair "
          f"{elbow.closest['a']} / {elbow.closest['b']} at {elbow.min_distance:.4f} m")


if __name__ == "__main__":
    main()
