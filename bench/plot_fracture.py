#!/usr/bin/python3
"""Chart 3 of issue 7: fracture time per phase against the number of pieces, from the
fracture-core benchmark's CSV (bench/results/fracture_event.csv, written by
`build/bench/bench_fracture --runs 5 --csv bench/results/fracture_event.csv`).

One panel per mesh resolution, log-log: the time of each phase of one fracture event (the impact
solve, fracture points, partition + split, pieces, velocities, and the total) against the pieces
it produced, with a dashed line of slope 1 (time proportional to pieces) for reference and the
fitted slope of each phase in the legend. Each point is annotated with the ratios measured in the
same run: the naive loop (the thesis' structure: partition and split rebuilt after every point)
over the library's points + split, and voro++ (as many cells in the bounding box) over the
library's points + split + pieces. A second chart shows those two ratios against pieces.

    /usr/bin/python3 bench/plot_fracture.py [results_dir] [charts_dir]

Writes charts_dir/fracture_phases.png and charts_dir/fracture_phases_ratios.png.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PHASES = [  # column, label, colour
    ("ms_solve", "impact solve (load + FEM + energy)", "tab:gray"),
    ("ms_points", "fracture points", "tab:purple"),
    ("ms_split", "partition + tet split", "tab:blue"),
    ("ms_pieces", "pieces (components, surfaces, mass)", "tab:green"),
    ("ms_velocity", "velocities (tau solve)", "tab:orange"),
    ("ms_total", "total event", "black"),
]


def num(r, key, default=float("nan")):
    try:
        return float(r[key])
    except (KeyError, TypeError, ValueError):
        return default


def slope(xs, ys):
    """Least-squares slope of log y against log x (NaN when fewer than two positive points)."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx > 0 else float("nan")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    results = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "results")
    charts = sys.argv[2] if len(sys.argv) > 2 else os.path.join(here, "charts")
    path = os.path.join(results, "fracture_event.csv")
    if not os.path.exists(path):
        print(f"plot_fracture: {path} not found: run build/bench/bench_fracture --runs 5 --csv {path}", file=sys.stderr)
        return 1
    os.makedirs(charts, exist_ok=True)
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if num(r, "pieces") > 0]
    if not rows:
        print(f"plot_fracture: no rows in {path}", file=sys.stderr)
        return 1
    meshes = sorted({int(num(r, "tets")) for r in rows})
    phases = [p for p in PHASES if p[0] in rows[0]]

    ylo = min(num(r, k) for r in rows for k, _, _ in phases if num(r, k) > 0)
    yhi = max(num(r, "ms_total", 0) for r in rows)

    def ratio(v):
        return f"{v:,.0f}" if v >= 10 else f"{v:.2g}"

    fig, axes = plt.subplots(1, len(meshes), figsize=(6.2 * len(meshes), 6.6), sharey=True, squeeze=False)
    for ax, tets in zip(axes[0], meshes):
        rs = sorted((r for r in rows if int(num(r, "tets")) == tets), key=lambda r: num(r, "pieces"))
        x = [num(r, "pieces") for r in rs]
        for key, label, colour in phases:
            y = [num(r, key) for r in rs]
            s = slope(x, y)
            ax.plot(x, y, marker="o", color=colour, lw=2.2 if key == "ms_total" else 1.4,
                    label=f"{label}: slope {s:.2f}" if not math.isnan(s) else label)
        # Slope-1 guide through the largest event's total: time proportional to pieces.
        tot = [num(r, "ms_total") for r in rs]
        if x and tot[-1] > 0:
            ax.plot([x[0], x[-1]], [tot[-1] * x[0] / x[-1], tot[-1]], ls="--", color="red", lw=1,
                    label="slope 1 (time ∝ pieces)")
        # The ratios of the same run, next to each event's total.
        for i, (r, xi, yi) in enumerate(zip(rs, x, tot)):
            parts = []
            if num(r, "naive_ratio", 0) > 0:
                parts.append(f"naive ×{ratio(num(r, 'naive_ratio'))}")
            if num(r, "voro_ratio", 0) > 0:
                parts.append(f"voro++ ×{ratio(num(r, 'voro_ratio'))}")
            if parts:
                ha = "left" if i == 0 else ("right" if i == len(rs) - 1 else "center")
                ax.annotate("\n".join(parts), (xi, yi), textcoords="offset points", xytext=(0, 14), ha=ha, va="bottom", fontsize=8,
                            arrowprops=dict(arrowstyle="-", color="0.5", lw=0.5),
                            bbox=dict(boxstyle="round,pad=0.2", fc="lightyellow", ec="0.6", lw=0.5))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(min(x) / 1.6, max(x) * 1.6)
        ax.set_ylim(ylo / 2, yhi * 12)
        ax.grid(True, which="both", alpha=0.25)
        ax.set_xlabel("pieces of the event")
        ax.set_title(f"spot, {tets} tets")
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    axes[0][0].set_ylabel("time per event (ms, median of the runs)")
    fig.suptitle("Fracture time per phase against pieces (bench_fracture); boxes: naive-loop / voro++ time over the library's", fontsize=11)
    fig.tight_layout()
    out = os.path.join(charts, "fracture_phases.png")
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"wrote {out}")

    # The two ratios against pieces.
    if "naive_ratio" in rows[0] or "voro_ratio" in rows[0]:
        fig, ax = plt.subplots(figsize=(6.5, 4.6))
        for tets, ls in zip(meshes, ["-", "--", ":", "-."]):
            rs = sorted((r for r in rows if int(num(r, "tets")) == tets), key=lambda r: num(r, "pieces"))
            x = [num(r, "pieces") for r in rs]
            for key, label, colour in [("naive_ratio", "naive loop / library (points + split)", "tab:red"),
                                       ("voro_ratio", "voro++ / library (points + split + pieces)", "tab:blue")]:
                y = [num(r, key, 0) for r in rs]
                if any(v > 0 for v in y):
                    ax.plot(x, y, marker="o", ls=ls, color=colour, label=f"{label}, {tets} tets")
        ax.axhline(1, color="0.4", lw=0.8)
        ax.text(min(num(r, "pieces") for r in rows), 1.08, "equal time", fontsize=8, color="0.3")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.25)
        ax.set_xlabel("pieces of the event")
        ax.set_ylabel("time ratio, other / library (> 1: library faster)")
        ax.set_title("The same events: naive loop and voro++ against the library")
        ax.legend(fontsize=7.5)
        fig.tight_layout()
        out = os.path.join(charts, "fracture_phases_ratios.png")
        fig.savefig(out, dpi=120)
        plt.close(fig)
        print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
