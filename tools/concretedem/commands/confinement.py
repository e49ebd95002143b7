"""The confinement study: ft, fc, k and the uniaxial criteria of variants of a parameter file.

For each variant (the parameter file with some of its link-law keywords or coefficients
changed; --list names them) a quasi-static tension test in uniaxial stress (in.uniaxial) and
confined compressions at the lateral pressures --fractions x fc (in.triaxial; the one at 0 is
the uniaxial compression), then one table row per variant: ft, fc, fc/ft, k = (sigma1 - fc) /
sigma3 at each pressure, and how many of doc/compression.md's seven uniaxial criteria it
meets. Writes OUT/confinement.md and OUT/confinement.json; with --doc, the table also replaces
the one between the page's "<!-- confinement table: begin/end -->" markers. A variant whose
runs have finished in OUT is read again, not run.

    cdem confinement --data examples/specimens/spalling.data --length 0.12 --radius 0.02 \\
        --potential potentials/spalling-42.concrete --variants file,sat-2c,crush-60 \\
        --fractions 0,0.1 --jobs 2 --out confinement-spalling --doc doc/confinement.md
"""

from pathlib import Path

from ..cli import add_command
from ..confinement_study import VARIANTS, Study, replace_table, run_study
from ..errors import InputError


def register(subparsers):
    p = add_command(subparsers, "confinement", __doc__)
    p.add_argument("--data", help="the specimen's data file (a cylinder about z)")
    p.add_argument("--length", type=float, help="specimen height along z (m)")
    p.add_argument("--radius", type=float, help="specimen radius (m)")
    p.add_argument("--potential", help="the parameter file the variants change")
    p.add_argument("--variants", default="file", help="comma-separated variant names")
    p.add_argument("--fractions", default="0,0.05,0.1,0.2",
                   help="lateral pressures as fractions of fc, comma-separated (0 included)")
    p.add_argument("--strain-rate", type=float, default=1.0, help="strain rate of the tests (1/s)")
    p.add_argument("--jobs", type=int, default=1, help="variants run at once")
    p.add_argument("--out", default="confinement", help="folder of the runs and the table")
    p.add_argument("--doc", help="a doc page whose marked confinement table is replaced")
    p.add_argument("--table-name", default="confinement table",
                   help="the name in the page's markers")
    p.add_argument("--list", action="store_true", help="list the variants and exit")
    p.set_defaults(func=run)


def run(args):
    if args.list:
        for name, (what, law) in VARIANTS.items():
            print(f"{name:20s} {what} ({law or 'no change'})")
        return 0
    for name in ("data", "length", "radius", "potential"):
        if getattr(args, name) is None:
            raise InputError(f"--{name} is required (except with --list)")
    try:
        fractions = tuple(float(w) for w in args.fractions.split(",") if w.strip())
    except ValueError:
        raise InputError(f"--fractions '{args.fractions}': not a list of numbers") from None
    if any(not 0.0 <= f < 1.0 for f in fractions):
        raise InputError(f"--fractions {args.fractions}: each must lie in [0, 1) (sigma3 / fc)")
    Path(args.out).mkdir(parents=True, exist_ok=True)
    study = Study(Path(args.data), args.length, args.radius, Path(args.potential),
                  fractions=fractions, strain_rate=args.strain_rate, out=Path(args.out))
    names = [n for n in args.variants.split(",") if n]
    _, text = run_study(study, names, jobs=args.jobs)
    print(text)
    if args.doc:
        replace_table(args.doc, args.table_name, text)
        print(f"wrote the table into {args.doc}")
    return 0
