"""The confined compression (triaxial) test of an assembly (examples/calibration/in.triaxial)
and what it measures: the peak axial stress sigma1 at each lateral pressure sigma3, the
confinement slope k of sigma1 = fc + k sigma3, and the curves of sigma1 - sigma3 against the
axial and lateral strains (shared/SPEC.md section 7, "Beyond uniaxial stress").

The curve file of in.triaxial has the columns (after TimeStep) time, stage (0 hydrostatic,
1 axial), axial strain of the inner gauge, axial strain of the platens, sigma1, sigma3,
lateral strain (expansion positive), the membrane's check (its total force over p A_lat),
broken links, softening links, links created.
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import InputError
from .lammpsio import read_ave_time
from .uniaxial import ROOT, run_lammps

DECK = ROOT / "examples" / "calibration" / "in.triaxial"
COLUMNS = ("v_t", "v_stage", "v_strain_gauge", "v_strain_platens", "v_sigma1", "v_p",
           "v_lateral_strain", "v_membrane_check", "c_links[3]", "c_links[4]", "c_links[1]")
# concrete's confinement slope (Richart, Brandtzaeg and Brown 1928: 4.1; later series 3.5-5.5)
CONCRETE_K = (3.5, 5.5)


@dataclass
class TriaxialResult:
    """One confined test. peak_reached is False when sigma1 - sigma3 was still rising at the
    end of the run (sigma1 is then a lower bound of the peak)."""

    sigma3: float                # Pa
    sigma1: float                # the largest axial stress of the axial stage (Pa)
    strain_at_peak: float        # axial strain (inner gauge) there
    lateral_at_peak: float       # lateral strain there
    peak_reached: bool
    hydrostatic_sigma1: float    # sigma1 at the last row of the hydrostatic stage (Pa)
    hydrostatic_p: float         # the pressure there (Pa; it ramps to sigma3)
    hydrostatic_lateral: float   # the lateral strain there
    membrane_check: float        # the membrane's total force over p A_lat (1)
    broken_at_peak: float        # share of the links broken at the peak
    softening_at_peak: float     # share of the links softening at the peak


def read_triaxial_curve(path):
    data = read_ave_time(path)
    missing = [c for c in COLUMNS if c not in data]
    if missing:
        raise InputError(f"{path}: not an in.triaxial curve file (missing column(s) "
                         f"{', '.join(missing)})")
    if int(np.sum(np.asarray(data["v_stage"]) > 0.5)) < 3:
        raise InputError(f"{path}: fewer than 3 rows of the axial stage")
    return data


def analyse(data, fall=0.98):
    """TriaxialResult of the columns of one curve; the peak counts as reached when
    sigma1 - sigma3 fell below `fall` of its largest value after it."""
    stage = np.asarray(data["v_stage"]) > 0.5
    sigma1 = np.asarray(data["v_sigma1"], float)
    sigma3 = np.asarray(data["v_p"], float)
    dev = np.where(stage, sigma1 - sigma3, -np.inf)
    k = int(np.argmax(dev))
    first = int(np.argmax(stage))
    h = max(first - 1, 0)
    links = float(np.asarray(data["c_links[1]"])[k]) or 1.0
    check = np.asarray(data["v_membrane_check"], float)[stage]
    return TriaxialResult(
        sigma3=float(sigma3[-1]), sigma1=float(sigma1[k]),
        strain_at_peak=float(data["v_strain_gauge"][k]),
        lateral_at_peak=float(data["v_lateral_strain"][k]),
        peak_reached=bool(np.any(dev[k:] < fall * dev[k])),
        hydrostatic_sigma1=float(sigma1[h]), hydrostatic_p=float(sigma3[h]),
        hydrostatic_lateral=float(data["v_lateral_strain"][h]),
        membrane_check=float(np.mean(check)),
        broken_at_peak=float(data["c_links[3]"][k]) / links,
        softening_at_peak=float(data["c_links[4]"][k]) / links)


def confinement_slopes(results):
    """k = (sigma1 - fc) / sigma3 of each confined result against the unconfined one
    (sigma3 = 0, which must be among them): list of (sigma3, k)."""
    base = [r for r in results if r.sigma3 == 0.0]
    if not base:
        raise InputError("the slope k needs the unconfined test (pressure 0) among the tests")
    fc = base[0].sigma1
    return [(r.sigma3, (r.sigma1 - fc) / r.sigma3) for r in results if r.sigma3 > 0.0]


def run_triaxial(datafile, length, radius, potential, workdir, pressure, E, nu,
                 strain_rate=1.0, law="", max_strain=1.2e-2, stop_fraction=0.7, nprocs=1,
                 timeout=7200, dt_fraction=0.6, gamma=None):
    """Runs in.triaxial once in workdir; returns (TriaxialResult, curve path)."""
    if not pressure >= 0.0 or math.isinf(pressure):
        raise InputError(f"pressure {pressure} Pa must be a finite number >= 0 (a compressive "
                         "lateral pressure)")
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    variables = {"datafile": Path(datafile).resolve(), "length": repr(float(length)),
                 "radius": repr(float(radius)), "potential": Path(potential).resolve(),
                 "pressure": repr(float(pressure)), "E": repr(float(E)), "nu": repr(float(nu)),
                 "strain_rate": repr(float(strain_rate)), "max_strain": repr(float(max_strain)),
                 "stop_fraction": repr(float(stop_fraction)),
                 "dt_fraction": repr(float(dt_fraction)), "out": "triaxial"}
    if law:
        variables["law"] = law
    if gamma:
        variables["gamma"] = repr(float(gamma))
    run_lammps(DECK, variables, workdir, nprocs=nprocs, timeout=timeout)
    curve = workdir / "triaxial.curve"
    return analyse(read_triaxial_curve(curve)), curve
