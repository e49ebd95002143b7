"""The study of what brings the assembly's confinement slope k to concrete's (doc/confinement.md):
for each variant of a parameter file (its link-law keywords or coefficients changed), a
quasi-static tension test in uniaxial stress and confined compressions at several lateral
pressures (the one at zero pressure is the uniaxial compression), then one row per variant
with ft, fc, k at each pressure and the uniaxial criteria of doc/compression.md.

`cdem confinement` runs it (concretedem/commands/confinement.py); a variant whose runs have
finished in the output folder is read again, not run.
"""

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .calibration import run_parallel
from .compression_study import (compression_metrics, criteria, modulus_between,
                                tension_metrics)
from .concrete_file import LAW_OPTIONS, read_parameter_file
from .errors import InputError
from .tables import markdown_table
from .triaxial import analyse, confinement_slopes, read_triaxial_curve, run_triaxial
from .uniaxial import COEFFS, UNIAXIAL_STRESS, Specimen, read_curve, run_uniaxial

# name -> (what it changes, pair_coeff keywords after the parameter file). The keywords are
# coefficients (phi_i, ...) or options of the link law; "file" is the file as it is.
VARIANTS = {
    "file": ("the parameter file as it is", ""),
    "phi_c-10": ("contact friction phi_c 10 degrees", "phi_c 10"),
    "phi_i-20": ("link friction phi_i 20 degrees", "phi_i 20"),
    "phi_i-15": ("link friction phi_i 15 degrees", "phi_i 15"),
    "sat-2c": ("friction saturating at sigma_sat = 2 c", "sigma_sat 2c"),
    "sat-c-phi_i-20": ("sigma_sat = c and phi_i 20", "sigma_sat 1c phi_i 20"),
    "sat-4MPa-phi_i-15": ("sigma_sat 4 MPa and phi_i 15", "sigma_sat 4e6 phi_i 15"),
    "sat-4MPa-phi_i-20": ("sigma_sat 4 MPa and phi_i 20", "sigma_sat 4e6 phi_i 20"),
    "sat-2MPa-phi_i-20": ("sigma_sat 2 MPa and phi_i 20", "sigma_sat 2e6 phi_i 20"),
    "sat-2MPa-phi_i-15": ("sigma_sat 2 MPa and phi_i 15", "sigma_sat 2e6 phi_i 15"),
    "reclose-no": ("broken links do not re-close", "reclose no"),
    "cd-secant": ("cohesion lowered by the secant damage", "cohesion_damage secant"),
    "crush-100": ("crushing at 100 MPa", "crush_strength 100e6"),
    "crush-60": ("crushing at 60 MPa", "crush_strength 60e6"),
    "crush-40": ("crushing at 40 MPa", "crush_strength 40e6"),
    "crush-60-h0.05": ("crushing at 60 MPa, hardening 0.05", "crush_strength 60e6 "
                                                            "crush_hardening 0.05"),
    "crush-60-phi_i-20": ("crushing at 60 MPa and phi_i 20", "crush_strength 60e6 phi_i 20"),
    "rolling": ("rolling and twisting resistance (beta 1, eta 1)",
                "rolling_beta 1 rolling_eta 1 twisting_beta 1 twisting_eta 1"),
}


# the axial strains of the unconfined test whose slope is E: past the platens' ramp (1e-4),
# below the strains where links soften
ELASTIC_WINDOW = (1.5e-4, 4e-4)


@dataclass
class Study:
    """The specimen and the tests' settings."""

    data: Path
    length: float
    radius: float
    potential: Path
    fractions: tuple = (0.0, 0.05, 0.1, 0.2)
    strain_rate: float = 1.0
    out: Path = Path("confinement")
    fc: float = None             # target fc (default: the file's header)
    target_ratio: float = None   # target fc/ft of the criteria (default: the file's header)
    E: float = None              # the hydrostatic stage's E and nu (default: the header)
    nu: float = None


def keywords(law, base):
    """dict keyword -> value of a variant's words; a value "Nc" is N times the file's c."""
    words = law.split()
    if len(words) % 2:
        raise InputError(f"variant keywords '{law}': not keyword value pairs")
    out = {}
    for key, value in zip(words[::2], words[1::2]):
        if value.endswith("c") and key == "sigma_sat":
            value = repr(float(value[:-1]) * base["c"])
        out[key] = value
    return out


def variant_law(name, base, law=None):
    """(the triaxial deck's keywords after the file, the tension test's coefficients and
    law keywords) of a variant."""
    given = keywords(VARIANTS[name][1] if law is None else law, base)
    coeffs = {k: float(given.get(k, base[k])) for k in COEFFS}
    options = {k: base[k] for k in LAW_OPTIONS if k in base}
    options.update({k: v for k, v in given.items() if k not in COEFFS})
    unknown = [k for k in options if k not in LAW_OPTIONS]
    if unknown:
        raise InputError(f"variant {name}: unknown keyword(s) {', '.join(unknown)}")
    after_file = " ".join(f"{k} {v}" for k, v in given.items())
    return after_file, coeffs, " ".join(f"{k} {v}" for k, v in options.items())


def finished(work, curve):
    log = work / "log.lammps"
    return (work / curve).is_file() and log.is_file() and "Total wall time" in log.read_text()


def run_variant(name, study, header, base):
    after_file, coeffs, law = variant_law(name, base)
    folder = Path(study.out) / name
    spec = Specimen(Path(study.data), study.length, np.pi * study.radius ** 2, study.radius)
    tension = folder / "tension"
    if not finished(tension, "uniaxial.curve"):
        run_uniaxial(spec, coeffs, tension, mode="tension", strain_rate=study.strain_rate,
                     max_strain=1.5e-3, ramp_strain=2e-5, stop_fraction=0.03,
                     loading=UNIAXIAL_STRESS, dt_fraction=0.6, law=law,
                     rotation=base.get("rotation", "no"),
                     shear_rupture=base.get("shear_rupture", "no"),
                     gamma=base.get("gamma", 1.5))
    results = []
    for f in study.fractions:
        work = folder / f"p-{f:g}"
        if not finished(work, "triaxial.curve"):
            run_triaxial(study.data, study.length, study.radius, study.potential, work,
                         f * header["fc"], header["E"], header["nu"],
                         strain_rate=study.strain_rate, law=after_file)
        results.append(read_triaxial_curve(work / "triaxial.curve"))
    return name, read_curve(tension), results


def row(name, tension, triaxial, study, header):
    """One row: ft, fc, fc/ft, k at each confined pressure, the uniaxial criteria."""
    c0 = triaxial[0]
    stage = np.asarray(c0["v_stage"]) > 0.5
    comp = compression_metrics(np.asarray(c0["v_strain_gauge"])[stage],
                               np.asarray(c0["v_sigma1"])[stage],
                               np.asarray(c0["v_lateral_strain"])[stage],
                               np.asarray(c0["c_links[3]"])[stage],
                               np.asarray(c0["c_links[4]"])[stage],
                               float(np.asarray(c0["c_links[1]"])[-1]),
                               np.asarray(c0["v_strain_platens"])[stage])
    E = modulus_between(np.asarray(c0["v_strain_gauge"])[stage],
                        np.asarray(c0["v_sigma1"])[stage], *ELASTIC_WINDOW)
    tens = tension_metrics(tension.strain, tension.stress, tension.strain_platens,
                           study.length, E)
    crit = criteria(comp, tens, header["ratio"], header["fc"])
    results = [analyse(c) for c in triaxial]
    slopes = dict(confinement_slopes(results))
    ks = {}
    for f, r in zip(study.fractions, results):
        if f > 0:
            ks[f] = (slopes[r.sigma3], r.peak_reached, r.strain_at_peak)
    return {"name": name, "what": VARIANTS[name][0], "keywords": VARIANTS[name][1],
            "ft": tens.ft, "fc": comp.fc, "fc/ft": comp.fc / tens.ft,
            "k": {f"{f:g}": list(v) for f, v in ks.items()},
            "criteria": {k: [v[0], bool(v[1])] for k, v in crit.items()},
            "met": sum(1 for v in crit.values() if v[1])}


def table(rows, fractions):
    cols = [f for f in fractions if f > 0]
    cells = []
    for r in rows:
        cell = {"variant": r["name"], "keywords": f"`{r['keywords'] or '-'}`",
                "ft (MPa)": f"{r['ft'] / 1e6:.2f}", "fc (MPa)": f"{r['fc'] / 1e6:.1f}",
                "fc/ft": f"{r['fc/ft']:.1f}"}
        for f in cols:
            k, reached, _ = r["k"][f"{f:g}"]
            cell[f"k at {f:g} fc"] = f"{k:.1f}" + ("" if reached else " (no peak by the end)")
        cell["uniaxial criteria met"] = f"{r['met']} / {len(r['criteria'])}"
        cells.append(cell)
    return markdown_table(cells)


def run_study(study, names, jobs=1):
    base = read_parameter_file(study.potential)
    from .concrete_file import read_header
    h = read_header(study.potential)
    fc = study.fc or h["target"].get("fc")
    ft = h["target"].get("ft")
    header = {"fc": fc, "E": study.E or h["measured"].get("E"),
              "nu": study.nu if study.nu is not None else h["target"].get("nu"),
              "ratio": study.target_ratio or (fc / ft if fc and ft else None)}
    missing = [k for k, v in header.items() if not v]
    if missing:
        raise InputError(f"{study.potential}: its header gives no {', '.join(missing)}")
    unknown = [n for n in names if n not in VARIANTS]
    if unknown:
        raise InputError(f"unknown variant(s) {', '.join(unknown)} "
                         f"(known: {', '.join(VARIANTS)})")
    if 0.0 not in study.fractions:
        raise InputError("the fractions must include 0 (the unconfined test)")
    done = run_parallel([lambda n=n: run_variant(n, study, header, base) for n in names],
                        jobs=jobs)
    rows = [row(n, t, c, study, header) for n, t, c in done]
    out = Path(study.out)
    (out / "confinement.json").write_text(json.dumps(rows, indent=1, default=str))
    text = table(rows, study.fractions)
    (out / "confinement.md").write_text(text)
    return rows, text
