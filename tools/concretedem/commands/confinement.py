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
from ..confinement_study import VARIANTS, Study, run_study
from ..errors import InputError
from ..tables import add_doc_options, publish
from ._specimen import add_specimen_options, parse_fractions


def register(subparsers):
    p = add_command(subparsers, "confinement", __doc__)
    add_specimen_options(p, required=False)    # not with --list
    p.add_argument("--variants", default="file", help="comma-separated variant names")
    p.add_argument("--fractions", default="0,0.05,0.1,0.2",
                   help="lateral pressures as fractions of fc, comma-separated (0 included)")
    p.add_argument("--strain-rate", type=float, default=1.0, help="strain rate of the tests (1/s)")
    p.add_argument("--jobs", type=int, default=1, help="variants run at once")
    p.add_argument("--out", default="confinement", help="folder of the runs and the table")
    add_doc_options(p, "confinement table")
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
    fractions = tuple(parse_fractions(args.fractions))
    Path(args.out).mkdir(parents=True, exist_ok=True)
    study = Study(Path(args.data), args.length, args.radius, Path(args.potential),
                  fractions=fractions, strain_rate=args.strain_rate, out=Path(args.out))
    names = [n for n in args.variants.split(",") if n]
    _, text = run_study(study, names, jobs=args.jobs)
    publish(args, text)
    return 0
