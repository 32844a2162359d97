#!/usr/bin/env python3
"""Bullet against ODE per drop (strain energy and pieces), with the force shared by the body's
stiffness (the default) and as the engine split it, from bench/results/engines_height_*.csv
(bash bench/engines.sh). Writes bench/charts/engines.png."""
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from chart_files import directories, save  # noqa: E402


def pairs(path):
    """(bullet row, ode row) per (height, seed) where both engines broke the body."""
    by = {}
    for r in csv.DictReader(open(path)):
        by.setdefault((r["height"], r["seed"]), {})[r["engine"]] = r
    return [(p["bullet"], p["ode"]) for p in by.values() if "bullet" in p and "ode" in p
            and p["bullet"]["fractured"] == "1" and p["ode"]["fractured"] == "1"]


def main():
    results, charts = directories()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.4))
    styles = {"stiffness": ("tab:blue", "o", "stiffness share (default)"), "engine": ("tab:red", "x", "the engine's split")}
    for key, ax, label in (("strain_energy", axes[0], "E_S (J)"), ("pieces", axes[1], "pieces")):
        top = 0
        for share, (color, marker, name) in styles.items():
            path = os.path.join(results, f"engines_height_{share}.csv")
            if not os.path.exists(path):
                continue
            p = pairs(path)
            x = [float(b[key]) for b, _ in p]
            y = [float(o[key]) for _, o in p]
            top = max([top] + x + y)
            ax.scatter(x, y, c=color, marker=marker, label=f"{name} ({len(p)} drops)", alpha=0.8)
        low = 1 if key == "pieces" else 10
        ax.plot([low, top], [low, top], "k--", lw=0.8, label="equal")
        if key == "strain_energy":  # the engine's split spreads over a decade
            ax.set_xscale("log")
            ax.set_yscale("log")
        ax.set_xlabel(f"Bullet {label}")
        ax.set_ylabel(f"ODE {label}")
        ax.set_title(f"{label}: the same drop in both engines")
        ax.legend(fontsize=8)
    fig.suptitle("0.5 m glass spot, 10k tets, 3-10 m, 3 seeds, first fracture (bash bench/engines.sh)", fontsize=9)
    save(fig, charts, "engines.png")


if __name__ == "__main__":
    main()
