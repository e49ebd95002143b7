"""Confined compression: the assembly's peak against lateral pressure and the slope k.

Runs examples/calibration/in.triaxial (a membrane pressure sigma3 ramped with a hydrostatic
axial strain, then axial compression at that pressure between lubricated platens, quasi-static)
at each pressure, then tabulates sigma1 at the peak, k = (sigma1 - fc) / sigma3 against the
unconfined test, the strains and the links broken and softening at the peak, beside concrete's
k of 3.5-5.5 (Richart, Brandtzaeg and Brown 1928: 4.1). Writes OUT/triaxial.md,
OUT/triaxial.csv and OUT/triaxial.png; each run's files are in OUT/p-FRACTION/.

    cdem triaxial --data examples/specimens/spalling.data --length 0.12 --radius 0.02 \\
        --potential potentials/spalling-42.concrete --fractions 0,0.05,0.1,0.2 --out tri

The pressures are the fractions of the concrete's fc (the file's target fc unless --fc); the
hydrostatic stage uses the file's measured E and its target nu unless --E and --nu.
"""

from pathlib import Path

from .. import figures
from ..cli import add_command
from ..concrete_file import read_header
from ..errors import InputError
from ..tables import add_doc_options, markdown_table, publish, write_csv
from ..triaxial import (CONCRETE_K, analyse, confinement_slopes, read_triaxial_curve,
                        run_triaxial)
from ._specimen import add_specimen_options, parse_fractions


def register(subparsers):
    p = add_command(subparsers, "triaxial", __doc__)
    add_specimen_options(p)
    p.add_argument("--law", default="", help="pair_coeff keywords after the parameter file")
    p.add_argument("--fractions", default="0,0.05,0.1,0.2",
                   help="lateral pressures as fractions of fc, comma-separated (0 included)")
    p.add_argument("--fc", type=float, help="fc (Pa; default: the file's target fc)")
    p.add_argument("--E", type=float, help="E of the hydrostatic stage (Pa; default: the "
                                           "file's measured E)")
    p.add_argument("--nu", type=float, help="nu of the hydrostatic stage (default: the file's "
                                            "target nu)")
    p.add_argument("--strain-rate", type=float, default=1.0, help="axial strain rate (1/s)")
    p.add_argument("--max-strain", type=float, default=1.2e-2,
                   help="the run stops at this axial strain")
    p.add_argument("--nprocs", type=int, default=1, help="MPI ranks of each run")
    p.add_argument("--reuse", action="store_true",
                   help="analyse the curve of a pressure already run in OUT instead of running it")
    p.add_argument("--out", default="triaxial", help="folder of the results")
    add_doc_options(p, "triaxial table")
    p.set_defaults(func=run)


def rows_of(results, fc):
    slopes = dict(confinement_slopes(results))
    rows = []
    for r in results:
        k = slopes.get(r.sigma3)
        rows.append({
            "sigma3 / fc": f"{r.sigma3 / fc:.3g}", "sigma3 (MPa)": f"{r.sigma3 / 1e6:.2f}",
            "sigma1 at the peak (MPa)": f"{r.sigma1 / 1e6:.1f}"
            + ("" if r.peak_reached else " (no peak: still rising)"),
            "k": "-" if k is None else f"{k:.2f}" + ("" if r.peak_reached else " or more"),
            "axial strain at the peak (1e-3)": f"{r.strain_at_peak * 1e3:.2f}",
            "lateral strain at the peak (1e-3)": f"{r.lateral_at_peak * 1e3:.2f}",
            "links broken at the peak (%)": f"{100 * r.broken_at_peak:.1f}",
            "links softening at the peak (%)": f"{100 * r.softening_at_peak:.1f}",
            "hydrostatic stage: sigma1 / p": "-" if r.hydrostatic_p <= 0 else
            f"{r.hydrostatic_sigma1 / r.hydrostatic_p:.3f}",
        })
    return rows


def run(args):
    fractions = parse_fractions(args.fractions)
    header = read_header(args.potential)
    fc = args.fc or header["target"].get("fc")
    E = args.E or header["measured"].get("E")
    nu = args.nu if args.nu is not None else header["target"].get("nu")
    for name, value in (("fc", fc), ("E", E), ("nu", nu)):
        if value is None:
            raise InputError(f"{args.potential}: its header gives no {name}: give --{name}")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    results, curves = [], []
    for f in fractions:
        work = out / f"p-{f:g}"
        curve = work / "triaxial.curve"
        if args.reuse and curve.exists():
            result = analyse(read_triaxial_curve(curve))
        else:
            result, curve = run_triaxial(args.data, args.length, args.radius, args.potential,
                                         work, f * fc, E, nu, strain_rate=args.strain_rate,
                                         law=args.law, max_strain=args.max_strain,
                                         nprocs=args.nprocs)
        results.append(result)
        curves.append(read_triaxial_curve(curve))
        print(f"sigma3 {result.sigma3 / 1e6:.2f} MPa: sigma1 {result.sigma1 / 1e6:.1f} MPa at "
              f"axial strain {result.strain_at_peak:.3e}"
              + ("" if result.peak_reached else " (no peak: still rising)"), flush=True)
    rows = rows_of(results, fc)
    write_csv(out / "triaxial.csv", rows)
    text = (f"Confined compression of `{args.data}` with `{args.potential}`"
            f"{' ' + args.law if args.law else ''}, axial strain rate {args.strain_rate:g} 1/s; "
            f"fc = {fc / 1e6:.1f} MPa (target), concrete's k {CONCRETE_K[0]}-{CONCRETE_K[1]}.\n\n"
            + markdown_table(rows))
    (out / "triaxial.md").write_text(text)
    publish(args, text)
    draw(out / "triaxial.png", results, curves, fc)
    print(f"wrote {out / 'triaxial.md'}, {out / 'triaxial.csv'}, {out / 'triaxial.png'}")


def draw(path, results, curves, fc):
    import numpy as np
    plt = figures.pyplot()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for r, c in zip(results, curves):
        dev = (np.asarray(c["v_sigma1"]) - np.asarray(c["v_p"])) / 1e6
        label = f"lateral pressure {r.sigma3 / 1e6:.1f} MPa"
        line, = ax1.plot(np.asarray(c["v_strain_gauge"]) * 1e3, dev, lw=1.1, label=label)
        ax1.plot(-np.asarray(c["v_lateral_strain"]) * 1e3, dev, "--", lw=1.0,
                 color=line.get_color())
    ax1.set_xlabel("strain (1e-3): axial (solid), lateral expansion to the left (dashed)")
    ax1.set_ylabel("axial minus lateral stress (MPa)")
    ax1.set_title("stress difference against strain")
    ax1.legend(fontsize=8)
    s3 = np.array([r.sigma3 for r in results]) / 1e6
    s1 = np.array([r.sigma1 for r in results]) / 1e6
    base = s1[s3 == 0][0]
    grid = np.linspace(0, s3.max() * 1.05 if s3.max() > 0 else 1, 20)
    ax2.fill_between(grid, base + CONCRETE_K[0] * grid, base + CONCRETE_K[1] * grid,
                     color="0.85", label=f"concrete, k = {CONCRETE_K[0]} to {CONCRETE_K[1]}")
    ax2.plot(grid, base + 4.1 * grid, "k--", lw=0.8, label="Richart et al. 1928, k = 4.1")
    reached = np.array([r.peak_reached for r in results])
    ax2.plot(s3[reached], s1[reached], "ko", label="assembly, peak")
    if (~reached).any():
        ax2.plot(s3[~reached], s1[~reached], "k^", mfc="none", label="assembly, still rising")
    ax2.set_xlabel("lateral pressure (MPa)")
    ax2.set_ylabel("axial stress at the peak (MPa)")
    ax2.set_title(f"peak against confinement (unconfined peak {base:.1f} MPa)")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
