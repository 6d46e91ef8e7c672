#!/usr/bin/env python3
"""Plots the cloud section's scaling (kinsweep bench ... --cloud-only --json) into
docs/cloud_scaling.png: ingest and per-cycle check cost against the number of points
and against the voxel resolution.

    ./build/kinsweep bench bench/fig8.json --cloud-only --json > cloud.json
    python3 bench/cloud_plot.py cloud.json docs/cloud_scaling.png
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(argv):
    if len(argv) not in (2, 3):
        sys.exit(__doc__)
    doc = json.load(open(argv[1]))
    cloud = doc.get("cloud", doc)
    if "scaling" not in cloud:
        sys.exit(f"{argv[1]}: no 'scaling' (run without --no-cloud-scaling)")
    out = argv[2] if len(argv) == 3 else "docs/cloud_scaling.png"
    pts, res = cloud["scaling"]["points"], cloud["scaling"]["resolution"]

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    n = [r["points"] for r in pts]
    a = ax[0]
    a.loglog(n, [r["ingest_ms"] * 1000 for r in pts], "o-", label="ingest (transform + filter + rebuild)")
    a.loglog(n, [r["rebuild_ms"] * 1000 for r in pts], "s--", label="  of which ObstacleCloud::rebuild")
    a.loglog(n, [r["exact_us"] for r in pts], "^-", label="cycle check, exact")
    a.loglog(n, [r["verdict_us"] for r in pts], "v-", label="cycle check, verdict")
    a.axhline(5000, color="grey", lw=0.8, ls=":")
    a.text(n[0], 5000 * 1.15, "ingest target 5 ms", fontsize=8, color="grey")
    a.axhline(20, color="grey", lw=0.8, ls=":")
    a.text(n[0], 20 * 1.15, "cycle target 20 µs", fontsize=8, color="grey")
    a.set_xlabel("points per frame")
    a.set_ylabel("time [µs]")
    a.set_title(f"against points (h = {cloud['resolution']} m)")
    a.grid(True, which="both", alpha=0.3)
    a.legend(fontsize=8)

    a = ax[1]
    h = [r["resolution"] for r in res]
    a.loglog(h, [r["ingest_ms"] * 1000 for r in res], "o-", label="ingest")
    a.loglog(h, [r["exact_us"] for r in res], "^-", label="cycle check, exact")
    a.loglog(h, [r["verdict_us"] for r in res], "v-", label="cycle check, verdict")
    if any(r.get("fcl_us") is not None for r in res):
        a.loglog(h, [r["fcl_us"] for r in res], "x-", label="FCL OcTree distance")
    a.set_xlabel("resolution h [m]")
    a.set_ylabel("time [µs]")
    a.set_title(f"against resolution ({cloud['frames'][0]['points']} pixels)")
    a.grid(True, which="both", alpha=0.3)
    a.legend(fontsize=8)
    fig.suptitle(f"kinsweep sensed cloud, {cloud['cycle']['bodies']} moving bodies of justin_like, one core")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main(sys.argv)
