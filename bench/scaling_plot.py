"""Plots of kinsweep_scaling --json: cycle cost against bodies and against chain depth.

    scaling_plot.py [--out-dir DIR] [--merged FILE] RUN.json [RUN.json ...]

Several runs are merged figure by figure (the median of each timing), so one preempted
run does not move a point. Writes DIR/scaling_bodies.png and DIR/scaling_depth.png and
prints the merged tables as Markdown (docs/performance.md#scaling).
"""
import argparse
import json
import os
import statistics

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MEDIANS = ("sv_us", "dist_us", "total_us", "dist_broadphase_us", "total_broadphase_us", "dist_near_us", "total_near_us",
           "total_wall_us", "total_broadphase_wall_us", "pairs_refined_broadphase", "pairs_refined_near")


def merge(runs):
    """The first run's rows, each timing and pair count replaced by its median over all runs."""
    merged = json.loads(json.dumps(runs[0]))
    for series in ("bodies", "depth"):
        for i, row in enumerate(merged[series]):
            for key in MEDIANS:
                if key in row:
                    row[key] = statistics.median(r[series][i][key] for r in runs)
    merged["runs"] = len(runs)
    return merged


def reference(ax, xs, y0, power, label):
    """A dashed line of slope `power` through (xs[0], y0) on log-log axes."""
    ax.plot(xs, [y0 * (x / xs[0]) ** power for x in xs], ls=":", color="0.6", lw=1)
    ax.annotate(label, (xs[-1], y0 * (xs[-1] / xs[0]) ** power), color="0.45", fontsize=8,
                xytext=(3, 0), textcoords="offset points", va="center")


def plot_bodies(m, path):
    rows = m["bodies"]
    n = [r["bodies"] for r in rows]
    near = m["near_distance"]
    fig, ax = plt.subplots(figsize=(7.8, 5.0))
    ax.plot(n, [r["total_us"] for r in rows], "o-", color="C3", label="cycle, every pair exact")
    ax.plot(n, [r["total_near_us"] for r in rows], "D-", color="C4", ms=5, label=f"cycle, exact within {near:g} m")
    ax.plot(n, [r["total_broadphase_us"] for r in rows], "s-", color="C0", label="cycle, broadphase (verdict only)")
    ax.plot(n, [r["dist_us"] for r in rows], "o--", color="C3", alpha=0.5, ms=4, label="distances, every pair exact")
    ax.plot(n, [r["dist_near_us"] for r in rows], "D--", color="C4", alpha=0.5, ms=4,
            label=f"distances, exact within {near:g} m")
    ax.plot(n, [r["dist_broadphase_us"] for r in rows], "s--", color="C0", alpha=0.5, ms=4,
            label="distances, broadphase")
    ax.plot(n, [r["sv_us"] for r in rows], "^-", color="C2", ms=5, label="swept volumes")
    reference(ax, n, rows[0]["sv_us"] * 0.4, 1, "∝ N")
    reference(ax, n, rows[0]["dist_us"] * 2.5, 2, "∝ N²")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("bodies N (6-joint arms at work over tables, 8 bodies per arm)")
    ax.set_ylabel("median CPU time per cycle [µs]")
    ax.grid(True, which="major", alpha=0.3)

    right = ax.twinx()
    right.plot(n, [r["pairs"] for r in rows], "x", color="0.4", label="checked pairs (right)")
    right.plot(n, [r["pairs_refined_near"] for r in rows], "+", color="C4", ms=9,
               label=f"pairs given to GJK, within {near:g} m (right)")
    right.set_yscale("log")
    right.set_ylabel("pairs per cycle")
    lines = ax.get_legend_handles_labels()
    more = right.get_legend_handles_labels()
    ax.legend(lines[0] + more[0], lines[1] + more[1], fontsize=7, loc="upper left")
    ax.set_title("Monitor cycle against the number of bodies")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_depth(rows, cap, path):
    fig, (ax, pts) = plt.subplots(1, 2, figsize=(10, 4.4), gridspec_kw={"width_ratios": [1.6, 1]})
    for op, color in (("circ1", "C0"), ("circ2", "C1")):
        rs = [r for r in rows if r["op"] == op]
        d = [r["depth"] for r in rs]
        ax.plot(d, [r["total_us"] for r in rs], "o-", color=color, label=f"{op}: cycle")
        ax.plot(d, [r["sv_us"] for r in rs], "^--", color=color, alpha=0.6, ms=4, label=f"{op}: swept volumes")
        paired = [r for r in rs if r["pairs"] > 0]  # a chain of 1 or 2 links has no pair
        ax.plot([r["depth"] for r in paired], [r["dist_us"] for r in paired], "s:", color=color, alpha=0.6, ms=4,
                label=f"{op}: distances")
        pts.plot(d, [r["max_points_per_volume"] for r in rs], "o-", color=color, label=f"{op}: largest volume")
        pts.plot(d, [r["points"] / max(r["volumes"], 1) for r in rs], "^--", color=color, alpha=0.6, ms=4,
                 label=f"{op}: mean per volume")
    d = [r["depth"] for r in rows if r["op"] == "circ1"]
    first = next(r for r in rows if r["op"] == "circ1" and r["depth"] >= 8)
    reference(ax, [first["depth"], d[-1]], first["total_us"] * 0.4, 2, "∝ D²")
    reference(ax, [first["depth"], d[-1]], first["total_us"] * 0.4, 1, "∝ D")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("chain depth D (revolute joints, one capsule link each)")
    ax.set_ylabel("median CPU time per cycle [µs]")
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=7.5, loc="upper left")
    ax.set_title("Cost against chain depth")
    pts.axhline(cap, color="0.5", ls=":", lw=1)
    pts.annotate(f"max_points_per_volume = {cap}", (1, cap), fontsize=7.5, color="0.4",
                 xytext=(0, 3), textcoords="offset points")
    pts.set_xscale("log")
    pts.set_yscale("log", base=2)
    pts.set_ylim(1, cap * 2)
    pts.set_xlabel("chain depth D")
    pts.set_ylabel("points per swept volume")
    pts.grid(True, which="major", alpha=0.3)
    pts.legend(fontsize=7.5, loc="center right")
    pts.set_title("Points per volume")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def f(x):
    return f"{x:,.0f}" if x >= 100 else f"{x:.1f}"


def print_tables(m):
    near = m["near_distance"]
    print(f'Bodies ({m["runs"]} runs, medians [µs]):\n')
    print(f"| bodies | pairs | points | sv | dist, all exact | cycle, all exact | dist, exact within {near:g} m "
          f"| cycle, exact within {near:g} m | GJK pairs | dist, broadphase | cycle, broadphase | GJK pairs |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in m["bodies"]:
        print(f'| {r["bodies"]} | {r["pairs"]:,} | {r["points"]:,} | {f(r["sv_us"])} | {f(r["dist_us"])} '
              f'| {f(r["total_us"])} | {f(r["dist_near_us"])} | {f(r["total_near_us"])} | {r["pairs_refined_near"]:.0f} '
              f'| {f(r["dist_broadphase_us"])} | {f(r["total_broadphase_us"])} | {r["pairs_refined_broadphase"]:.1f} |')
    print("\nDepth (every pair exact):\n")
    print("| op | depth | pairs | volumes | largest volume | points | sv | dist | total |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in m["depth"]:
        print(f'| {r["op"]} | {r["depth"]} | {r["pairs"]:,} | {r["volumes"]:,} | {r["max_points_per_volume"]} '
              f'| {r["points"]:,} | {f(r["sv_us"])} | {f(r["dist_us"])} | {f(r["total_us"])} |')


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="JSON files of kinsweep_scaling --json")
    ap.add_argument("--out-dir", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "img"))
    ap.add_argument("--merged", help="also write the merged figures to this JSON file")
    args = ap.parse_args()
    runs = []
    for p in args.runs:
        with open(p) as fh:
            runs.append(json.load(fh))
    m = merge(runs)
    os.makedirs(args.out_dir, exist_ok=True)
    plot_bodies(m, os.path.join(args.out_dir, "scaling_bodies.png"))
    plot_depth(m["depth"], m["max_points_per_volume"], os.path.join(args.out_dir, "scaling_depth.png"))
    if args.merged:
        with open(args.merged, "w") as fh:
            json.dump(m, fh, indent=1)
    print_tables(m)


if __name__ == "__main__":
    main()
