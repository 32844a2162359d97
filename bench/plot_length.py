#!/usr/bin/python3
"""Charts of the material length against mesh resolution (bench/length.sh): per scene, the stress
the strength is checked against and the median piece count (11 seeds) against tets, without a
length (per-tet values, the presets' glass) and with one the meshes resolve.

    /usr/bin/python3 bench/plot_length.py [results_dir] [charts_dir]
"""
import csv
import os

import chart_files
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# material, drop height (m), Gc column, title, the preset's tensile strength (MPa)
SCENES = (("glass", "5", "0", "0.5 m glass, 5 m drop", 45), ("glass", "25", "200", "0.5 m glass, 25 m, Gc 200", 45),
          ("concrete", "3", "0", "2 m concrete, 3 m drop", 2.9))


def main():
    results, charts = chart_files.directories()
    rows = list(csv.DictReader(open(os.path.join(results, "length.csv"), newline="")))
    fig, axes = plt.subplots(2, len(SCENES), figsize=(13, 7), sharex=True)
    for col, (material, height, gc, title, strength) in enumerate(SCENES):
        mine = [r for r in rows if r["material"] == material and r["height_m"] == height and r["Gc"] == gc]
        for length in sorted({float(r["length_m"]) for r in mine}):
            sel = sorted((r for r in mine if float(r["length_m"]) == length), key=lambda r: int(r["tets"]))
            tets = [int(r["tets"]) for r in sel]
            label = "per tet (no length)" if length == 0 else f"length {length * 1000:.0f} mm"
            line = axes[0][col].plot(tets, [float(r["stress_Pa"]) * 1e-6 for r in sel], marker="o", label=label)[0]
            axes[1][col].plot(tets, [float(r["pieces"]) for r in sel], marker="o", color=line.get_color(), label=label)
        axes[0][col].axhline(strength, color="gray", linestyle=":", label="tensile strength")
        axes[0][col].set_title(title)
        axes[0][col].set_ylabel("strength check's tension (MPa)")
        axes[1][col].set_ylabel("median pieces")
        axes[1][col].set_xlabel("tets")
        for ax in (axes[0][col], axes[1][col]):
            ax.set_xscale("log")
            ax.set_ylim(bottom=0)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
    chart_files.save(fig, charts, "length.png")


if __name__ == "__main__":
    main()
