"""Curves from thermo logs and fix ave/time files: stress against strain, broken links against
time. Values in the files are SI (units si); the functions scale them to the units of a figure.
"""

import numpy as np

from .errors import InputError
from .lammpsio import (is_ave_time_file, read_ave_time, read_log, read_series,
                       read_thermo, run_times, thermo_series)

# name -> (factor from the file's unit, axis label suffix)
STRESS_UNITS = {"Pa": (1.0, "Pa"), "kPa": (1e-3, "kPa"), "MPa": (1e-6, "MPa"),
                "GPa": (1e-9, "GPa")}
STRAIN_UNITS = {"unitless": (1.0, "-"), "per-mille": (1e3, "‰"), "percent": (1e2, "%")}
TIME_UNITS = {"s": 1.0, "ms": 1e3, "us": 1e6}


def stress_strain(path, strain="v_strain", stress="v_stress", strain_unit="unitless",
                  stress_unit="MPa", strain_factor=1.0, stress_factor=1.0):
    """(strain, stress) of a thermo log or fix ave/time file, scaled: each column is multiplied
    by its factor (e.g. -1 to make compression positive), then converted from SI to the unit."""
    table = read_series(path, [strain, stress])
    return (table[strain] * strain_factor * STRAIN_UNITS[strain_unit][0],
            table[stress] * stress_factor * STRESS_UNITS[stress_unit][0])


def peak(strain, stress):
    """(index, strain, stress) of the largest stress."""
    if len(stress) == 0:
        raise InputError("no rows: the curve is empty")
    k = int(np.argmax(stress))
    return k, float(strain[k]), float(stress[k])


def link_history(path, broken="c_links[3]", time=None, timestep=None, initial=None):
    """Broken links against time from a thermo log (or fix ave/time file).

    time: a column of times in s (e.g. "Time"); if None, "Time" when the file has it, else
    the step column ("Step" or "TimeStep") times `timestep` (s), else, in a log, the steps of
    each run times that run's own time step (read_log), else steps (the returned unit is then
    "step"). initial: a column of created links (e.g. c_links[1]) to also give the broken
    fraction; it may be in an earlier thermo block than the broken links (a set-up run's),
    whose last value holds (thermo_series' held columns). Returns a dict with "time",
    "time_unit" ("s" or "step"), "time_source" (how the times were found), "broken",
    "sources" (column -> the thermo blocks it was read from) and, with initial, "created" and
    "fraction".
    """
    log = not is_ave_time_file(path)
    if time is None:
        if not log:
            names = list(read_ave_time(path))
        else:
            names = {n for run in read_thermo(path) if broken in run for n in run}
        if "Time" in names:
            time = "Time"
        else:
            time = next((s for s in ("Step", "TimeStep") if s in names), None)
            if time is None:
                raise InputError(f"{path}: no Time or Step column beside {broken!r}")
    table, sources = thermo_series(path, [time, broken], [initial] if initial else [])
    t = table[time]
    unit, how = "s", f"the column {time}"
    if time in ("Step", "TimeStep"):
        if timestep is not None:
            t, how = t * timestep, f"steps x {timestep:g} s"
        else:
            runs = read_log(path) if log else []
            seconds = run_times(runs, table["block"], t) if log else None
            if seconds is None:
                unit, how = "step", "steps (no time step in the file)"
            else:
                t = seconds
                dts = sorted({r["timestep"] for r in runs
                              if r["block"] in set(table["block"].astype(int))})
                how = ("steps x the time step of each run, "
                       + ", ".join(f"{dt:g}" for dt in dts) + " s")
    result = {"time": t, "time_unit": unit, "time_source": how, "broken": table[broken],
              "sources": sources}
    if initial:
        created = table[initial]
        result["created"] = created
        with np.errstate(invalid="ignore", divide="ignore"):
            result["fraction"] = np.where(created > 0, table[broken] / np.maximum(created, 1),
                                          np.nan)
    return result
