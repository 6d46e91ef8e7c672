"""Plot of kinsweep_false_stops --json: false-stop rate and true clearance per robot and operation.

    false_stops_plot.py [--out FILE] RUN.json

Left: false stops as a share of all stops, one bar per operation choice, grouped by robot.
Right: the least distance the search found in the falsely stopping states' motion sets
(median, with the range from min to max). With a refined mode in the JSON, its bars are
drawn hatched beside the one-shot ones. Prints the table as Markdown (docs/false-stops.md).
"""
import argparse
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def label(row):
    return row["revolute_op"] + (" + " + row["vehicle_op"].replace("vehicle_circ:", "vc") if row["vehicle_op"] else "")


def markdown(run):
    modes = [m["mode"] for m in run["robots"][0]["rows"][0]["modes"]]
    head = "| robot | operations | states |"
    rule = "|---|---|---:|"
    for mode in modes:
        head += f" stops ({mode}) | missed | false stops | false / stops | clearance min / median / max [mm] | cycle [µs] |"
        rule += "---:|---:|---:|---:|---:|---:|"
    print(head)
    print(rule)
    mm = lambda x: "–" if x is None else f"{1e3 * x:.1f}"  # noqa: E731
    for robot in run["robots"]:
        for row in robot["rows"]:
            line = f"| {robot['name']} | {label(row)} | {row['states']} |"
            for m in row["modes"]:
                line += (f" {m['stops']} | {m['missed'] + m['pair_misses']} | {m['false_stops']} |"
                         f" {100 * m['false_rate']:.0f} % | {mm(m['clearance_min'])} / {mm(m['clearance_median'])} /"
                         f" {mm(m['clearance_max'])} | {m['cycle_us_median']:.0f} |")
            print(line)


def plot(run, path):
    robots = run["robots"]
    modes = [m["mode"] for m in robots[0]["rows"][0]["modes"]]
    fig, (ax_rate, ax_clr) = plt.subplots(1, 2, figsize=(13, 5.6))
    x, ticks, tick_labels, colours = 0.0, [], [], {}
    width = 0.8 / len(modes)
    for robot in robots:
        start = x
        for row in robot["rows"]:
            key = row["revolute_op"]
            colour = colours.setdefault(key, f"C{len(colours)}")
            for k, m in enumerate(row["modes"]):
                xs = x + (k - (len(modes) - 1) / 2) * width
                ax_rate.bar(xs, 100 * m["false_rate"], width * 0.95, color=colour, hatch="//" if k else None,
                            edgecolor="white" if k else None)
                if m["clearance_median"] is not None:
                    med, lo, hi = (1e3 * m[f"clearance_{q}"] for q in ("median", "min", "max"))
                    ax_clr.errorbar(xs, med, yerr=[[med - lo], [hi - med]], fmt="o", color=colour, ms=4, capsize=2,
                                    mfc="white" if k else colour)
            x += 1
        ticks.append((start + x - 1) / 2)
        tick_labels.append(f"{robot['name']}\n({robot['states']} states)")
        for ax in (ax_rate, ax_clr):
            ax.axvline(x - 0.5 + 0.25, color="0.85", lw=0.8)
        x += 0.5
    for ax in (ax_rate, ax_clr):
        ax.set_xticks(ticks)
        ax.set_xticklabels(tick_labels, rotation=35, ha="right", fontsize=8)
    ax_rate.set_ylabel("false stops / stops [%]")
    ax_rate.set_ylim(0, 100)
    ax_rate.set_title("False-stop rate (an upper bound)")
    ax_clr.set_ylabel("least distance found in the motion set [mm]")
    ax_clr.set_yscale("symlog", linthresh=1.0)
    ax_clr.set_ylim(bottom=0)
    ax_clr.set_title("True clearance of the false stops (median, min–max)")
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in colours.values()]
    names = list(colours)
    if len(modes) > 1:
        handles.append(plt.Rectangle((0, 0), 1, 1, facecolor="0.6", hatch="//", edgecolor="white"))
        names.append(modes[1])
    ax_rate.legend(handles, names, fontsize=8, title="revolute operation", title_fontsize=8)
    fig.suptitle(f"kinsweep false stops, seed {run['seed']}, {run['states_per_robot']} states per robot "
                 f"(justin_like_vehicle: one bar per vehicle_circ L = 1, 2, 4)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="false_stops.png")
    parser.add_argument("run")
    args = parser.parse_args()
    with open(args.run) as f:
        run = json.load(f)
    plot(run, args.out)
    markdown(run)


if __name__ == "__main__":
    main()
