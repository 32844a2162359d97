#!/usr/bin/python3
"""Charts of the thesis' experiments from drop_benchmark CSVs (bench/results/drop_*.csv):
pieces against drop height, pieces against toughness at several heights, fracture time against
pieces. Each point is the median over seeds; the bars span the seeds' min to max.

    /usr/bin/python3 bench/plot_drops.py [results_dir] [charts_dir]
"""
import csv
import glob
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if not r.get("error")]


def by(rows_, key):
    groups = {}
    for r in rows_:
        groups.setdefault((r["engine"], float(r[key])), []).append(r)
    return groups


def spread_plot(ax, groups, label_suffix=""):
    for engine in sorted({e for e, _ in groups}):
        xs = sorted(x for e, x in groups if e == engine)
        med, lo, hi = [], [], []
        for x in xs:
            p = [int(r["pieces"]) for r in groups[(engine, x)]]
            m = statistics.median(p)
            med.append(m)
            lo.append(m - min(p))
            hi.append(max(p) - m)
        ax.errorbar(xs, med, yerr=[lo, hi], marker="o", capsize=3, label=engine + label_suffix)


def main():
    results = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "results")
    charts = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(__file__), "charts")
    os.makedirs(charts, exist_ok=True)
    every = []

    height = [r for p in sorted(glob.glob(os.path.join(results, "drop_height*.csv"))) for r in rows(p)]
    every += height
    if height:
        fig, ax = plt.subplots(figsize=(6, 4))
        spread_plot(ax, by(height, "height"))
        ax.set_xlabel("drop height (m)")
        ax.set_ylabel("pieces (median, min-max over seeds)")
        r0 = height[0]
        ax.set_title(f"Pieces against height: {r0['material']}, Gc {float(r0['Gc']):.3g} J/m², {r0['tets']} tets")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(charts, "pieces_vs_height.png"), dpi=120)

    tough = sorted(glob.glob(os.path.join(results, "drop_toughness_*m*.csv")))
    if tough:
        fig, ax = plt.subplots(figsize=(6, 4))
        for path in tough:
            rs = rows(path)
            every += rs
            spread_plot(ax, by(rs, "Gc"), f", {float(rs[0]['height']):g} m")
        ax.set_xscale("log")
        ax.set_xlabel("fracture toughness Gc (J/m²)")
        ax.set_ylabel("pieces (median, min-max over seeds)")
        ax.set_title(f"Pieces against toughness ({rows(tough[0])[0]['material']} otherwise)")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(charts, "pieces_vs_toughness.png"), dpi=120)

    broken = [r for r in every if r["fractured"] == "1"]
    if broken:
        fig, ax = plt.subplots(figsize=(6, 4))
        for engine in sorted({r["engine"] for r in broken}):
            rs = [r for r in broken if r["engine"] == engine]
            ax.scatter([int(r["pieces"]) for r in rs], [float(r["fracture_ms"]) for r in rs], s=12, label=engine)
        per_piece = statistics.median(float(r["fracture_ms"]) / int(r["pieces"]) for r in broken)
        ax.set_xlabel("pieces")
        ax.set_ylabel("fracture time, all events (ms)")
        ax.set_title(f"Fracture time against pieces: median {per_piece:.2f} ms per piece")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(charts, "fracture_time_vs_pieces.png"), dpi=120)
        print(f"median fracture time per piece: {per_piece:.3f} ms over {len(broken)} drops")


if __name__ == "__main__":
    main()
