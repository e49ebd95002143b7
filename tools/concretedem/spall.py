"""Analysis of the spalling runs (examples/spalling/in.spall; Hentz et al. 2004, Sections 3.2
and 3.3): rupture planes, their distance Z_c from the free end and their
time, the homogenized axial stress just before rupture, the ejection velocity V_e of the
fragments and sigma_td = rho C0 V_e. Pure functions on numpy arrays and on what the readers of
concretedem.lammpsio return; `cdem spall` (commands/spall.py) wires them to the files.

The specimen's axis is z, the impacted face at z = 0 and the free face at z = L.

Rupture planes (the criterion)
------------------------------
On a snapshot (by default the last of the dump), every element is placed at its initial axial
position z0 (the first snapshot, matched by id) and sorted into the slices of the chunk
averages (the same edges, so that dump and chunk slices agree). Then:

1. candidates: each band of consecutive slices whose mean damage (compute damage/atom) is at
   least `damage_threshold` gives one candidate plane, at the centre of its most damaged
   slice;
2. fragments: the candidates cut the specimen (by z0) into pieces; each piece has the
   mass-weighted mean axial velocity of its elements (equal element densities: weights r^3);
3. a candidate is a rupture plane when the piece on its free side moves away from the piece on
   its impacted side by at least `velocity_jump` (v_free - v_impacted >= velocity_jump). The
   candidate with the smallest jump below the threshold is dropped, the pieces are formed
   again, until every remaining candidate passes.

Z_c = L - z of a plane. The time of rupture is the first output time at which the mean damage
of the plane's slice in the chunk file reaches `damage_threshold`. The homogenized stress just
before rupture is the largest tensile axial stress of that slice up to the time of rupture:
the sum of the per-atom stresses (compute stress/atom, stress x volume, virial part) over the
slice divided by its volume A x slice thickness (the paper's homogenization by analogy with a
continuum). Tension positive.

Ejection velocity: V_e of a plane is the velocity of the piece on its free side less that of
the piece on its impacted side, averaged over the snapshots from `settle` after the time of
rupture to the end (once separated, a free fragment's mean velocity is constant; the piece
held by the platen oscillates about its own mean). sigma_td = rho C0 V_e (Eq. 9).

Separation from the driven face: a plane whose slice centre lies within `face_zone` of the
impacted face (default: four largest element radii: in.spall's driven layer is one largest
radius thick, and the links of its elements reach gamma (r_i + r_j) <= 3 largest radii
further at gamma 1.5) is the specimen leaving the driven layer, which is bonded to it and held at
the table's velocity (zero once the pulse has passed) or the bar's: it is reported apart
(`face_planes`, the table's "face separation" column), still cuts the pieces (the layer's
velocity would otherwise enter the mean of the piece beside it), and is not counted among the
rupture planes.

The specimen counts as crushed when more than `CRUSHED_LENGTH_FRACTION` of its slices have a
mean damage of at least `damage_threshold` (damage spread over the specimen, the paper's
Fig. 11 for the static model).
"""

import re

import numpy as np

from .damage import slice_profile
from .errors import InputError
from .lammpsio import sorted_by_id
from .spall_reference import CONCRETE, EXPERIMENTS, SIMULATIONS, SPECIMEN

DAMAGE_THRESHOLD = 0.2      # mean damage of a slice that makes it a candidate
VELOCITY_JUMP = 0.5         # m/s, the separation speed that makes a candidate a rupture plane
SETTLE = 50e-6              # s after rupture before V_e is averaged
CRUSHED_LENGTH_FRACTION = 0.25
FACE_RADII = 4.0            # largest radii from the impacted face: the driven layer's zone
DAMAGED_AT = 0.1            # damage of an element that counts it as damaged


# ----------------------------------------------------------------------------- the run's files

def run_settings(log_text):
    """(test, model, rate, driver) from the lines in.spall prints: 'spalling BE16, model rate:
    local T = ... Pa rate hentz tau auto' (rate is '' without a rate law) and 'spalling driver
    bar: ...' (table or bar; table when the line is absent, as in the logs of the deck before
    it had the bar), and the pair style's shear_rupture (yes | no) and gamma (None without a
    pair_style line); None without the first line."""
    m = re.search(r"^spalling (\w+), model (\w+): local T = ([0-9.e+-]+) Pa ?(.*)$", log_text,
                  re.M)
    if not m:
        return None
    driver = re.search(r"^spalling driver (\w+):", log_text, re.M)
    # the pair style's shear rupture and gamma: its last pair_style line with the variables
    # substituted (LAMMPS echoes each command as read and again as substituted); the style's
    # default shear_rupture, no, and gamma None when the log has no such line; a line without
    # the keyword takes the parameter file's condition, which the pair style reports
    # ("pair concrete: shear_rupture yes (from FILE)")
    shear, gamma = "no", None
    for line in re.findall(r"^pair_style\s+concrete\b(.*)$", log_text, re.M):
        if "$" not in line:
            sr = re.search(r"\bshear_rupture\s+(\w+)", line)
            shear = sr.group(1) if sr else None
            g = re.search(r"\bgamma\s+([0-9.eE+-]+)", line)
            gamma = float(g.group(1)) if g else None
    if shear is None:
        applied = re.findall(r"^pair concrete: shear_rupture (\w+) \(from", log_text, re.M)
        shear = applied[-1] if applied else "no"
    return {"test": m.group(1), "model": m.group(2), "T": float(m.group(3)),
            "rate": m.group(4).strip(), "driver": driver.group(1) if driver else "table",
            "shear_rupture": shear, "gamma": gamma}


def run_cost(log_text):
    """(wall time s, ranks, steps) of the last 'Loop time of ...' line of a log, or None."""
    found = re.findall(r"^Loop time of ([0-9.e+-]+) on (\d+) procs for (\d+) steps", log_text,
                       re.M)
    if not found:
        return None
    wall, procs, steps = found[-1]
    return float(wall), int(procs), int(steps)


def timestep_of(thermo_runs):
    """The time step (s) from the Step and Time columns of the last thermo block that has both
    and more than one step."""
    for run in reversed(thermo_runs):
        if "Step" in run and "Time" in run and len(run["Step"]) > 1:
            steps, time = run["Step"], run["Time"]
            if steps[-1] > steps[0]:
                return float((time[-1] - time[0]) / (steps[-1] - steps[0]))
    raise InputError("no thermo block with Step and Time columns over more than one step")


def slice_edges_of(chunk, where="the chunk file"):
    """The slice edges (m) of bin/1d chunks: their centres (Coord1) of the first block, equal
    widths."""
    centres = chunk["columns"]["Coord1"][0]
    if centres.size < 2:
        raise InputError(f"{where}: fewer than two slices")
    width = np.diff(centres)
    if np.any(np.abs(width - width[0]) > 1e-6 * abs(width[0])):
        raise InputError(f"{where}: slices of unequal width")
    w = width[0]
    return np.concatenate((centres - 0.5 * w, [centres[-1] + 0.5 * w]))


def aligned_frames(frames, where="the dump"):
    """The dump's frames with their rows in atom-ID order, all with the same atoms (ValueError
    if an atom was lost)."""
    out = [sorted_by_id(f) for f in frames]
    ids = out[0]["id"]
    for f, cols in zip(frames, out):
        if cols["id"].shape != ids.shape or np.any(cols["id"] != ids):
            raise InputError(f"{where}: the atoms at step {f['timestep']} differ from those "
                             f"of the first snapshot")
    return out


def weights(columns):
    """Mass weights of elements of equal density: r^3 (radius or diameter column), else 1."""
    if "radius" in columns:
        return columns["radius"] ** 3
    if "diameter" in columns:
        return columns["diameter"] ** 3
    return np.ones_like(columns["id"])


# ------------------------------------------------------------------------------- the analysis

def slice_stress(chunk, area, stress="c_stress[3]"):
    """Homogenized axial stress (Pa, tension positive) of every slice at every output: the
    sum of the per-atom stress x volume over the slice (mean x Ncount) / (area x thickness).
    Shape (outputs, slices)."""
    columns = chunk["columns"]
    for name in (stress, "Ncount", "Coord1"):
        if name not in columns:
            raise InputError(f"no column {name!r} in the chunk file (columns: "
                             f"{' '.join(columns)})")
    width = np.diff(slice_edges_of(chunk))[0]
    return columns[stress] * columns["Ncount"] / (area * width)


def piece_velocities(z0, vz, weight, cuts, lo, hi):
    """Mass-weighted mean axial velocity of the pieces between the cuts (increasing z0) over
    [lo, hi]: len(cuts) + 1 values (nan for an empty piece)."""
    bounds = np.concatenate(([lo], np.sort(cuts), [hi]))
    index = np.clip(np.searchsorted(bounds, z0, side="right") - 1, 0, len(bounds) - 2)
    mass = np.bincount(index, weights=weight, minlength=len(bounds) - 1)
    momentum = np.bincount(index, weights=weight * vz, minlength=len(bounds) - 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(mass > 0, momentum / np.where(mass > 0, mass, 1.0), np.nan)


def damage_bands(profile, damage_threshold=DAMAGE_THRESHOLD):
    """Bands of consecutive slices with mean damage >= damage_threshold: list of dicts with
    the slice indexes lo..hi (inclusive), the most damaged slice `peak` and its centre z."""
    mean = np.nan_to_num(profile["mean_damage"], nan=0.0)
    above = mean >= damage_threshold
    bands = []
    k = 0
    while k < len(above):
        if not above[k]:
            k += 1
            continue
        start = k
        while k + 1 < len(above) and above[k + 1]:
            k += 1
        peak = start + int(np.argmax(mean[start:k + 1]))
        bands.append({"lo": start, "hi": k, "peak": peak, "z": float(profile["centre"][peak]),
                      "damage": float(mean[peak])})
        k += 1
    return bands


def rupture_planes(z0, damage, vz, weight, edges, damage_threshold=DAMAGE_THRESHOLD,
                   velocity_jump=VELOCITY_JUMP):
    """The rupture planes of one snapshot (the criterion of the module docstring).

    z0: initial axial positions; damage, vz, weight: per element; edges: slice edges. Returns
    (planes, profile, candidates): planes and candidates are lists of dicts with "z" (m), the
    slice "index", "damage" (mean of the slice) and, for planes, "jump" (m/s, v_free -
    v_impacted); profile is damage.slice_profile's."""
    profile = slice_profile(z0, damage, edges)
    candidates = [{"z": b["z"], "index": b["peak"], "damage": b["damage"]}
                  for b in damage_bands(profile, damage_threshold)]
    kept = list(candidates)
    lo, hi = edges[0], edges[-1]
    while kept:
        v = piece_velocities(z0, vz, weight, [p["z"] for p in kept], lo, hi)
        jumps = np.nan_to_num(v[1:] - v[:-1], nan=-np.inf)
        worst = int(np.argmin(jumps))
        if jumps[worst] >= velocity_jump:
            for p, j in zip(kept, jumps):
                p["jump"] = float(j)
            break
        kept.pop(worst)
    return [dict(p) for p in kept], profile, candidates


def first_time_at_or_above(times, values, threshold):
    """The first time at which values >= threshold, or None."""
    hit = np.flatnonzero(np.asarray(values) >= threshold)
    return float(times[hit[0]]) if hit.size else None


def stress_before(times, sigma, t_rupture):
    """(largest stress, its time) of a stress history up to t_rupture (inclusive)."""
    times = np.asarray(times)
    upto = times <= t_rupture + 1e-12 * max(1.0, abs(t_rupture))
    if not np.any(upto):
        return None, None
    k = int(np.argmax(np.where(upto, sigma, -np.inf)))
    return float(sigma[k]), float(times[k])


def ejection_velocity(times, z0, frames, weight, cuts, lo, hi, index, t_from):
    """V_e of the plane `index` among the cuts: the mean over the frames with time >= t_from of
    v(piece index + 1) - v(piece index); returns (mean, std, series of (time, V_e)) with nan
    when no frame is that late."""
    series = []
    for t, cols in zip(times, frames):
        v = piece_velocities(z0, cols["vz"], weight, cuts, lo, hi)
        series.append((float(t), float(v[index + 1] - v[index])))
    late = np.array([ve for t, ve in series if t >= t_from])
    if late.size == 0:
        return float("nan"), float("nan"), series
    return float(late.mean()), float(late.std()), series


def analyse(frames, chunk, thermo_runs, log_text="", c0=None, rho=None, area=None,
            length=None, damage_threshold=DAMAGE_THRESHOLD, velocity_jump=VELOCITY_JUMP,
            settle=SETTLE, snapshot=-1, face_zone=None, where="the run"):
    """Everything `cdem spall` reports for one run. frames: read_dump of the per-atom dump
    (id, radius, z, vz and a damage column `c_dmg` or named like *damage*); chunk:
    read_ave_chunk of the slices (Coord1 Ncount vz c_stress[3] c_dmg); thermo_runs:
    read_thermo of the log. face_zone (m): planes closer than this to the impacted face are
    separations from the driven layer (default: four largest radii). Returns a
    dict (see the keys below)."""
    from .damage import damage_column
    c0 = c0 if c0 is not None else float(np.sqrt(CONCRETE["E"] / CONCRETE["rho"]))
    rho = rho if rho is not None else CONCRETE["rho"]
    area = area if area is not None else np.pi * (0.5 * SPECIMEN["diameter"]) ** 2
    dt = timestep_of(thermo_runs)
    cols = aligned_frames(frames, where)
    first, last = cols[0], cols[snapshot]
    dname = damage_column(last, None, where)
    z0 = first["z"]
    w = weights(first)
    edges = slice_edges_of(chunk)
    L = length if length is not None else float(edges[-1])
    times = np.array([f["timestep"] for f in frames], dtype=float) * dt
    planes, profile, candidates = rupture_planes(z0, last[dname], last["vz"], w, edges,
                                                 damage_threshold, velocity_jump)
    chunk_times = chunk["timestep"] * dt
    sigma = slice_stress(chunk, area)
    chunk_damage = chunk["columns"].get("c_dmg")
    for c in candidates:
        c["Z_c"] = L - c["z"]
        c["t_damage"] = (first_time_at_or_above(chunk_times, chunk_damage[:, c["index"]],
                                                damage_threshold)
                         if chunk_damage is not None else None)
    cuts = [p["z"] for p in planes]
    for j, p in enumerate(planes):
        p["Z_c"] = L - p["z"]
        k = p["index"]
        t_r = None
        if chunk_damage is not None:
            t_r = first_time_at_or_above(chunk_times, chunk_damage[:, k], damage_threshold)
        p["t_rupture"] = t_r
        if t_r is not None:
            p["sigma_hom"], p["t_sigma_hom"] = stress_before(chunk_times, sigma[:, k], t_r)
        else:
            p["sigma_hom"], p["t_sigma_hom"] = None, None
        t_from = (t_r if t_r is not None else 0.0) + settle
        p["V_e"], p["V_e_std"], p["V_e_series"] = ejection_velocity(
            times, z0, cols, w, cuts, edges[0], edges[-1], j, t_from)
        p["sigma_Ve"] = rho * c0 * p["V_e"]
    if face_zone is None:
        radius = first.get("radius")
        face_zone = FACE_RADII * (float(np.max(radius)) if radius is not None else 0.0)
    for p in planes:
        p["face"] = bool(p["z"] - edges[0] < face_zone)
    face_planes = [p for p in planes if p["face"]]
    planes = [p for p in planes if not p["face"]]
    # the paper's order: first in time first (then the farther from the free end)
    planes.sort(key=lambda p: (p["t_rupture"] if p["t_rupture"] is not None else np.inf,
                               -p["Z_c"]))
    damage = last[dname]
    above = np.nan_to_num(profile["mean_damage"], nan=0.0) >= damage_threshold
    result = {
        "timestep": dt, "c0": c0, "rho": rho, "area": area, "length": L,
        "damage_threshold": damage_threshold, "velocity_jump": velocity_jump,
        "settle": settle, "snapshot_time": float(times[snapshot]),
        "planes": planes, "face_planes": face_planes, "face_zone": face_zone,
        "candidates": candidates, "profile": profile, "edges": edges,
        "damage_column": dname,
        "mean_damage": float(np.mean(damage)),
        "damaged_fraction": float(np.mean(damage >= DAMAGED_AT)),
        "damaged_length_fraction": float(np.mean(above)),
        "crushed": bool(np.mean(above) > CRUSHED_LENGTH_FRACTION),
        "times": times, "chunk_times": chunk_times, "sigma": sigma,
        "settings": run_settings(log_text), "cost": run_cost(log_text),
    }
    result.update(link_counts(thermo_runs, L / c0))
    return result


def link_counts(thermo_runs, t_reflection):
    """Link counts of the last thermo block with Time and c_links[1], c_links[3]: created,
    broken at the end, broken when the front reaches the free face (t_reflection), the time
    series."""
    for run in reversed(thermo_runs):
        if all(k in run for k in ("Time", "c_links[1]", "c_links[3]")) and len(run["Time"]):
            t, broken = run["Time"], run["c_links[3]"]
            before = broken[t <= t_reflection]
            return {"links_created": int(run["c_links[1]"][-1]), "broken_final": int(broken[-1]),
                    "broken_before_reflection": int(before[-1]) if before.size else 0,
                    "t_reflection": t_reflection, "link_time": t, "link_broken": broken}
    raise InputError("no thermo block with Time, c_links[1] and c_links[3]")


# ------------------------------------------------------------------------ the results table

def reference(test, model):
    """(experiments, paper's simulation or None) of Table 1 and Table 2 for a test and model."""
    return EXPERIMENTS.get(test), SIMULATIONS.get((test, model))


def _join(values, scale=1.0, fmt="{:.3g}"):
    values = [v for v in values if v is not None and np.isfinite(v)]
    return "; ".join(fmt.format(v * scale) for v in values) if values else "-"


TABLE_COLUMNS = (
    # key, header of the Markdown table
    ("run", "run"), ("test", "test"), ("model", "model"), ("rate", "rate law"),
    ("driver", "driver"), ("gamma", "gamma"), ("shear_rupture", "shear rupture"),
    ("ranks", "ranks"), ("wall", "wall time (s)"), ("steps", "steps"),
    ("t_end", "t end (ms)"),
    ("bands", "damage bands Z_c (mm)"), ("face", "face separation V (m/s)"),
    ("planes", "planes"), ("Z_c", "Z_c (mm)"),
    ("t_rupture", "t rupture (µs)"),
    ("sigma_hom", "σ hom. (MPa)"), ("V_e", "V_e (m/s)"), ("sigma_Ve", "ρ C0 V_e (MPa)"),
    ("broken", "broken links (%)"), ("damaged", "damaged elements (%)"),
    ("crushed", "crushed"),
    ("exp_Z_c", "exp. Z_c (mm)"), ("exp_sigma", "exp. σ_td (MPa)"),
    ("sim_Z_c", "paper Z_c (mm)"), ("sim_sigma_hom", "paper σ hom. (MPa)"),
    ("sim_V_e", "paper V_e (m/s)"), ("sim_sigma_Ve", "paper ρ C0 V_e (MPa)"),
)


def table_row(name, result):
    """One row of the results table (strings) for a run analysed by analyse()."""
    s = result["settings"] or {}
    test, model = s.get("test", "?"), s.get("model", "?")
    exp, sim = reference(test, model)
    cost = result["cost"]
    planes = result["planes"]
    row = {
        "run": name, "test": test, "model": model, "rate": s.get("rate") or "none",
        "driver": s.get("driver", "?"), "shear_rupture": s.get("shear_rupture", "?"),
        "gamma": f"{s['gamma']:g}" if s.get("gamma") is not None else "-",
        "ranks": str(cost[1]) if cost else "-", "wall": f"{cost[0]:.0f}" if cost else "-",
        "steps": str(cost[2]) if cost else "-",
        "t_end": f"{result['snapshot_time'] * 1e3:.3g}",
        "bands": _join([result["length"] - c["z"] for c in result["candidates"]], 1e3,
                       "{:.0f}"),
        "face": _join([p["V_e"] for p in result.get("face_planes", [])], 1.0, "{:.2f}"),
        "planes": str(len(planes)),
        "Z_c": _join([p["Z_c"] for p in planes], 1e3, "{:.0f}"),
        "t_rupture": _join([p["t_rupture"] for p in planes], 1e6, "{:.0f}"),
        "sigma_hom": _join([p["sigma_hom"] for p in planes], 1e-6, "{:.1f}"),
        "V_e": _join([p["V_e"] for p in planes], 1.0, "{:.2f}"),
        "sigma_Ve": _join([p["sigma_Ve"] for p in planes], 1e-6, "{:.1f}"),
        "broken": f"{100 * result['broken_final'] / max(result['links_created'], 1):.1f}",
        "damaged": f"{100 * result['damaged_fraction']:.1f}",
        "crushed": "yes" if result["crushed"] else "no",
        "exp_Z_c": _join(exp["Z_c"], 1e3, "{:.1f}") if exp else "-",
        "exp_sigma": f"{exp['sigma_td'] * 1e-6:.1f}" if exp else "-",
        "sim_Z_c": _join(sim["Z_c"], 1e3, "{:.0f}") if sim else "-",
        "sim_sigma_hom": f"{sim['sigma_hom'] * 1e-6:.0f}" if sim else "-",
        "sim_V_e": _join(sim["V_e"], 1.0, "{:.1f}") if sim else "-",
        "sim_sigma_Ve": _join(sim["sigma_Ve"], 1e-6, "{:.1f}") if sim else "-",
    }
    if model == "static" and sim is None and exp:
        row["sim_Z_c"] = "crushed"
    return row


def csv_rows(name, result):
    """Rows of the CSV results table: one per rupture plane (one row with empty plane columns
    when there is none), numbers in SI units, with the reference values of the plane's rank."""
    s = result["settings"] or {}
    test, model = s.get("test", ""), s.get("model", "")
    exp, sim = reference(test, model)
    cost = result["cost"] or ("", "", "")
    base = {"run": name, "test": test, "model": model, "rate": s.get("rate", ""),
            "driver": s.get("driver", ""), "shear_rupture": s.get("shear_rupture", ""),
            "gamma": s.get("gamma") if s.get("gamma") is not None else "",
            "ranks": cost[1], "wall_s": cost[0], "steps": cost[2],
            "t_end_s": result["snapshot_time"],
            "bands_Z_c": ";".join(repr(result["length"] - c["z"]) for c in result["candidates"]),
            "face_separation_V": ";".join(repr(p["V_e"]) for p in result.get("face_planes", [])),
            "planes": len(result["planes"]),
            "links_created": result["links_created"], "broken_final": result["broken_final"],
            "broken_before_reflection": result["broken_before_reflection"],
            "mean_damage": result["mean_damage"], "damaged_fraction": result["damaged_fraction"],
            "damaged_length_fraction": result["damaged_length_fraction"],
            "crushed": int(result["crushed"]), "c0_m_s": result["c0"], "rho_kg_m3": result["rho"]}
    rows = []
    for j, p in enumerate(result["planes"] or [None]):
        row = dict(base)
        row["plane"] = j + 1 if p else ""
        for key in ("Z_c", "t_rupture", "sigma_hom", "t_sigma_hom", "V_e", "V_e_std",
                    "sigma_Ve"):
            row[key] = "" if p is None or p.get(key) is None else p[key]
        row["exp_Z_c"] = exp["Z_c"][j] if exp and j < len(exp["Z_c"]) else ""
        row["exp_sigma_td"] = exp["sigma_td"] if exp and j == 0 else ""
        row["sim_Z_c"] = sim["Z_c"][j] if sim and j < len(sim["Z_c"]) else ""
        row["sim_sigma_hom"] = sim["sigma_hom"] if sim else ""
        row["sim_V_e"] = sim["V_e"][j] if sim and j < len(sim["V_e"]) else ""
        row["sim_sigma_Ve"] = sim["sigma_Ve"][j] if sim and j < len(sim["sigma_Ve"]) else ""
        rows.append(row)
    return rows


def write_tables(results, csv_path, md_path, notes=()):
    """The results table of several runs: CSV (one row per plane) and Markdown (one row per
    run), the experiments (Table 1) and the paper's simulations (Table 2) beside them."""
    rows = [r for name, res in results for r in csv_rows(name, res)]
    keys = list(rows[0]) if rows else []
    with open(csv_path, "w") as fh:
        fh.write(",".join(keys) + "\n")
        for r in rows:
            fh.write(",".join(_csv(r[k]) for k in keys) + "\n")
    with open(md_path, "w") as fh:
        fh.write("| " + " | ".join(h for _, h in TABLE_COLUMNS) + " |\n")
        fh.write("|" + " --- |" * len(TABLE_COLUMNS) + "\n")
        for name, res in results:
            row = table_row(name, res)
            fh.write("| " + " | ".join(row[k] for k, _ in TABLE_COLUMNS) + " |\n")
        for n in notes:
            fh.write(f"\n{n}\n")


def _csv(value):
    if isinstance(value, float):
        return repr(value) if np.isfinite(value) else "nan"
    text = str(value)
    return f'"{text}"' if "," in text else text
