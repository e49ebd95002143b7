#!/usr/bin/env python3
"""Plots one thermo column against another from a LAMMPS log file (all runs concatenated).

    plot_thermo.py log.lammps --x v_strain --y v_stress --output curve.png
"""

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from concretedem.lammpsio import read_thermo  # noqa: E402


def columns(log, xname, yname):
    """The two columns over all runs of the log that have both."""
    runs = [r for r in read_thermo(log) if xname in r and yname in r]
    if not runs:
        raise SystemExit(f"{log}: no thermo block has both columns {xname!r} and {yname!r}")
    return (np.concatenate([r[xname] for r in runs]), np.concatenate([r[yname] for r in runs]))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("log")
    p.add_argument("--x", required=True, help="thermo column on the horizontal axis")
    p.add_argument("--y", required=True, help="thermo column on the vertical axis")
    p.add_argument("--xlabel")
    p.add_argument("--ylabel")
    p.add_argument("--output", required=True, help="image file (.png, .pdf)")
    a = p.parse_args(argv)
    x, y = columns(a.log, a.x, a.y)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(x, y, "-")
    ax.set_xlabel(a.xlabel or a.x)
    ax.set_ylabel(a.ylabel or a.y)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.output, dpi=120)
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
