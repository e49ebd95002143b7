"""The homogeneous dynamic test of an assembly (examples/calibration/in.dynamic) and what it
measures: the peak stress against strain rate (the assembly's own DIF, without a loading
wave), the strain at the peak, the work to separation and the energy dissipated per unit
cross-section, the links broken and softening (shared/SPEC.md section 7).

The curve file of in.dynamic has the columns (after TimeStep) time, strain, stress (in the
test's sense), the end layers' power per unit cross-section, broken links, softening links,
links created, kinetic energy, energy dissipated by damage and by friction.
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import InputError
from .lammpsio import read_ave_time
from .uniaxial import ROOT, run_lammps

DECK = ROOT / "examples" / "calibration" / "in.dynamic"
MODES = ("tension", "compression")
# the range of rates the deck accepts (1/s)
RATE_RANGE = (1e-2, 1e3)
# the stress has "separated" once it falls below this fraction of its peak after it
SEPARATED = 0.10
COLUMNS = ("v_t", "v_strain", "v_stress", "v_power", "c_links[3]", "c_links[4]", "c_links[1]",
           "v_kinetic", "c_links[7]", "c_links[8]")


@dataclass
class DynamicResult:
    """What one homogeneous dynamic test measured (SI units; energies per unit cross-section
    in J/m^2). strain_separated, time_separated and the fractions at separation are None
    when the stress never fell below SEPARATED x peak after the peak."""

    mode: str
    edot: float
    peak: float                 # Pa
    strain_at_peak: float
    time_at_peak: float         # s
    strain_separated: float     # where the stress fell below SEPARATED x peak
    work: float                 # work of the end layers on the specimen to separation (J/m^2)
    work_of_stress: float       # length x the area under the stress-strain curve (J/m^2)
    dissipated: float           # energy dissipated by damage to separation (J/m^2)
    friction: float             # energy dissipated by friction to separation (J/m^2)
    links: float                # links created
    broken: float               # links broken at separation (or at the end)
    softening: float            # links softening at separation (or at the end)
    area: float = 0.0           # the cross-section (m^2)

    @property
    def separated(self):
        return self.strain_separated is not None

    def dissipated_per_broken_link(self):
        """The energy dissipated by damage (J) per link broken."""
        return self.dissipated * self.area / self.broken if self.broken > 0 else math.nan

    def dissipated_per_damaged_link(self):
        """The energy dissipated by damage (J) per link broken or softening."""
        damaged = self.broken + self.softening
        return self.dissipated * self.area / damaged if damaged > 0 else math.nan

    def dif(self, static_strength):
        return self.peak / static_strength


def read_dynamic_curve(path):
    """The columns of an in.dynamic curve file (dict name -> array); InputError naming the file
    when a column is missing or the file holds fewer than three rows."""
    data = read_ave_time(path)
    missing = [c for c in COLUMNS if c not in data]
    if missing:
        raise InputError(f"{path}: not an in.dynamic curve file (missing column(s) "
                         f"{', '.join(missing)})")
    if len(data["v_t"]) < 3:
        raise InputError(f"{path}: {len(data['v_t'])} rows; a test needs at least 3")
    return data


def analyse(data, mode, edot, length, area):
    """DynamicResult of the columns of one curve (read_dynamic_curve), for a specimen of the
    given length (m) and cross-section (m^2)."""
    if mode not in MODES:
        raise InputError(f"mode '{mode}' must be one of {', '.join(MODES)}")
    if not (length > 0 and area > 0):
        raise InputError(f"length {length} and area {area} must be > 0")
    t = np.asarray(data["v_t"], float)
    strain = np.asarray(data["v_strain"], float)
    stress = np.asarray(data["v_stress"], float)
    k = int(np.argmax(stress))
    peak = float(stress[k])
    after = np.nonzero(stress[k:] < SEPARATED * peak)[0]
    end = k + int(after[0]) if len(after) else len(t) - 1
    cut = slice(0, end + 1)
    work = float(np.trapz(np.asarray(data["v_power"], float)[cut], t[cut]))
    work_of_stress = float(length * np.trapz(stress[cut], strain[cut]))
    return DynamicResult(
        mode=mode, edot=float(edot), peak=peak, strain_at_peak=float(strain[k]),
        time_at_peak=float(t[k]),
        strain_separated=float(strain[end]) if len(after) else None,
        work=work, work_of_stress=work_of_stress,
        dissipated=float(data["c_links[7]"][end]) / area,
        friction=float(data["c_links[8]"][end]) / area,
        links=float(data["c_links[1]"][end]), broken=float(data["c_links[3]"][end]),
        softening=float(data["c_links[4]"][end]), area=float(area))


def check_rate(edot):
    if not (RATE_RANGE[0] <= edot <= RATE_RANGE[1]):
        raise InputError(f"strain rate {edot:g} 1/s lies outside the range of the test, "
                         f"{RATE_RANGE[0]:g} to {RATE_RANGE[1]:g} 1/s")


def run_dynamic(datafile, length, radius, potential, workdir, mode="tension", edot=10.0,
                rate="", law="", nu_field=0.0, max_strain=None, stop_fraction=0.05,
                dt_fraction=0.3, nprocs=1, timeout=3600, gamma=None):
    """Runs in.dynamic once in workdir; returns (DynamicResult, curve path). rate: the pair
    style's rate law words ("rate hentz tau auto"; "" for none); law: pair_coeff keywords after
    the parameter file."""
    if mode not in MODES:
        raise InputError(f"mode '{mode}' must be one of {', '.join(MODES)}")
    check_rate(edot)
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    variables = {"datafile": Path(datafile).resolve(), "length": repr(float(length)),
                 "radius": repr(float(radius)), "potential": Path(potential).resolve(),
                 "mode": mode, "edot": repr(float(edot)), "nu_field": repr(float(nu_field)),
                 "stop_fraction": repr(float(stop_fraction)),
                 "dt_fraction": repr(float(dt_fraction)), "out": "dynamic"}
    if rate:
        variables["rate"] = rate
    if law:
        variables["law"] = law
    if max_strain:
        variables["max_strain"] = repr(float(max_strain))
    if gamma:
        variables["gamma"] = repr(float(gamma))
    run_lammps(DECK, variables, workdir, nprocs=nprocs, timeout=timeout)
    curve = workdir / "dynamic.curve"
    return analyse(read_dynamic_curve(curve), mode, edot, length, math.pi * radius ** 2), curve


def table_rows(results, static_strength, laws, fcs):
    """Rows of the results table: one dict per result, with the DIF against static_strength
    (Pa) and the DIF of each law (name, function of (edot, fcs)) at the test's rate."""
    rows = []
    for r in results:
        row = {"strain rate (1/s)": f"{r.edot:g}", "peak (MPa)": f"{r.peak / 1e6:.2f}",
               "DIF": f"{r.dif(static_strength):.2f}"}
        for name, law in laws:
            row[f"{name} DIF"] = f"{float(law(r.edot, fcs)):.2f}"
        row.update({
            "strain at peak (1e-3)": f"{r.strain_at_peak * 1e3:.3f}",
            "strain at 10 % of peak (1e-3)":
                f"{r.strain_separated * 1e3:.3f}" if r.separated else "not reached",
            "work to separation (J/m^2)": f"{r.work:.1f}",
            "dissipated by damage (J/m^2)": f"{r.dissipated:.1f}",
            "per broken link (mJ)": f"{r.dissipated_per_broken_link() * 1e3:.3f}"
            if r.broken > 0 else "-",
            "per damaged link (mJ)": f"{r.dissipated_per_damaged_link() * 1e3:.4f}"
            if r.broken + r.softening > 0 else "-",
            "links broken (%)": f"{100 * r.broken / r.links:.2f}" if r.links else "-",
            "links softening (%)": f"{100 * r.softening / r.links:.1f}" if r.links else "-",
        })
        rows.append(row)
    return rows
