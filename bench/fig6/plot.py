#!/usr/bin/python3
"""Plots Fig. 6 (camera pose error due to labelling) from kinsweep_fig6's fig6.csv.

    /usr/bin/python3 bench/fig6/plot.py OUT_DIR/fig6.csv docs/img/fig6.png
"""
import csv
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LABELS = {
    "A": "A: eyes, hands\n(same depth)",
    "B": "B: + 4 wheels",
    "C1": "C1: true\nperspective",
    "C2": "C2: rough\nperspective",
    "C3": "C3: relabelled in\nfitted perspective",
}


def main(csv_path, png_path):
    sets = OrderedDict()
    with open(csv_path) as f:
        for row in csv.DictReader(f):
            if row["ok"] != "1":
                continue
            s = sets.setdefault(row["set"], {"pos": [], "rot": []})
            s["pos"].append(100.0 * float(row["position_error_m"]))
            s["rot"].append(float(row["rotation_error_deg"]))
    names = list(sets)
    x = np.arange(len(names))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    rng = np.random.default_rng(0)
    for ax, key, unit, title in ((axes[0], "pos", "cm", "camera position error"),
                                 (axes[1], "rot", "deg", "camera orientation error")):
        mean = np.array([np.mean(sets[n][key]) for n in names])
        std = np.array([np.std(sets[n][key], ddof=1) for n in names])
        colours = ["#c0392b" if n in ("A", "C2") else "#2e86c1" for n in names]
        ax.bar(x, mean, color=colours, alpha=0.75, width=0.6)
        # Error bars from the mean up and down by one std, cut at zero (errors are >= 0).
        ax.errorbar(x, mean, yerr=[np.minimum(std, mean), std], fmt="none", ecolor="black", capsize=5, lw=1.2)
        for i, n in enumerate(names):
            v = np.array(sets[n][key])
            ax.scatter(i + rng.uniform(-0.22, 0.22, len(v)), v, s=4, color="black", alpha=0.25, zorder=3)
            ax.annotate(f"{mean[i]:.2f} ± {std[i]:.2f}", (i, mean[i] + std[i]), ha="center", va="bottom", fontsize=8,
                        xytext=(0, 4), textcoords="offset points", zorder=4,
                        bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.85))
        top = max(mean + std) * 1.35
        ax.set_ylim(0, top)
        ax.set_xticks(x)
        ax.set_xticklabels([LABELS.get(n, n) for n in names], fontsize=8)
        ax.set_ylabel(f"error [{unit}]")
        ax.set_title(f"{title}: mean ± std over trials", fontsize=10)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle("Label accuracy (cf. Fig. 6 of the paper): justin_like, camera ~3 m, 1 px click noise in image and 3D view",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)
    print(f"wrote {png_path}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
