#!/usr/bin/python3
"""Charts of the onset of fracture at the default settings (bench/onset.sh): median pieces (3 seeds)
against drop height and against Gc, per engine, when all of E_S pays for cracks (total, the
thesis) and when only the energy above the strength's density does (above-strength, the default).

    /usr/bin/python3 bench/plot_onset.py [results_dir] [charts_dir]
"""
import csv
import os
import statistics

import chart_files
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def medians(rows, engine, key):
    mine = [r for r in rows if r["engine"] == engine and not r["error"]]
    xs = sorted({float(r[key]) for r in mine})
    return xs, [statistics.median(int(r["pieces"]) for r in mine if float(r[key]) == x) for x in xs]


def main():
    results, charts = chart_files.directories()
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    styles = {("total", "bullet"): ("tab:red", "-"), ("total", "ode"): ("tab:red", "--"),
              ("above-strength", "bullet"): ("tab:blue", "-"), ("above-strength", "ode"): ("tab:blue", "--")}
    for ax, (sweep, key, label) in zip(axes, (("height", "height", "drop height (m)"), ("toughness", "Gc", "Gc (J/m^2), 6 m drop"))):
        for rule in ("total", "above-strength"):
            path = os.path.join(results, f"onset_{sweep}_{rule}.csv")
            if not os.path.exists(path):
                continue
            rows = list(csv.DictReader(open(path, newline="")))
            for engine in ("bullet", "ode"):
                xs, med = medians(rows, engine, key)
                color, style = styles[(rule, engine)]
                ax.plot(xs, med, style, color=color, marker="o", markersize=3, label=f"{rule}, {engine}")
        if sweep == "toughness":
            ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("pieces (median of 3 seeds)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_title("default 0.5 m glass spot: pieces against height")
    axes[1].set_title("pieces against toughness")
    chart_files.save(fig, charts, "onset.png")


if __name__ == "__main__":
    main()
