#!/usr/bin/python3
"""Chart of bench_rain's frame cost against live debris, per engine and debris policy, from its
per-step CSV (bench_rain --steps-csv bench/results/rain_steps.csv): every step's engine step +
FractureSystem::update() (ms) against the debris alive after it, run 1 of each engine, with the
60 Hz frame (16.7 ms) marked.

    /usr/bin/python3 bench/plot_rain.py [results_dir] [charts_dir]
"""
import csv
import os

import chart_files
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    results, charts = chart_files.directories()
    with open(os.path.join(results, "rain_steps.csv"), newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["run"] == "1"]
    engines = sorted({r["engine"] for r in rows})
    fig, axes = plt.subplots(1, len(engines), figsize=(6 * len(engines), 4.5), squeeze=False)
    styles = {"default": ("tab:blue", "default debris policy"), "none": ("tab:red", "no debris policy")}
    for ax, engine in zip(axes[0], engines):
        for policy, (color, label) in styles.items():
            pts = [r for r in rows if r["engine"] == engine and r["policy"] == policy]
            quiet = [r for r in pts if r["event"] == "0"]
            loud = [r for r in pts if r["event"] == "1"]
            ax.scatter([float(r["debris"]) for r in quiet], [float(r["step_ms"]) for r in quiet], s=6, color=color, alpha=0.5,
                       label=label + " (steps without an event)")
            ax.scatter([float(r["debris"]) for r in loud], [float(r["step_ms"]) for r in loud], s=14, color=color, marker="x",
                       label=label + " (steps with an event)")
        ax.axhline(1000 / 60, color="gray", linestyle="--", linewidth=1)
        ax.text(0, 1000 / 60, " 16.7 ms (60 Hz)", va="bottom", color="gray", fontsize=8)
        ax.set_yscale("log")
        ax.set_xlabel("live debris after the step")
        ax.set_ylabel("engine step + update() (ms)")
        ax.set_title(f"{engine}: 100 breakable glass bodies")
        ax.legend(fontsize=7, loc="upper left")
        ax.grid(True, which="both", alpha=0.3)
    chart_files.save(fig, charts, "rain_step_vs_debris.png")


if __name__ == "__main__":
    main()
