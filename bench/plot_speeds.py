#!/usr/bin/python3
"""Chart of the default drop's piece speeds, per engine, with one tau for all pieces (global) and
each piece held to the energy released in it (local): the distribution of speed over the impact's
speed change, weighted by count and by mass, from bench/results/piece_speeds.csv
(bench/piece_speeds.sh).

    /usr/bin/python3 bench/plot_speeds.py [results_dir] [charts_dir]
"""
import csv
import os

import chart_files
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    results, charts = chart_files.directories()
    with open(os.path.join(results, "piece_speeds.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    engines = sorted({r["engine"] for r in rows})
    fig, axes = plt.subplots(1, len(engines), figsize=(6 * len(engines), 4.5), squeeze=False)
    styles = {"global": ("tab:red", "one tau for all (thesis)"), "local": ("tab:blue", "held to local energy (default)")}
    for ax, engine in zip(axes[0], engines):
        top = 1.0
        for speeds, (color, label) in styles.items():
            mine = [r for r in rows if r["engine"] == engine and r["speeds"] == speeds]
            ratio = sorted(float(r["speed_m_s"]) / float(r["speed_change_m_s"]) for r in mine)
            if not ratio:
                continue
            top = max(top, ratio[-1])
            share = [(i + 1) / len(ratio) for i in range(len(ratio))]
            ax.step(ratio, share, where="post", color=color, label=f"{label}: {len(ratio)} pieces, fastest {ratio[-1]:.1f}x")
        ax.axvline(2.0, color="gray", linestyle="--", linewidth=1, label="2x the impact")
        ax.set_xscale("log")
        ax.set_xlim(0.05, top * 1.2)
        ax.set_ylim(0, 1.02)
        ax.set_xlabel("piece speed at insertion / impact speed change")
        ax.set_ylabel("share of pieces at or below")
        ax.set_title(f"{engine}: default drop (0.5 m glass spot, 4 m), seed 1")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
    chart_files.save(fig, charts, "piece_speeds.png")


if __name__ == "__main__":
    main()
