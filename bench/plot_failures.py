#!/usr/bin/python3
"""Charts of where naive methods fail (issue 7, chart 4) from bench_failures' CSVs.

Usage: /usr/bin/python3 bench/plot_failures.py [--results bench/results] [--charts bench/charts]
Reads failure_rotation.csv, failure_refinement.csv and failure_dt.csv; writes
failure_rotation.png, failure_refinement.png and failure_dt.png. Needs matplotlib (Debian:
python3-matplotlib, for /usr/bin/python3).
"""
import argparse
import csv
import os
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def rotation(results, charts):
    r = rows(os.path.join(results, "failure_rotation.csv"))
    angle = [float(x["angle_deg"]) for x in r]
    lin = [float(x["linear_energy_J"]) for x in r]
    cor = [float(x["corotational_energy_J"]) for x in r]
    exact = float(r[0]["exact_energy_J"])
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.semilogy(angle, lin, "o-", color="tab:red", label="linear (R = I)")
    ax.semilogy(angle, cor, "s-", color="tab:blue", label="corotational (library)")
    ax.axhline(exact, color="k", ls=":", lw=1, label="exact (unrotated energy)")
    ax.set_xlabel("rotation of the body (degrees)")
    ax.set_ylabel("strain energy of the same impact (J)")
    ax.set_title("Large rotation: linear FEM invents strain energy")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(charts, "failure_rotation.png"), dpi=130)
    plt.close(fig)


def refinement(results, charts):
    r = rows(os.path.join(results, "failure_refinement.csv"))
    h = [float(x["h_m"]) for x in r]
    tets = [int(x["tets"]) for x in r]
    patch = [float(x["patch_energy_J"]) for x in r]
    point = [float(x["point_energy_J"]) for x in r]
    clamped = [x["patch_clamped"] == "1" for x in r]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.loglog(tets, point, "o-", color="tab:red", label="point load (nearest node)")
    ax.loglog(tets, patch, "s-", color="tab:blue", label="Hertz patch load (library)")
    for t, p, c in zip(tets, patch, clamped):
        if c:
            ax.plot([t], [p], "x", color="k", ms=9)
    ax.set_xlabel("tets (0.4 m cube, h = 0.4 m / n)")
    ax.set_ylabel("strain energy of the same impact (J)")
    ax.set_title("Mesh refinement: a point load's energy does not converge")
    ax.legend(title="x: patch widened to one triangle" if any(clamped) else None)
    ax.grid(True, which="both", alpha=0.3)
    sec = ax.secondary_xaxis("top", functions=(lambda t: t, lambda t: t))
    sec.set_ticks(tets)
    sec.set_xticklabels([f"{x * 100:.1f}" for x in h], fontsize=7)
    sec.set_xlabel("h (cm)", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(charts, "failure_refinement.png"), dpi=130)
    plt.close(fig)


def dt(results, charts):
    r = rows(os.path.join(results, "failure_dt.csv"))
    engines = sorted({x["engine"] for x in r})
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    colors = {"bullet": "tab:blue", "ode": "tab:green"}
    for engine in engines:
        for method, style, label in (("hertz", "s-", "Hertz contact time (library)"), ("impulse_over_dt", "o--", "impulse / dt")):
            energy = defaultdict(list)
            pieces = defaultdict(list)
            for x in r:
                if x["engine"] == engine and x["method"] == method and float(x.get("tensile_strength_Pa", 0)) == 0:
                    energy[float(x["hz"])].append(float(x["strain_energy_uncapped_J"]))
                    pieces[float(x["hz"])].append(int(x["pieces"]))
            hz = sorted(energy)
            med = lambda v: sorted(v)[len(v) // 2]
            c = colors.get(engine, None)
            axes[0].loglog(hz, [med(energy[f]) for f in hz], style, color=c, label=f"{engine}: {label}")
            axes[1].semilogx(hz, [med(pieces[f]) for f in hz], style, color=c, label=f"{engine}: {label}")
            lo = [min(pieces[f]) for f in hz]
            hi = [max(pieces[f]) for f in hz]
            axes[1].fill_between(hz, lo, hi, color=c, alpha=0.12)
        # The library with glass's tensile strength (45 MPa) as well: a crack also needs the stress.
        strong = defaultdict(list)
        for x in r:
            if x["engine"] == engine and x["method"] == "hertz" and float(x.get("tensile_strength_Pa", 0)) > 0:
                strong[float(x["hz"])].append(int(x["pieces"]))
        if strong:
            hz = sorted(strong)
            axes[1].semilogx(hz, [sorted(strong[f])[len(strong[f]) // 2] for f in hz], ":", marker="^", color=colors.get(engine),
                             label=f"{engine}: Hertz, with glass's 45 MPa strength")
    axes[0].set_xlabel("engine step rate (Hz)")
    axes[0].set_ylabel("strain energy before the cap (J); energy criterion only")
    axes[0].set_title("Force from the impulse: energy against the step")
    axes[1].set_xlabel("engine step rate (Hz)")
    axes[1].set_ylabel("pieces (median, band: min-max over seeds)")
    axes[1].set_title("... and the fracture it gives")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(charts, "failure_dt.png"), dpi=130)
    plt.close(fig)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--results", default=os.path.join(here, "results"))
    p.add_argument("--charts", default=os.path.join(here, "charts"))
    a = p.parse_args()
    os.makedirs(a.charts, exist_ok=True)
    rotation(a.results, a.charts)
    refinement(a.results, a.charts)
    dt(a.results, a.charts)
    print("wrote", ", ".join(os.path.join(a.charts, f"failure_{n}.png") for n in ("rotation", "refinement", "dt")))


if __name__ == "__main__":
    main()
