"""The SHPB's quasi-static references (issue 20): the strength fc_ref of the SHPB specimen
tested quasi-statically between the same faces as in the SHPB (concretedem.faces), and the
DIF of an SHPB run against the reference of its faces, peak / fc_ref, beside peak / fc.

Pure functions: the references' file (read, write), the references given to `cdem shpb
--reference` (a value for every run, FACE=PA, or a file), the change of a strength when the
loading rate is halved, and the table of peak / fc_ref against the plateau strain rate for
each face condition. tools/shpb_reference.py runs the tests; `cdem shpb` writes the tables.
"""

import math
from dataclasses import dataclass, field
from pathlib import Path

from .errors import InputError
from .faces import FaceCondition
from .shpb_lab import table_cell

FC_REF_HEADER = "fc_ref (MPa)"
PAST_PEAK_HEADER = "past the peak (stress below 80 % of it)"

# the columns of the references' file: (key, header, format); 'face' and 'fc_ref' are the
# ones a reader needs, the others say how the reference was measured
REFERENCE_TABLE = (
    ("face", "face", "{}"),
    ("faces", "faces", "{}"),
    ("fc_ref", "fc_ref (MPa)", "{:.5g}"),
    ("strain_peak", "strain at peak", "{:.4g}"),
    ("past_peak", PAST_PEAK_HEADER, "{}"),
    ("strain_rate", "strain rate (1/s)", "{:g}"),
    ("fc_half", "fc_ref at half the rate (MPa)", "{:.5g}"),
    ("change_half", "change at half the rate (%)", "{:+.2f}"),
    ("strain_end", "strain at the end of the test", "{:.4g}"),
    ("steps", "steps", "{:d}"),
    ("run_time", "run time (s)", "{:.4g}"),
    ("run_time_half", "run time at half the rate (s)", "{:.4g}"),
)


def halving_change(strength, strength_half):
    """The relative change of a strength when the loading rate is halved:
    (at half the rate - at the rate) / at the rate."""
    if not strength > 0:
        raise ValueError(f"strength {strength} must be > 0")
    return (strength_half - strength) / strength


def _write_table(csv_path, md_path, table, rows, comments):
    """rows (dicts; a missing key is an empty cell) in the columns of table ((key, header,
    format) triples) as CSV, and as Markdown after the comments."""
    with open(csv_path, "w") as fh:
        fh.write(",".join(h for _, h, _ in table) + "\n")
        for row in rows:
            fh.write(",".join(table_cell(row.get(k), f) for k, _, f in table) + "\n")
    with open(md_path, "w") as fh:
        for c in comments:
            fh.write(f"{c}\n\n")
        fh.write("| " + " | ".join(h for _, h, _ in table) + " |\n")
        fh.write("|" + " --- |" * len(table) + "\n")
        for row in rows:
            fh.write("| " + " | ".join(table_cell(row.get(k), f) for k, _, f in table) + " |\n")


def write_references(csv_path, md_path, rows, comments=()):
    """The references' table, one row per face condition (keys of REFERENCE_TABLE; fc_ref
    and fc_half in MPa, change_half in %), as CSV and as Markdown after the comments."""
    _write_table(csv_path, md_path, REFERENCE_TABLE, rows, comments)


def read_references(path, peaks=None):
    """dict face name (FaceCondition.name) -> fc_ref (Pa) of a references' CSV file: a header
    line with the columns 'face' and 'fc_ref (MPa)' (others are ignored), one row per face
    condition. Errors name the file and the line. peaks: a dict that receives, for the faces
    whose row says (the column PAST_PEAK_HEADER), 'yes' or 'no': 'no', the test had no
    peak, its fc_ref is the largest stress reached, a lower bound of the strength."""
    lines = [ln for ln in Path(path).read_text().splitlines() if ln.strip()]
    if not lines:
        raise InputError(f"{path}: empty (expected a header with 'face' and '{FC_REF_HEADER}')")
    names = [w.strip() for w in lines[0].split(",")]
    if "face" not in names or FC_REF_HEADER not in names:
        raise InputError(f"{path}:1: expected the columns 'face' and '{FC_REF_HEADER}', got "
                         f"{', '.join(names)}")
    i, j = names.index("face"), names.index(FC_REF_HEADER)
    k = names.index(PAST_PEAK_HEADER) if PAST_PEAK_HEADER in names else None
    out = {}
    for lineno, line in enumerate(lines[1:], start=2):
        cells = [w.strip() for w in line.split(",")]
        try:
            face = FaceCondition.parse(cells[i]).name
            value = float(cells[j]) * 1e6
        except (IndexError, ValueError) as e:
            raise InputError(f"{path}:{lineno}: {e}") from None
        if not value > 0:
            raise InputError(f"{path}:{lineno}: fc_ref {cells[j]} MPa must be > 0")
        if face in out:
            raise InputError(f"{path}:{lineno}: face {face} is given twice")
        out[face] = value
        if peaks is not None and k is not None and k < len(cells) and cells[k] in ("yes", "no"):
            peaks[face] = cells[k]
    if not out:
        raise InputError(f"{path}: no reference rows")
    return out


@dataclass
class References:
    """The quasi-static references of `cdem shpb`: by_face, face name -> Pa; default, the
    value for runs whose faces have none (a bare --reference PA), or None."""

    by_face: dict = field(default_factory=dict)
    default: float = None
    peak_reached: dict = field(default_factory=dict)

    def __bool__(self):
        return bool(self.by_face) or self.default is not None

    def for_run(self, info):
        """fc_ref (Pa) of an in.shpb run (its .info) or None: its face condition's, else the
        default."""
        return self.by_face.get(FaceCondition.of_run(info).name, self.default)

    def peak_of_run(self, info):
        """'yes' or 'no': whether the reference test of the run's faces had a peak ('no':
        fc_ref is a lower bound), None where not known."""
        return self.peak_reached.get(FaceCondition.of_run(info).name)


def parse_references(items):
    """References of `cdem shpb --reference` items, each PA (for every run), FACE=PA (e.g.
    wall-0.1=120e6) or FILE (a references' CSV, read_references). A later item for the same
    face replaces an earlier one."""
    refs = References()
    for item in items or ():
        text = str(item).strip()
        name, sep, value = text.partition("=")
        if sep:
            try:
                face = FaceCondition.parse(name).name
            except ValueError as e:
                raise InputError(f"--reference {text}: {e}") from None
            refs.by_face[face] = _pascals(value, text)
            refs.peak_reached.pop(face, None)
            continue
        if _is_number(text):
            refs.default = _pascals(text, text)
        elif Path(text).is_file():
            refs.by_face.update(read_references(text, refs.peak_reached))
        else:
            raise InputError(f"--reference {text}: neither a value in Pa, FACE=PA nor a file")
    return refs


def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


def _pascals(text, item):
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"--reference {item}: '{text}' is not a number (Pa)") from None
    if not value > 0 or not math.isfinite(value):
        raise InputError(f"--reference {item}: the strength must be a number > 0 (Pa)")
    return value


# the table of peak / fc_ref against the strain rate: (key, header, format)
DIF_TABLE = (
    ("faces", "faces", "{}"),
    ("reference", "fc_ref (MPa)", "{:.5g}"),
    ("reference_peak", "fc_ref a peak (no: a lower bound)", "{}"),
    ("run", "run", "{}"),
    ("test", "test", "{}"),
    ("plateau_rate", "plateau strain rate (1/s)", "{:.4g}"),
    ("peak", "peak stress (MPa)", "{:.5g}"),
    ("dif", "peak / fc", "{:.3f}"),
    ("dif_reference", "peak / fc_ref", "{:.3f}"),
    ("equilibrium_peak", "equilibrium at peak (%)", "{:.3g}"),
    ("equilibrium_flag", "out of equilibrium at peak (over 5 %)", "{}"),
)


def dif_table_rows(rows):
    """The results rows (shpb_lab.results_row) that have a reference, grouped by face
    condition in the order the faces first appear, by plateau strain rate within a group."""
    order = {}
    for row in rows:
        if row.get("reference") is not None:
            order.setdefault(row["faces"], len(order))
    chosen = [r for r in rows if r.get("reference") is not None]
    return sorted(chosen, key=lambda r: (order[r["faces"]], r["plateau_rate"]))


def write_dif_table(csv_path, md_path, rows, comments=()):
    """The table of peak / fc_ref against the strain rate (DIF_TABLE) of dif_table_rows."""
    chosen = dif_table_rows(rows)
    _write_table(csv_path, md_path, DIF_TABLE, chosen, comments)
    return chosen
