"""Split Hopkinson pressure bar signals: from gauge strains to the specimen's faces and the
one-, two- and three-wave analyses (SPEC Section 6, "Measured signals"; Hentz et al. 2004,
Section 3.1, Eq. 7 and 8). Pure functions on numpy arrays, plus the reader of gauge records and
the writers of the results; the dispersion correction is concretedem.dispersion's.

Sign conventions (stated once, here; doc/shpb_signals.md repeats them)
----------------------------------------------------------------------
- Strains are compression positive: in a compression test eps_i > 0, eps_t > 0 and, for a
  specimen of lower impedance than the bars, eps_r < 0 (a tensile reflection).
- The loading direction points from the input bar to the output bar. V_in and V_out are the
  velocities of the input bar's and the output bar's faces along it (both > 0 in a compression
  test). F_in is the force of the input bar on the specimen, F_out the force of the specimen
  on the output bar, both > 0 in compression.
- At the faces (1D waves, c_b = sqrt(E_b/rho_b), waves already shifted to the faces):
      F_in = A_b E_b (eps_i + eps_r)     V_in = c_b (eps_i - eps_r)
      F_out = A_b E_b eps_t              V_out = c_b eps_t
  the relations of SPEC Section 6; the virtual bars there produce eps_r = eps_i - v_in / c_b,
  i.e. exactly V_in = c_b (eps_i - eps_r).
- The specimen's strain rate is compression positive (the specimen shortens):
      edot = (V_in - V_out) / l_s.
  Eq. 7 of the paper prints (V_output - V_input) / l_s: the same rate with both velocities
  measured along the opposite direction (from the output towards the input bar), or the
  extension rate with ours. Stress is compression positive: Eq. 8, (F_in + F_out) / (2 A_s).
- fix platen's velocity is along +axis of the deck (doc/fix_platen.md). With direction = +1
  (the input bar pushes towards +axis: the input platen is the face with the lower coordinate)
  the input platen's table holds +V_in and the output platen's +V_out; with direction = -1
  both are negated. With direction = +1 the platens then report f_ID[1] = -F_in (input) and
  +F_out (output).

Analyses (A_s, l_s the specimen's area and length; strains are the time integrals of the
rates from the start of the incident pulse at the input face)
- one-wave: sigma_1 = F_out / A_s (the transmitted wave), edot_1 = -2 c_b eps_r / l_s (the
  reflected wave; the classic Kolsky analysis, which assumes eps_i + eps_r = eps_t);
- two-wave: sigma_2 = F_in / A_s (incident + reflected: the input face), edot_2 = edot_1 (the
  input face's waves give V_in; V_out follows from equilibrium, F_out = F_in);
- three-wave: sigma_3 = (F_in + F_out) / (2 A_s), edot_3 = (V_in - V_out) / l_s
  = c_b (eps_i - eps_r - eps_t) / l_s (Eq. 7, 8);
- equilibrium ratio R = F_out / F_in (1 in equilibrium), NaN where |F_in| is below 5 % of its
  maximum (the ratio of two small numbers says nothing);
- equilibrium measure Delta = 2 (F_in - F_out) / (F_in + F_out) (0 in equilibrium; the usual
  criterion asks |Delta| <= EQUILIBRIUM_LIMIT = 5 %), NaN where the mean face force
  (F_in + F_out) / 2 is below 5 % of its maximum.

Record length with the dispersion correction (record_length_check): the reflected and
transmitted waves are shifted back from the gauges to the faces, their slow components (the
first mode's group velocity falls to about 0.38 c_b) by up to L_g / c_g,min. A record that ends
while a pulse is still on has a step at its end, and the shift carries its ringing over the last
L_g / c_g,min of the faces' signals: the record must run on that long after the loading at the
faces has ended (the end of the incident pulse at the input face).
"""

from dataclasses import dataclass

import numpy as np

from . import dispersion

# |Delta| above this fraction: the specimen is not in equilibrium (the common 5 % criterion)
EQUILIBRIUM_LIMIT = 0.05
# A row's time step may differ from the mean step by this fraction (times printed with a few
# digits, e.g. by LAMMPS's fix ave/time) before the record counts as not uniformly sampled.
SAMPLING_TOLERANCE = 0.01
# Smallest normal double: strtod (read_velocity_table of src/loading.h) rejects smaller
# non-zero numbers with ERANGE, so the table writer writes them as 0.
_SMALLEST_NORMAL = np.finfo(float).tiny


@dataclass(frozen=True)
class GaugeRecord:
    """Gauge strains on a uniform time grid (compression positive), as read from `source`."""
    time: np.ndarray
    eps_i: np.ndarray
    eps_r: np.ndarray
    eps_t: np.ndarray
    source: str = "record"

    @property
    def dt(self):
        return (self.time[-1] - self.time[0]) / (self.time.size - 1)


def read_gauge_record(path, columns=(1, 2, 3, 4), time_scale=1.0, strain_scale=1.0):
    """The gauge record in a text file: '#' starts a comment, blank lines are ignored, every
    other line holds the same number of values separated by blanks. columns = the 1-based
    numbers of the time, eps_i, eps_r and eps_t columns; time_scale multiplies the times (e.g.
    the time step if the first column is LAMMPS's TimeStep), strain_scale the strains (1e-6
    for microstrain). Times must increase with a uniform step (to SAMPLING_TOLERANCE).

    Raises OSError if the file cannot be read and ValueError naming file:line for a bad line.
    """
    columns = tuple(int(c) for c in columns)
    if len(columns) != 4 or min(columns) < 1:
        raise ValueError(f"columns {columns}: four column numbers >= 1 expected "
                         "(time, eps_i, eps_r, eps_t)")
    need = max(columns)
    rows, lines = [], []
    width = None
    with open(path) as fh:
        for number, raw in enumerate(fh, start=1):
            words = raw.split("#", 1)[0].split()
            if not words:
                continue
            where = f"{path}:{number}"
            values = []
            for w in words:
                try:
                    v = float(w)
                except ValueError:
                    raise ValueError(f"{where}: '{w}' is not a number") from None
                if not np.isfinite(v):
                    raise ValueError(f"{where}: '{w}' is not a finite number")
                values.append(v)
            if width is None:
                width = len(values)
                if width < need:
                    raise ValueError(f"{where}: {width} value(s), but column {need} is needed")
            elif len(values) != width:
                raise ValueError(f"{where}: {len(values)} value(s), the first data line has "
                                 f"{width}")
            rows.append([values[c - 1] for c in columns])
            lines.append(number)
    if len(rows) < 4:
        raise ValueError(f"{path}: {len(rows)} data line(s), at least 4 are needed")
    data = np.array(rows)
    time = data[:, 0] * time_scale
    steps = np.diff(time)
    for k in np.nonzero(~(steps > 0))[0]:
        raise ValueError(f"{path}:{lines[k + 1]}: time {data[k + 1, 0]:g} does not increase "
                         f"(previous line: {data[k, 0]:g})")
    typical = np.median(steps)
    for k in np.nonzero(np.abs(steps - typical) > SAMPLING_TOLERANCE * typical)[0]:
        raise ValueError(f"{path}:{lines[k + 1]}: time step {steps[k]:g} differs from the "
                         f"median step {typical:g} by more than {SAMPLING_TOLERANCE:.0%} "
                         "(uniform sampling is needed)")
    dt = (time[-1] - time[0]) / (time.size - 1)
    uniform = time[0] + dt * np.arange(time.size)
    return GaugeRecord(uniform, data[:, 1] * strain_scale, data[:, 2] * strain_scale,
                       data[:, 3] * strain_scale, str(path))


def remove_baseline(signal, samples):
    """signal minus the mean of its first `samples` values (the gauge's zero before the pulse)."""
    signal = np.asarray(signal, dtype=float)
    return signal - signal[:samples].mean() if samples > 0 else signal.copy()


def _first_crossing(signal, threshold):
    peak = np.max(np.abs(signal))
    if peak == 0.0:
        raise ValueError("the signal is zero everywhere: no pulse")
    return int(np.argmax(np.abs(signal) >= threshold * peak)), peak


def pulse_front(time, signal, threshold=0.05):
    """The time at which |signal| first reaches threshold x its maximum (linear interpolation
    between samples): the arrival of a pulse."""
    k, peak = _first_crossing(signal, threshold)
    if k == 0:
        return float(time[0])
    a, b = abs(signal[k - 1]), abs(signal[k])
    s = (threshold * peak - a) / (b - a)
    return float(time[k - 1] + s * (time[k] - time[k - 1]))


def pulse_foot(time, signal, threshold=0.05, foot=0.01):
    """The start of a pulse: the last sample before its front (pulse_front) at which |signal|
    is at most foot x its maximum (the record's first sample if there is none)."""
    k, peak = _first_crossing(signal, threshold)
    while k > 0 and abs(signal[k]) > foot * peak:
        k -= 1
    return float(time[k])


def pulse_end(time, signal, threshold=0.05):
    """The end of the first pulse: the last sample, after the front, before |signal| falls
    below threshold x its maximum again (the record's end if it does not)."""
    k, peak = _first_crossing(signal, threshold)
    below = np.nonzero(np.abs(signal[k:]) < threshold * peak)[0]
    return float(time[k + below[0] - 1] if below.size else time[-1])


def window(time, signal, start, length, taper):
    """signal times a window that is 1 on [start, start + length], falls to 0 with a cos^2
    taper of width `taper` on both sides, and is 0 beyond."""
    t = np.asarray(time)
    before = np.clip((t - (start - taper)) / taper, 0.0, 1.0) if taper > 0 else (t >= start) * 1.0
    after = (np.clip((start + length + taper - t) / taper, 0.0, 1.0) if taper > 0
             else (t <= start + length) * 1.0)
    w = np.sin(0.5 * np.pi * before) ** 2 * np.sin(0.5 * np.pi * after) ** 2
    return np.asarray(signal) * w


def window_pulses(record, threshold=0.05, length=None, lead=None):
    """The record with each of its three pulses windowed (window()) from `lead` before its
    front, over `length` (defaults: the incident pulse's duration, pulse_front to pulse_end,
    plus 2 lead, lead = 10 % of that duration); the taper is `lead` wide. What comes later in a
    column (a second reflection) is cut off."""
    t = record.time
    duration = pulse_end(t, record.eps_i, threshold) - pulse_front(t, record.eps_i, threshold)
    lead = 0.1 * duration if lead is None else lead
    length = duration + 2 * lead if length is None else length

    def one(s):
        return window(t, s, pulse_front(t, s, threshold) - lead, length, lead)

    return GaugeRecord(t, one(record.eps_i), one(record.eps_r), one(record.eps_t), record.source)


@dataclass(frozen=True)
class FaceWaves:
    """The three waves at the specimen's faces, on the record's time grid."""
    time: np.ndarray
    eps_i: np.ndarray
    eps_r: np.ndarray
    eps_t: np.ndarray


def waves_at_faces(record, bar, gauge_in, gauge_out, dispersion_correction=True):
    """The record's waves shifted from the gauges to the faces: the incident wave travels
    gauge_in (m, gauge to input face) towards the specimen, the reflected one came from it, the
    transmitted one travelled gauge_out (m, output face to gauge) away from it. With
    dispersion_correction, each Fourier component moves at the first-mode c(f) of the bar
    (concretedem.dispersion.shift), otherwise everything at c_b."""
    dt = record.dt

    def move(x, distance):
        return dispersion.shift(x, dt, distance, bar, dispersion=dispersion_correction)

    return FaceWaves(record.time, move(record.eps_i, +gauge_in), move(record.eps_r, -gauge_in),
                     move(record.eps_t, -gauge_out))


def _delay(time, x, tau):
    """x delayed by tau (linear interpolation, zero where there is no data)."""
    return np.interp(time - tau, time, x, left=0.0, right=0.0)


def align_fronts(faces, threshold=0.05, transit_time=0.0):
    """The face waves with the reflected pulse moved in time so that its front (pulse_front)
    coincides with the incident one's, and the transmitted pulse's front transit_time (s, the
    specimen's transit time, 0 by default) after it. For measured signals whose gauge distances
    or bar wave speed are known to a few samples only."""
    t = faces.time
    t_i = pulse_front(t, faces.eps_i, threshold)
    eps_r = _delay(t, faces.eps_r, t_i - pulse_front(t, faces.eps_r, threshold))
    eps_t = _delay(t, faces.eps_t, t_i + transit_time - pulse_front(t, faces.eps_t, threshold))
    return FaceWaves(t, faces.eps_i.copy(), eps_r, eps_t)


def face_quantities(faces, bar):
    """Forces (N) and velocities (m/s) at the two faces (signs in the module docstring)."""
    AE = bar.area * bar.E
    return {"F_in": AE * (faces.eps_i + faces.eps_r), "F_out": AE * faces.eps_t,
            "V_in": bar.c0 * (faces.eps_i - faces.eps_r), "V_out": bar.c0 * faces.eps_t}


def equilibrium_ratio(F_in, F_out, floor=0.05):
    """R = F_out / F_in, NaN where |F_in| < floor x max |F_in|."""
    F_in = np.asarray(F_in, dtype=float)
    R = np.full(F_in.shape, np.nan)
    ok = np.abs(F_in) >= floor * np.max(np.abs(F_in))
    R[ok] = np.asarray(F_out)[ok] / F_in[ok]
    return R


def equilibrium(F_in, F_out, floor=0.05):
    """Delta = 2 (F_in - F_out) / (F_in + F_out), NaN where |F_in + F_out| / 2 < floor x its
    maximum."""
    F_in, F_out = np.asarray(F_in, dtype=float), np.asarray(F_out, dtype=float)
    mean = 0.5 * (F_in + F_out)
    out = np.full(mean.shape, np.nan)
    if mean.size == 0 or np.max(np.abs(mean)) == 0.0:
        return out
    ok = np.abs(mean) >= floor * np.max(np.abs(mean))
    out[ok] = (F_in[ok] - F_out[ok]) / mean[ok]
    return out


def record_length_check(faces, bar, gauge_in, gauge_out, dispersion_correction=True,
                        threshold=0.05):
    """Is the record long enough for the dispersion correction (module docstring)? Returns a
    dict: window = max(L_g) / c_g,min (s; 0 without the correction), loading_end (the end of
    the incident pulse at the input face, pulse_end of faces.eps_i), record_end (the last
    time), required_end = loading_end + window, ok = record_end >= required_end."""
    t = faces.time
    window = 0.0
    if dispersion_correction:
        window = max(gauge_in, gauge_out) / dispersion.minimum_group_velocity(bar)
    loading_end = pulse_end(t, faces.eps_i, threshold)
    required = loading_end + window
    return {"window": window, "loading_end": loading_end, "record_end": float(t[-1]),
            "required_end": required, "ok": bool(t[-1] >= required)}


def integral_from(time, rate, t0):
    """The integral of rate from the first sample at or after t0 (trapezoids on the grid;
    zero up to that sample)."""
    time, rate = np.asarray(time, dtype=float), np.asarray(rate, dtype=float)
    k0 = int(np.searchsorted(time, t0, side="left"))
    out = np.zeros(time.shape)
    out[k0 + 1:] = np.cumsum(0.5 * (rate[k0 + 1:] + rate[k0:-1]) * np.diff(time[k0:]))
    return out


def wave_analyses(faces, bar, specimen_length, specimen_area, start_time=None):
    """The face quantities and the one-, two- and three-wave stress (Pa), strain rate (1/s)
    and strain of a specimen of length l_s and area A_s, with R = F_out / F_in (module
    docstring). Strains integrate from start_time (default: the foot of the incident pulse at
    the input face). Returns a dict of arrays keyed F_in, F_out, V_in, V_out, sigma_1..3,
    edot_1..3, strain_1..3, R, and 'start_time'."""
    q = face_quantities(faces, bar)
    t = faces.time
    if start_time is None:
        start_time = pulse_foot(t, faces.eps_i)
    A_s, l_s = specimen_area, specimen_length
    q["sigma_1"] = q["F_out"] / A_s
    q["sigma_2"] = q["F_in"] / A_s
    q["edot_1"] = -2 * bar.c0 * faces.eps_r / l_s
    q["edot_2"] = q["edot_1"].copy()
    for k in "12":
        q[f"strain_{k}"] = integral_from(t, q[f"edot_{k}"], start_time)
    three = three_wave(t, q["F_in"], q["F_out"], q["V_in"], q["V_out"], l_s, A_s, start_time)
    q.update({f"{key}_3": three[key] for key in ("sigma", "edot", "strain")})
    q["R"] = three["R"]
    q["equilibrium"] = three["equilibrium"]
    q["start_time"] = start_time
    return q


def three_wave(time, F_in, F_out, V_in, V_out, specimen_length, specimen_area, start_time):
    """The three-wave stress, strain rate and strain of the specimen from the face forces and
    velocities (Eq. 8 and 7; signs in the module docstring): sigma = (F_in + F_out) / (2 A_s),
    edot = (V_in - V_out) / l_s, strain = the integral of edot from start_time,
    R = F_out / F_in and equilibrium = 2 (F_in - F_out) / (F_in + F_out). The one place of these formulas: wave_analyses (gauge records) and
    concretedem.shpb_lab (the face quantities a deck reports) use it."""
    F_in, F_out = np.asarray(F_in, dtype=float), np.asarray(F_out, dtype=float)
    edot = (np.asarray(V_in, dtype=float) - np.asarray(V_out, dtype=float)) / specimen_length
    return {"sigma": (F_in + F_out) / (2 * specimen_area), "edot": edot,
            "strain": integral_from(np.asarray(time, dtype=float), edot, start_time),
            "R": equilibrium_ratio(F_in, F_out), "equilibrium": equilibrium(F_in, F_out)}


def platen_tables(time, V_in, V_out, origin, direction=+1):
    """The velocity tables of the two platens: (t, v_input_platen), (t, v_output_platen) from
    the sample `origin` on (table time t = record time - origin, rows with t >= 0, written as
    multiples of the time step), velocities along
    +axis of the deck (direction = +1: the input bar pushes towards +axis; -1: towards -axis)."""
    if direction not in (+1, -1):
        raise ValueError(f"direction {direction} must be +1 or -1")
    time = np.asarray(time, dtype=float)
    dt = (time[-1] - time[0]) / (time.size - 1)
    keep = time >= origin - 1e-6 * dt
    t = dt * np.arange(np.count_nonzero(keep))  # origin is a sample of the uniform grid
    return (t, direction * np.asarray(V_in)[keep]), (t, direction * np.asarray(V_out)[keep])


def write_velocity_table(path, time, velocity, comments=()):
    """A velocity table for fix platen (read_velocity_table of src/loading.h): '#' comment
    lines, then one 'time velocity' row per line, times strictly increasing."""
    time = np.asarray(time, dtype=float)
    v = np.asarray(velocity, dtype=float)
    if time.size < 2 or not np.all(np.diff(time) > 0):
        raise ValueError(f"{path}: a velocity table needs two or more strictly increasing times")
    if not (np.all(np.isfinite(time)) and np.all(np.isfinite(v))):
        raise ValueError(f"{path}: times and velocities must be finite")
    v = np.where(np.abs(v) < _SMALLEST_NORMAL, 0.0, v)
    t = np.where(np.abs(time) < _SMALLEST_NORMAL, 0.0, time)
    with open(path, "w") as fh:
        for c in comments:
            fh.write(f"# {c}\n")
        fh.write("# time (s)   velocity (m/s)\n")
        for a, b in zip(t, v):
            fh.write(f"{a:.12e} {b:.12e}\n")


# the columns of the signals file: (key, header name, unit, factor from SI)
SIGNAL_COLUMNS = (
    ("time", "time", "s", 1.0),
    ("eps_i", "eps_i", "-", 1.0), ("eps_r", "eps_r", "-", 1.0), ("eps_t", "eps_t", "-", 1.0),
    ("F_in", "F_in", "N", 1.0), ("F_out", "F_out", "N", 1.0),
    ("V_in", "V_in", "m/s", 1.0), ("V_out", "V_out", "m/s", 1.0),
    ("sigma_1", "sigma_1", "MPa", 1e-6), ("sigma_2", "sigma_2", "MPa", 1e-6),
    ("sigma_3", "sigma_3", "MPa", 1e-6),
    ("edot_1", "edot_1", "1/s", 1.0), ("edot_2", "edot_2", "1/s", 1.0),
    ("edot_3", "edot_3", "1/s", 1.0),
    ("strain_1", "strain_1", "-", 1.0), ("strain_2", "strain_2", "-", 1.0),
    ("strain_3", "strain_3", "-", 1.0),
    ("R", "R", "-", 1.0),
    ("equilibrium", "equilibrium", "-", 1.0),
)


def write_signals(path, faces, analyses, comments=()):
    """The face waves and the analyses as a text table: '#' comment lines, a '#' header line
    of column names with units, one row per sample (numpy.loadtxt reads it; R may be nan)."""
    data = {"time": faces.time, "eps_i": faces.eps_i, "eps_r": faces.eps_r,
            "eps_t": faces.eps_t, **analyses}
    cols = np.column_stack([np.asarray(data[key]) * factor
                            for key, _, _, factor in SIGNAL_COLUMNS])
    header = " ".join(f"{name}({unit})" for _, name, unit, _ in SIGNAL_COLUMNS)
    with open(path, "w") as fh:
        for c in comments:
            fh.write(f"# {c}\n")
        fh.write(f"# {header}\n")
        np.savetxt(fh, cols, fmt="%.9e")


def read_signals(path):
    """The signals file of write_signals back: dict column name -> array (SI, stress in MPa as
    written). Files written before the equilibrium column existed lack it."""
    names = [name for _, name, _, _ in SIGNAL_COLUMNS]
    data = np.loadtxt(path, comments="#", ndmin=2)
    if data.shape[1] == len(names) - 1:
        names = names[:-1]
    if data.shape[1] != len(names):
        raise ValueError(f"{path}: {data.shape[1]} columns, {len(names)} expected")
    return {n: data[:, k] for k, n in enumerate(names)}


def analyse(record, bar, gauge_in, gauge_out, specimen_length, specimen_diameter,
            dispersion_correction=True, windowed=False, align="distance", threshold=0.05,
            transit_time=0.0):
    """The whole chain on a gauge record: optional windowing (window_pulses), the shift to the
    faces (waves_at_faces), optional alignment of the fronts (align = 'distance': the gauge
    distances alone set the timing; 'fronts': align_fronts), then wave_analyses. Returns
    (faces, analyses)."""
    if windowed:
        record = window_pulses(record, threshold)
    faces = waves_at_faces(record, bar, gauge_in, gauge_out, dispersion_correction)
    if align == "fronts":
        faces = align_fronts(faces, threshold, transit_time)
    elif align != "distance":
        raise ValueError(f"align '{align}' must be 'distance' or 'fronts'")
    area = np.pi * specimen_diameter**2 / 4
    start = pulse_foot(faces.time, faces.eps_i, threshold)
    return faces, wave_analyses(faces, bar, specimen_length, area, start)
