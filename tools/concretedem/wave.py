"""The step-wave check of an assembly's stiffness (SPEC Section 7): a small step of axial
velocity is imposed on one face (examples/calibration/in.wave), and the times at which the mean
axial velocity of two thin slices first reaches 10, 25 and 50 % of it give the speeds of the
fronts between the slices. The 50 % front of a dispersive discrete medium moves at its
long-wave speed; a calibrated material's lies between sqrt(E/rho) (a slender, laterally free
bar) and the P-wave speed sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu)) / rho) (a short, wide
specimen). Pure functions and one runner; no plotting."""

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .uniaxial import COEFFS, ROOT, run_lammps

DECK = ROOT / "examples" / "calibration" / "in.wave"
LEVELS = (0.10, 0.25, 0.50)


def long_wave_speeds(E, nu, rho):
    """(c0, cP): the bar speed sqrt(E/rho) and the P-wave speed of an isotropic solid."""
    if not (E > 0 and rho > 0 and -1.0 < nu < 0.5):
        raise ValueError(f"need E > 0, rho > 0, -1 < nu < 0.5 (got {E}, {rho}, {nu})")
    c0 = math.sqrt(E / rho)
    cP = math.sqrt(E * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu)) / rho)
    return c0, cP


def first_crossing(t, v, level):
    """The first time at which v reaches level (linear interpolation between the samples), or
    None when it never does. v must start below level."""
    t, v = np.asarray(t, float), np.asarray(v, float)
    above = np.nonzero(v >= level)[0]
    if len(above) == 0:
        return None
    k = int(above[0])
    if k == 0:
        raise ValueError(f"the signal starts at or above the level {level:g}")
    return float(t[k - 1] + (level - v[k - 1]) * (t[k] - t[k - 1]) / (v[k] - v[k - 1]))


@dataclass
class Front:
    level: float     # fraction of the input velocity
    t1: float        # crossing times at slice 1 and slice 2 (s), None if not reached
    t2: float
    speed: float     # (z2 - z1) / (t2 - t1) (m/s), None if a crossing is missing


def front_speeds(t, v1, v2, z1, z2, velocity, levels=LEVELS):
    """Fronts between two slices at z1 < z2 (m) whose mean axial velocities v1, v2 (m/s) are
    sampled at times t (s), for a step of `velocity` at the face before z1: a Front per level."""
    fronts = []
    for level in levels:
        t1 = first_crossing(t, np.asarray(v1) / velocity, level)
        t2 = first_crossing(t, np.asarray(v2) / velocity, level)
        speed = (z2 - z1) / (t2 - t1) if t1 is not None and t2 is not None and t2 > t1 else None
        fronts.append(Front(level, t1, t2, speed))
    return fronts


@dataclass
class WaveRun:
    z1: float
    z2: float
    n1: int
    n2: int
    velocity: float
    t: np.ndarray
    v1: np.ndarray
    v2: np.ndarray
    fronts: list = field(default_factory=list)
    log: Path = None

    def speed(self, level):
        return next(f.speed for f in self.fronts if f.level == level)


def read_wave_run(workdir, velocity, levels=LEVELS):
    """The slices (from the log's 'wave:' line) and the curve of a finished in.wave run."""
    workdir = Path(workdir)
    log = workdir / "log.lammps"
    m = re.search(r"^wave: slice 1 at z = (\S+) m \((\d+) elements\), slice 2 at z = (\S+) m "
                  r"\((\d+) elements\)", log.read_text(), re.M)
    if not m:
        raise ValueError(f"{log}: no 'wave: slice 1 at z = ...' line")
    z1, n1, z2, n2 = float(m.group(1)), int(m.group(2)), float(m.group(3)), int(m.group(4))
    if n1 == 0 or n2 == 0:
        raise ValueError(f"{log}: an empty slice ({n1}, {n2} elements)")
    data = np.loadtxt(workdir / "wave.curve", comments="#", ndmin=2)
    t, v1, v2 = data[:, 1], data[:, 2], data[:, 3]
    run = WaveRun(z1, z2, n1, n2, velocity, t, v1, v2, log=log)
    run.fronts = front_speeds(t, v1, v2, z1, z2, velocity, levels)
    return run


def run_step_wave(datafile, coeffs, workdir, t_end, gamma=1.5, velocity=0.02,
                  slices=(0.25, 0.75), slice_width=1.0, face_layer=1.0, dt_fraction=0.3,
                  nprocs=1, timeout=3600, levels=LEVELS, shear_rupture="no", rotation="no",
                  law=""):
    """Runs examples/calibration/in.wave (coeffs: the ten pair_coeff keywords) for t_end
    seconds; returns its WaveRun. A front that has not reached slice 2 by t_end has speed
    None: give a longer t_end (a 36 mm specimen at 3,000 m/s needs about 2 L/c = 25 us)."""
    missing = [k for k in COEFFS if k not in coeffs]
    if missing:
        raise ValueError(f"run_step_wave: missing coefficients {missing}")
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    variables = {"datafile": Path(datafile).resolve(), "gamma": gamma, "velocity": velocity,
                 "t_end": t_end, "slice1": slices[0], "slice2": slices[1],
                 "slice_width": slice_width, "face_layer": face_layer,
                 "dt_fraction": dt_fraction, "out": "wave",
                 "shear_rupture": shear_rupture, "rotation": rotation}
    if law:
        variables["law"] = law
    variables.update({k: repr(float(coeffs[k])) for k in COEFFS})
    run_lammps(DECK, variables, workdir, nprocs=nprocs, timeout=timeout)
    return read_wave_run(workdir, velocity, levels)


def report(run, E=None, nu=None, rho=None):
    """Lines: the fronts' speeds, beside sqrt(E/rho) and the P-wave speed when E, nu, rho are
    given."""
    lines = [f"slices at z = {run.z1:.5g} m ({run.n1} elements) and {run.z2:.5g} m "
             f"({run.n2} elements), step {run.velocity:g} m/s"]
    c0 = cP = None
    if E and rho and nu is not None:
        c0, cP = long_wave_speeds(E, nu, rho)
    for f in run.fronts:
        if f.speed is None:
            lines.append(f"{f.level:4.0%} front: not reached at slice 2 (run longer)")
            continue
        text = f"{f.level:4.0%} front: {f.speed:7.0f} m/s"
        if c0:
            text += f" ({f.speed / c0 - 1:+.1%} vs sqrt(E/rho), {f.speed / cP - 1:+.1%} vs P wave)"
        lines.append(text)
    if c0:
        lines.append(f"sqrt(E/rho) = {c0:.0f} m/s, P wave = {cP:.0f} m/s "
                     f"(E = {E:.4g} Pa, nu = {nu:g}, rho = {rho:.5g} kg/m3)")
    return lines
