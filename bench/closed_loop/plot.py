#!/usr/bin/python3
"""The closed-loop figure (docs/closed-loop.md) from kinsweep_closed_loop --csv:
left, the clearance at standstill with the monitor at the configured deceleration;
right, contacts and the clearance at standstill against the real deceleration."""
import argparse
import csv
import os
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv")
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", help="the robot, in the left panel's title (default: from the CSV's name)")
    args = ap.parse_args()
    title = args.title or ("Justin-class model" if "justin" in os.path.basename(args.csv) else "Panda")
    with open(args.csv) as f:
        rows = list(csv.DictReader(f))
    with_runs = [r for r in rows if r["run"] == "with"]
    nominal = [r for r in with_runs if float(r["decel_scale"]) == 1.0]
    standstill = [1000 * float(r["clearance_standstill"]) for r in nominal if r["standstill"] == "1"]
    episodes = len(nominal)
    contacts_without = sum(r["contact"] == "1" for r in rows if r["run"] == "without")

    by_scale = defaultdict(list)
    for r in with_runs:
        by_scale[float(r["decel_scale"])].append(r)
    scales = sorted(by_scale)
    contacts = [sum(r["contact"] == "1" for r in by_scale[s]) for s in scales]
    def standstill_at(s):
        return sorted(1000 * float(r["clearance_standstill"]) for r in by_scale[s] if r["standstill"] == "1")

    min_clear = [standstill_at(s)[0] for s in scales]
    median_clear = [standstill_at(s)[len(standstill_at(s)) // 2] for s in scales]

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    a.hist(standstill, bins=40, color="#4c72b0")
    judge = "MuJoCo" if title == "Panda" else "judged on MuJoCo's kinematics"
    a.set_xlabel(f"clearance at standstill [mm] (true geometry, {judge})")
    a.set_ylabel("episodes")
    a.set_title(f"{title}, monitor on: {len(standstill)} stops in {episodes} episodes\n"
                f"min {min(standstill):.1f} mm, without monitor {contacts_without} contacts" if standstill else "no stops")

    b.plot(scales, median_clear, "s--", color="#55a868", label="median clearance at standstill [mm]")
    b.plot(scales, min_clear, "o-", color="#4c72b0", label="smallest clearance at standstill [mm]")
    b.axhline(0, color="grey", lw=0.8)
    b.set_xlabel("real deceleration / configured")
    b.set_ylabel("clearance at standstill [mm]")
    b.invert_xaxis()
    b2 = b.twinx()
    b2.bar(scales, contacts, width=0.03, color="#c44e52", alpha=0.6, label="episodes in contact")
    b2.set_ylabel("episodes in contact", color="#c44e52")
    b2.set_ylim(bottom=0)
    b.axvline(0.5, color="k", ls="--", lw=0.8)
    b.text(0.5, b.get_ylim()[1] * 0.9, " 1 / safety factor", fontsize=8)
    b.set_title("sensitivity: brakes weaker than configured")
    lines = b.get_legend_handles_labels()
    lines2 = b2.get_legend_handles_labels()
    b.legend(lines[0] + lines2[0], lines[1] + lines2[1], fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
