"""Where the chart scripts read and write: bench/results and bench/charts unless the command line
names other directories (argv[1], argv[2]), and how they save a figure."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def directories():
    """(results_dir, charts_dir) from the command line or the defaults."""
    results = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "results")
    charts = sys.argv[2] if len(sys.argv) > 2 else os.path.join(HERE, "charts")
    return results, charts


def save(fig, charts, name):
    """Lays out and writes `fig` as charts/name at the charts' resolution; prints the path."""
    fig.tight_layout()
    os.makedirs(charts, exist_ok=True)
    path = os.path.join(charts, name)
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")
