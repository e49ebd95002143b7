"""Homogeneous dynamic test: the assembly's strength against strain rate, beside material laws.

Runs examples/calibration/in.dynamic (every element starts with the velocity field of the
strain rate, the end layers move at +-edot L / 2 from t = 0, no damping: no loading wave) at
each rate, then tabulates the peak, its DIF against the quasi-static strength, the strain at
the peak and where the stress has fallen to 10 % of it, the work to separation and the energy
dissipated by damage per unit cross-section, per broken link, and the links broken and
softening, beside the DIFs of CEB-FIP 1990, fib Model Code 2010 and (in tension) Malvar and
Crawford 1998 at the same rate. Writes OUT/dynamic.md, OUT/dynamic.csv and OUT/dynamic.png;
each run's files are in OUT/edot-RATE/.

    cdem dynamic --data examples/specimens/spalling.data --length 0.12 --radius 0.02 \\
        --potential potentials/spalling-42.concrete --mode tension \\
        --rates 1,10,35.9,70.4,150 --rate-law "rate hentz tau auto" --out dyn-hentz

The quasi-static strength (the DIF's denominator) and the concrete's fc (for the laws) come
from the parameter file's header (its 'measured:' ft or fc and the 'concrete:' fc) unless
--static-strength and --fc give them.
"""

from pathlib import Path

from .. import figures
from ..cli import add_command
from ..concrete_file import read_header
from ..dynamic import MODES, analyse, check_rate, read_dynamic_curve, run_dynamic, table_rows
from ..errors import InputError
from ..rate_laws import LAWS
from ..tables import add_doc_options, markdown_table, publish, write_csv
from ._specimen import add_specimen_options


def register(subparsers):
    p = add_command(subparsers, "dynamic", __doc__)
    add_specimen_options(p)
    p.add_argument("--mode", choices=MODES, default="tension", help="the test's direction")
    p.add_argument("--rates", required=True,
                   help="strain rates (1/s), comma-separated, within 1e-2 to 1e3")
    p.add_argument("--rate-law", default="",
                   help="the pair style's rate law, e.g. 'rate hentz tau auto' (default: none)")
    p.add_argument("--law", default="", help="pair_coeff keywords after the parameter file")
    p.add_argument("--nu-field", type=float, default=0.0,
                   help="initial lateral velocity field -+NU edot r (0: at rest across the axis)")
    p.add_argument("--static-strength", type=float,
                   help="quasi-static strength of the DIF (Pa; default: the file's measured "
                        "ft in tension, fc in compression)")
    p.add_argument("--fc", type=float,
                   help="the concrete's compressive strength for the laws (Pa; default: the "
                        "file's target fc)")
    p.add_argument("--nprocs", type=int, default=1, help="MPI ranks of each run")
    p.add_argument("--reuse", action="store_true",
                   help="analyse the curve of a rate already run in OUT instead of running it")
    p.add_argument("--out", default="dynamic", help="folder of the results")
    add_doc_options(p, "dynamic table")
    p.set_defaults(func=run)


def parse_rates(text):
    try:
        rates = [float(w) for w in text.split(",") if w.strip()]
    except ValueError:
        raise InputError(f"--rates '{text}': not a comma-separated list of numbers") from None
    if not rates:
        raise InputError("--rates: no strain rate given")
    for r in rates:
        check_rate(r)
    return rates


def strengths(args):
    header = read_header(args.potential)
    key = "ft" if args.mode == "tension" else "fc"
    static = args.static_strength or header["measured"].get(key)
    fc = args.fc or header["target"].get("fc")
    if not static:
        raise InputError(f"{args.potential}: no measured {key} in its header: give "
                         f"--static-strength")
    if not fc:
        raise InputError(f"{args.potential}: no target fc in its header: give --fc")
    return static, fc


def run(args):
    rates = parse_rates(args.rates)
    static, fc = strengths(args)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    area = 3.141592653589793 * args.radius ** 2
    results, curves = [], []
    for edot in rates:
        work = out / f"edot-{edot:g}"
        curve = work / "dynamic.curve"
        if args.reuse and curve.exists():
            result = analyse(read_dynamic_curve(curve), args.mode, edot, args.length, area)
        else:
            result, curve = run_dynamic(args.data, args.length, args.radius, args.potential,
                                        work, mode=args.mode, edot=edot, rate=args.rate_law,
                                        law=args.law, nu_field=args.nu_field,
                                        nprocs=args.nprocs)
        results.append(result)
        curves.append(read_dynamic_curve(curve))
        print(f"edot {edot:g} 1/s: peak {result.peak / 1e6:.2f} MPa (DIF "
              f"{result.dif(static):.2f}) at strain {result.strain_at_peak:.3e}, "
              + (f"10 % of the peak at {result.strain_separated:.3e}" if result.separated
                 else "stress not below 10 % of the peak"), flush=True)
    laws = LAWS[args.mode]
    rows = table_rows(results, static, laws, fc)
    write_csv(out / "dynamic.csv", rows)
    what = "tensile" if args.mode == "tension" else "compressive"
    text = (f"Homogeneous dynamic {args.mode} of `{args.data}` with `{args.potential}`"
            f"{' ' + args.law if args.law else ''}, "
            f"{args.rate_law or 'no rate law'}; DIF against the quasi-static {what} strength "
            f"{static / 1e6:.2f} MPa; the laws for fc = {fc / 1e6:.1f} MPa.\n\n"
            + markdown_table(rows))
    (out / "dynamic.md").write_text(text)
    publish(args, text)
    draw(out / "dynamic.png", results, curves, static, fc, laws, args.mode)
    print(f"wrote {out / 'dynamic.md'}, {out / 'dynamic.csv'}, {out / 'dynamic.png'}")


def draw(path, results, curves, static, fc, laws, mode):
    import numpy as np
    plt = figures.pyplot()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for r, c in zip(results, curves):
        ax1.plot(np.asarray(c["v_strain"]) * 1e3, np.asarray(c["v_stress"]) / 1e6, lw=1.1,
                 label=f"{r.edot:g} 1/s")
    ax1.set_xlabel("strain (1e-3)")
    ax1.set_ylabel(("tensile" if mode == "tension" else "compressive") + " stress (MPa)")
    ax1.set_title("stress against strain")
    ax1.legend(fontsize=8)
    edots = np.array([r.edot for r in results])
    lo, hi = edots.min() / 2, edots.max() * 2
    grid = np.logspace(np.log10(lo), np.log10(hi), 200)
    for name, law in laws:
        ax2.plot(grid, law(grid, fc), "-", lw=1.0, label=name)
    ax2.plot(edots, [r.dif(static) for r in results], "ko", label="assembly")
    ax2.set_xscale("log")
    ax2.set_xlim(lo, hi)
    ax2.set_xlabel("strain rate (1/s)")
    ax2.set_ylabel("dynamic increase factor")
    ax2.set_title(f"peak stress over the quasi-static {static / 1e6:.2f} MPa")
    from matplotlib.ticker import FuncFormatter
    ax2.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
