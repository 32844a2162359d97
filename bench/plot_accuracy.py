#!/usr/bin/python3
"""Chart 2 of issue 7: speed against accuracy of the impact analysis, and the piece-count spread
against mesh resolution, from bench_accuracy's CSVs (bench/results/accuracy.csv,
accuracy_pieces.csv; `build/bench/bench_accuracy --hertz --prefix bench/results/accuracy`).

accuracy_speed.png   time per impact (load + solve + strain energy; x, log) against the
                     strain-energy error |E_S - E_ref| / E_ref (y, log), E_ref the finest mesh's
                     energy in the same mode; one marker per (resolution, mode, backend) of the
                     fixed-patch load; the Pareto front (no other configuration both faster and
                     more accurate) joined and circled. Right panel: the same against the prepare
                     time (paid once per body, not per impact).
accuracy_energy.png  E_S against tets for the fixed patch and the Hertz patch (both modes): the
                     first converges, the second grows with refinement.
accuracy_pieces.png  pieces of the fracture (median and min-max over the seeds, box = quartiles)
                     against tets, for each load and tensile-strength criterion.

    /usr/bin/python3 bench/plot_accuracy.py [results_dir] [charts_dir]
"""
import csv
import math
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import ticker  # noqa: E402

BACKEND_COLOUR = {"cholmod": "tab:blue", "eigen-ldlt": "tab:orange", "pcg": "tab:green"}
MODE_MARKER = {"linear": "o", "corotational": "^"}


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def with_errors(rows):
    """Adds 'error' to each row: against the finest mesh's energy of the same load and mode, from
    the first backend listed at that mesh (the CSV's order: the benchmark's reference backend)."""
    finest = max(int(r["target_tets"]) for r in rows)
    ref = {}
    for r in rows:
        if int(r["target_tets"]) == finest:
            ref.setdefault((r["load"], r["mode"]), (float(r["energy_J"]), r["backend"], int(r["tets"])))
    for r in rows:
        e = ref.get((r["load"], r["mode"]))
        r["error"] = abs(float(r["energy_J"]) - e[0]) / e[0] if e else float("nan")
        r["reference"] = e
    return ref


def extrapolate(ns, es):
    """Richardson-style estimate from the three finest meshes: E(N) = E_inf - C N^-q. Returns
    (E_inf, q), or None when the three energies are not monotone (no such fit)."""
    if len(ns) < 3:
        return None
    (n1, n2, n3), (e1, e2, e3) = ns[-3:], es[-3:]
    d1, d2 = e2 - e1, e3 - e2
    if d1 == 0 or d2 / d1 <= 0:
        return None
    target = d2 / d1

    def f(q):
        return (n3 ** -q - n2 ** -q) / (n2 ** -q - n1 ** -q) - target

    lo, hi = 1e-3, 4.0
    if f(lo) * f(hi) > 0:
        return None
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        (lo, hi) = (mid, hi) if f(lo) * f(mid) > 0 else (lo, mid)
    q = 0.5 * (lo + hi)
    c = d2 / (n2 ** -q - n3 ** -q)
    return e3 + c * n3 ** -q, q


def pareto(points):
    """Indices of the non-dominated points (minimise both coordinates)."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], float("inf")
    for i in order:
        if points[i][1] < best * (1 - 1e-6):
            front.append(i)
            best = points[i][1]
    return front


def speed_panel(ax, rows, xkey, xlabel, label_tets, min_key=None):
    pts = [(float(r[xkey]), r["error"]) for r in rows]
    if min_key and min_key in rows[0]:  # whisker from the fastest run to the median
        for r, (x, y) in zip(rows, pts):
            ax.plot([float(r[min_key]), x], [y, y], color=BACKEND_COLOUR.get(r["backend"], "gray"), lw=0.9, alpha=0.6, zorder=1)
    for r, (x, y) in zip(rows, pts):
        ax.scatter(x, y, marker=MODE_MARKER.get(r["mode"], "s"), color=BACKEND_COLOUR.get(r["backend"], "gray"), s=38,
                   edgecolor="black" if r["converged"] == "1" else "red", linewidth=0.4, zorder=3)
    front = pareto(pts)
    fx = [pts[i][0] for i in front]
    fy = [pts[i][1] for i in front]
    ax.step(fx, fy, where="post", color="crimson", lw=1.2, zorder=2)
    ax.scatter(fx, fy, s=150, facecolor="none", edgecolor="crimson", lw=1.4, zorder=4)
    if label_tets:  # tets next to the CHOLMOD linear markers (one series, to keep it readable)
        for r, (x, y) in zip(rows, pts):
            if r["backend"] == rows[0]["backend"] and r["mode"] == "linear":
                ax.annotate(f"{int(r['tets']):,}", (x, y), textcoords="offset points", xytext=(-6, -11), ha="right", fontsize=7,
                            color="0.25")
    ax.set_xscale("log")
    ax.set_yscale("log")
    percent = ticker.FuncFormatter(lambda v, _: f"{100 * v:.3g}%")
    ax.yaxis.set_major_locator(ticker.LogLocator(subs=(1, 2, 5)))
    ax.yaxis.set_major_formatter(percent)
    ax.yaxis.set_minor_formatter(ticker.NullFormatter())
    ax.grid(True, which="both", alpha=0.25)
    ax.set_xlabel(xlabel)
    return [rows[i] for i in front]


def chart_speed(rows, ref, charts, machine):
    load = rows[0]["load"]
    # The finest mesh is the reference: its rows' "errors" are solver round-off (<1e-7), not discretization.
    finest = max(int(r["tets"]) for r in rows if r["load"] == load)
    rs = [r for r in rows if r["load"] == load and int(r["tets"]) != finest and not math.isnan(r["error"])]
    if not rs:
        return
    fig, axes = plt.subplots(1, 2, figsize=(13.5, 6.2), sharey=True)
    front = speed_panel(axes[0], rs, "impact_ms", "time per impact: load + solve + strain energy (ms; marker: median, whisker: fastest run)",
                        True, "impact_min_ms")
    for r in rs:
        r["first_ms"] = float(r["prepare_ms"]) + float(r["impact_ms"])
    front_p = speed_panel(axes[1], rs, "first_ms", "prepare (elements, assembly, factorization) + one impact (ms, medians)", True)
    axes[0].set_ylabel("strain-energy error |E_S - E_ref| / E_ref against the finest mesh, same mode")
    axes[0].set_title("per impact")
    axes[1].set_title("a body hit for the first time: prepare + impact")
    (e, backend, tets) = ref[(load, "linear")] if (load, "linear") in ref else next(iter(ref.values()))
    fig.suptitle(f"Speed against accuracy: spot, 1 m side drop, {load} load; reference {tets:,} tets ({backend}), "
                 f"E_S = {e:.1f} J (linear)\n{machine}", fontsize=10.5)
    handles = [plt.Line2D([], [], ls="", marker="s", color=c, markersize=8, label=b) for b, c in BACKEND_COLOUR.items()
               if any(r["backend"] == b for r in rs)]
    handles += [plt.Line2D([], [], ls="", marker=m, color="0.4", markersize=8, label=mode) for mode, m in MODE_MARKER.items()]
    handles += [plt.Line2D([], [], color="crimson", marker="o", markerfacecolor="none", markersize=11, label="Pareto front")]
    handles += [plt.Line2D([], [], ls="", marker="o", color="white", markeredgecolor="red", markersize=8,
                           label="red edge: not converged")]
    axes[0].legend(handles=handles, fontsize=8, loc="lower left")
    fig.tight_layout()
    out = os.path.join(charts, "accuracy_speed.png")
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"wrote {out}")
    for name, key, f in (("per impact", "impact_ms", front), ("prepare + impact", "first_ms", front_p)):
        print(f"Pareto front ({name}): " + "; ".join(
            f"{int(r['tets'])} {r['mode']} {r['backend']} ({float(r[key]):.3g} ms, {100 * r['error']:.3g}%)" for r in f))


def chart_energy(rows, charts, machine):
    near_key = "energy_within_0.25m_J"
    two = near_key in rows[0]
    fig, axes = plt.subplots(1, 2 if two else 1, figsize=(13.5 if two else 7.5, 5.4), squeeze=False)
    ax = axes[0][0]
    first = rows[0]["backend"]
    for load, ls in zip(sorted({r["load"] for r in rows}, key=lambda s: s != rows[0]["load"]), ["-", "--", ":"]):
        for mode in MODE_MARKER:
            rs = sorted((r for r in rows if r["load"] == load and r["mode"] == mode and r["backend"] == first),
                        key=lambda r: int(r["tets"]))
            if rs:
                ns, es = [int(r["tets"]) for r in rs], [float(r["energy_J"]) for r in rs]
                line, = ax.plot(ns, es, ls=ls, marker=MODE_MARKER[mode], label=f"{load}, {mode}")
                fit = extrapolate(ns, es)
                if fit:
                    print(f"extrapolated E_S ({load}, {mode}): {fit[0]:.1f} J, E(N) = E_inf - C N^-{fit[1]:.2f}; "
                          f"finest mesh {es[-1]:.1f} J ({100 * abs(es[-1] - fit[0]) / fit[0]:.2g}% below)")
                    if mode == "linear":
                        ax.axhline(fit[0], color=line.get_color(), lw=0.8, ls=":")
                        ax.annotate(f"extrapolated {fit[0]:.0f} J (order {fit[1]:.2f} in N)", (ns[0], fit[0]),
                                    textcoords="offset points", xytext=(0, 4), fontsize=7.5, color=line.get_color())
                else:
                    print(f"no extrapolation for ({load}, {mode}): the three finest energies are not monotone or do not fit")
    ax.set_xscale("log")
    ax.set_xlabel("tets")
    ax.set_ylabel("strain energy E_S of the impact (J)")
    ax.set_title(f"Strain energy against resolution ({first}): the fixed patch levels off,\n"
                 "the Hertz patch (raised to one surface triangle) keeps growing", fontsize=10)
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=8)
    if two:  # where the energy is: near the contact or far from it (fixed-patch load, linear)
        ax2 = axes[0][1]
        rs = sorted((r for r in rows if r["load"] == rows[0]["load"] and r["mode"] == "linear" and r["backend"] == first),
                    key=lambda r: int(r["tets"]))
        ns = [int(r["tets"]) for r in rs]
        near = [float(r[near_key]) for r in rs]
        mid = [float(r["energy_within_0.5m_J"]) - float(r[near_key]) for r in rs]
        far = [float(r["energy_J"]) - float(r["energy_within_0.5m_J"]) for r in rs]
        ax2.stackplot(ns, near, mid, far, labels=["tets within 0.25 m of the contact", "0.25 - 0.5 m", "beyond 0.5 m (legs, head, ...)"],
                      colors=["tab:red", "tab:orange", "tab:gray"], alpha=0.75)
        ax2.set_xscale("log")
        ax2.set_xlabel("tets")
        ax2.set_ylabel("strain energy (J), stacked by tet-centroid distance from the contact")
        ax2.set_title(f"Where the energy is: {rows[0]['load']} load, linear", fontsize=10)
        ax2.grid(True, which="both", alpha=0.25)
        ax2.legend(fontsize=8, loc="upper left")
        for n, a, b, c in zip(ns, near, mid, far):
            print(f"  {n:7d} tets: E_S {a + b + c:8.1f} J = {a:7.1f} within 0.25 m + {b:7.1f} to 0.5 m + {c:7.1f} beyond")
    fig.tight_layout()
    out = os.path.join(charts, "accuracy_energy.png")
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"wrote {out}")


def chart_pieces(pieces, charts, machine):
    groups = {}
    for r in pieces:
        key = (r["load"], float(r["strength_Pa"]), r.get("cut", "midpoint"))
        groups.setdefault(key, {}).setdefault(int(r["tets"]), []).append(int(r["pieces"]))
    fig, ax = plt.subplots(figsize=(8, 5.2))
    keys = sorted(groups, key=lambda k: (k[0] != pieces[0]["load"], k[2] != "midpoint", -k[1]))
    shift = {k: 1.0 + 0.045 * (i - (len(keys) - 1) / 2) for i, k in enumerate(keys)}  # side by side on the log axis
    for k in keys:
        load, sigma, cut = k
        g = groups[k]
        xs = sorted(g)
        med = [statistics.median(g[x]) for x in xs]
        lo = [m - min(g[x]) for x, m in zip(xs, med)]
        hi = [max(g[x]) - m for x, m in zip(xs, med)]
        crit = f"strength {sigma / 1e6:g} MPa" if sigma > 0 else "energy only"
        budget = sorted(x for x in xs if 2 * sum(int(r["points_budget_reached"]) for r in pieces
                                                 if (r["load"], float(r["strength_Pa"]), r.get("cut", "midpoint")) == k
                                                 and int(r["tets"]) == x) >= len(g[x]))
        if budget:
            crit += f";\n  points budget hit from {budget[0]:,} tets"
        xs_s = [x * shift[k] for x in xs]
        line = ax.errorbar(xs_s, med, yerr=[lo, hi], marker="o", capsize=3, ls="-" if load == pieces[0]["load"] else "--",
                           label=f"{load} load, {crit}, {cut} cuts")
        colour = line[0].get_color()
        for x, xv in zip(xs, xs_s):  # interquartile box
            q = statistics.quantiles(g[x], n=4) if len(g[x]) > 1 else [g[x][0]] * 3
            ax.add_patch(plt.Rectangle((xv / 1.04, q[0]), xv * 1.04 - xv / 1.04, max(q[2] - q[0], 0.01), fill=False, ec=colour, lw=0.8))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(0.8, None)
    ax.yaxis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    ax.set_xlabel("tets")
    n = len(next(iter(next(iter(groups.values())).values())))
    gc = float(pieces[0]["Gc"])
    ax.set_ylabel("pieces (median; bars min-max, boxes quartiles; 1 = no break)")
    ax.set_title(f"Is the fracture mesh-independent? The same impact (spot, 1 m side drop) on each mesh,\n"
                 f"Gc {gc:g} J/m², {pieces[0].get('material', 'porcelain')}, {n} seeds per mesh", fontsize=10)
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    out = os.path.join(charts, "accuracy_pieces.png")
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"wrote {out}")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    results = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "results")
    charts = sys.argv[2] if len(sys.argv) > 2 else os.path.join(here, "charts")
    path = os.path.join(results, "accuracy.csv")
    if not os.path.exists(path):
        print(f"plot_accuracy: {path} not found: run build/bench/bench_accuracy --hertz --prefix bench/results/accuracy", file=sys.stderr)
        return 1
    os.makedirs(charts, exist_ok=True)
    machine = "2 cores shared with other jobs, Debian 12, GCC 12, Release"
    log = os.path.join(results, "accuracy.txt")
    if os.path.exists(log):
        with open(log) as f:
            first = f.readline()
        if "OPENBLAS_NUM_THREADS=" in first:
            machine += ", OpenBLAS " + first.split("OPENBLAS_NUM_THREADS=")[1].split()[0] + " thread(s)"
    machine += "; medians of up to 5 runs"
    rows = read(path)
    ref = with_errors(rows)
    chart_speed(rows, ref, charts, machine)
    chart_energy(rows, charts, machine)
    ppath = os.path.join(results, "accuracy_pieces.csv")
    if os.path.exists(ppath):
        pieces = read(ppath)
        if pieces:
            chart_pieces(pieces, charts, machine)
    return 0


if __name__ == "__main__":
    sys.exit(main())
