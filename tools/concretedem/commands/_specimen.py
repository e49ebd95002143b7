"""Options the subcommands of the material tests share (cdem dynamic, triaxial, confinement):
the specimen, its parameter file, the fractions of fc of the confined tests."""

from ..errors import InputError


def add_specimen_options(p, required=True):
    """--data, --length, --radius, --potential (required unless `required` is False)."""
    p.add_argument("--data", required=required,
                   help="the specimen's data file (a cylinder about z)")
    p.add_argument("--length", type=float, required=required,
                   help="specimen height along z (m)")
    p.add_argument("--radius", type=float, required=required, help="specimen radius (m)")
    p.add_argument("--potential", required=required, help="the parameter file (.concrete)")


def parse_fractions(text):
    """The lateral pressures of --fractions, as fractions of fc: numbers in [0, 1), 0 among
    them (k is measured against the unconfined test)."""
    try:
        fractions = [float(w) for w in text.split(",") if w.strip()]
    except ValueError:
        raise InputError(f"--fractions '{text}': not a comma-separated list of numbers") from None
    bad = [f for f in fractions if not 0.0 <= f < 1.0]
    if bad:
        raise InputError(f"--fractions: {bad[0]:g} must lie in [0, 1) (sigma3 / fc; a "
                         "negative value would be a tensile pressure)")
    if 0.0 not in fractions:
        raise InputError("--fractions must include 0: k is measured against the unconfined test")
    return fractions
