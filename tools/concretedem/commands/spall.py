"""Spalling runs: rupture planes, Z_c, homogenized stress, ejection velocity (PNG, CSV, MD).

For each run PREFIX of examples/spalling/in.spall (its files PREFIX.log, PREFIX.dump and
PREFIX.chunk; either driver of the face, the velocity table or the virtual input bar) the
rupture planes and their distance Z_c from the free end, the time of rupture, the
homogenized axial stress of the plane's slice just before rupture, the ejection velocity V_e
of the fragments and sigma_td = rho C0 V_e (Eq. 9), the damaged fraction and whether the
specimen is crushed; the criterion is in concretedem/spall.py's docstring and doc/tools.md.
Figures per run: PREFIX-spall-map.png (damage and axial velocity on an axial cut of the last
snapshot, Figs. 11, 14, 15 of the paper), PREFIX-spall-profile.png (damage and velocity along
the axis, the planes), PREFIX-spall-history.png (broken links, homogenized stress at the
planes, fragment velocities versus time, Figs. 12, 13). With --table NAME the results of all
runs (with their driver), beside Table 1 (experiments) and Table 2 (the paper's simulations),
go to NAME.csv and NAME.md.

    cdem spall BE16-rate
    cdem spall BE16-rate BE16-static BE12-rate --table results
    cdem spall BE16-rate BE16-rate-bar --table results
    cdem spall BE16-rate --c0 3840 --damage-threshold 0.3 --velocity-jump 1.0
"""

from pathlib import Path

import numpy as np

from .. import figures
from .. import spall, spall_reference
from ..cli import add_command
from ..errors import InputError
from ..lammpsio import read_ave_chunk, read_dump, read_thermo, sorted_by_id
from ..spall_reference import CONCRETE, SPECIMEN


def register(subparsers):
    p = add_command(subparsers, "spall", __doc__)
    p.add_argument("runs", nargs="+", metavar="PREFIX",
                   help="a run of in.spall: PREFIX.log, PREFIX.dump, PREFIX.chunk")
    p.add_argument("--c0", type=float, default=float(np.sqrt(CONCRETE["E"] / CONCRETE["rho"])),
                   help="wave speed C0 of sigma_td = rho C0 V_e, m/s (provisional default "
                        "sqrt(E / rho) of the concrete, as the loading tables)")
    p.add_argument("--rho", type=float, default=CONCRETE["rho"],
                   help="density of the concrete, kg/m3")
    p.add_argument("--diameter", type=float, default=SPECIMEN["diameter"],
                   help="specimen diameter, m (the area of the homogenized stress)")
    p.add_argument("--damage-threshold", type=float, default=spall.DAMAGE_THRESHOLD,
                   help="mean damage of a slice that makes it a candidate rupture plane, and "
                        "the one that times the rupture")
    p.add_argument("--velocity-jump", type=float, default=spall.VELOCITY_JUMP,
                   help="separation speed (m/s) of the pieces that makes a candidate a plane")
    p.add_argument("--face-zone", type=float, default=None,
                   help="planes closer than this (m) to the impacted face are the specimen "
                        f"leaving the driven layer, reported apart (default: {spall.FACE_RADII:g} "
                        "largest element radii: the driven layer of in.spall and the reach of "
                        "its links)")
    p.add_argument("--settle", type=float, default=spall.SETTLE,
                   help="time after rupture (s) from which V_e is averaged")
    p.add_argument("--table", metavar="NAME",
                   help="write the results of all runs to NAME.csv and NAME.md")
    p.add_argument("--outdir", help="folder of the figures (default: beside each run)")
    p.add_argument("--no-figures", action="store_true", help="only the numbers and tables")
    p.set_defaults(func=run)


def load(prefix):
    """(frames, chunk, thermo runs, log text) of a run."""
    paths = {ext: Path(f"{prefix}.{ext}") for ext in ("log", "dump", "chunk")}
    for path in paths.values():
        if not path.is_file():
            raise InputError(f"{path}: no such file (a run of in.spall writes PREFIX.log, "
                             f"PREFIX.dump and PREFIX.chunk)")
    text = paths["log"].read_text()
    frames = read_dump(paths["dump"])
    if len(frames) < 2:
        raise InputError(f"{paths['dump']}: fewer than two snapshots")
    return frames, read_ave_chunk(paths["chunk"]), read_thermo(paths["log"]), text


def summary(name, r):
    """Lines printed for a run."""
    s = r["settings"] or {}
    cost = r["cost"]
    lines = [f"{name}: test {s.get('test', '?')}, model {s.get('model', '?')}, "
             f"{s.get('rate') or 'no rate law'}, driver {s.get('driver', '?')}; dt "
             f"{r['timestep']:.4g} s, last snapshot "
             f"{r['snapshot_time'] * 1e3:.4g} ms"
             + (f", {cost[2]} steps in {cost[0]:.0f} s on {cost[1]} rank(s)" if cost else "")]
    lines.append(f"  links: {r['links_created']} created, {r['broken_final']} broken "
                 f"({100 * r['broken_final'] / max(r['links_created'], 1):.1f} %), "
                 f"{r['broken_before_reflection']} broken before the front reached the free "
                 f"face ({r['t_reflection'] * 1e6:.0f} us)")
    lines.append(f"  damage: mean {r['mean_damage']:.3f}, {100 * r['damaged_fraction']:.1f} % "
                 f"of the elements >= {spall.DAMAGED_AT}, "
                 f"{100 * r['damaged_length_fraction']:.0f} % of the slices >= "
                 f"{r['damage_threshold']}: {'crushed' if r['crushed'] else 'not crushed'}")
    bands = [f"z = {1e3 * c['z']:.0f} mm (Z_c = {1e3 * c['Z_c']:.0f} mm, damage "
             f"{c['damage']:.2f}"
             + (f", from {1e6 * c['t_damage']:.0f} us)" if c["t_damage"] is not None else ")")
             for c in r["candidates"]]
    lines.append(f"  {len(bands)} damage band(s): {'; '.join(bands) or '-'}; "
                 f"{len(r['planes'])} rupture plane(s)")
    for p in r["face_planes"]:
        t_r = f"{p['t_rupture'] * 1e6:.1f} us" if p["t_rupture"] is not None else "?"
        lines.append(f"  separation from the driven face (within {r['face_zone'] * 1e3:.1f} mm "
                     f"of it, not a rupture plane): z = {p['z'] * 1e3:.0f} mm at {t_r}, the "
                     f"specimen leaves the driven layer at {p['V_e']:.3f} m/s")
    for j, p in enumerate(r["planes"]):
        t_r = f"{p['t_rupture'] * 1e6:.1f} us" if p["t_rupture"] is not None else "?"
        if p["sigma_hom"] is None:
            hom = "?"
        elif p["sigma_hom"] <= 0:
            hom = f"no tension (largest {p['sigma_hom'] / 1e6:.1f} MPa)"
        else:
            hom = f"{p['sigma_hom'] / 1e6:.1f} MPa at {p['t_sigma_hom'] * 1e6:.1f} us"
        lines.append(f"  plane {j + 1}: z = {p['z'] * 1e3:.0f} mm, Z_c = {p['Z_c'] * 1e3:.0f} mm,"
                     f" rupture at {t_r}, homogenized stress before it {hom}; V_e = "
                     f"{p['V_e']:.3f} +- {p['V_e_std']:.3f} m/s, rho C0 V_e = "
                     f"{p['sigma_Ve'] / 1e6:.1f} MPa (jump at the last snapshot "
                     f"{p['jump']:.3f} m/s)")
    return lines


def run(args):
    area = np.pi * (0.5 * args.diameter) ** 2
    results = []
    for prefix in args.runs:
        frames, chunk, thermo, text = load(prefix)
        r = spall.analyse(frames, chunk, thermo, text, c0=args.c0, rho=args.rho, area=area,
                          damage_threshold=args.damage_threshold,
                          velocity_jump=args.velocity_jump, settle=args.settle,
                          face_zone=args.face_zone,
                          where=f"{prefix}.dump")
        name = Path(prefix).name
        print("\n".join(summary(name, r)))
        if not args.no_figures:
            outdir = Path(args.outdir) if args.outdir else Path(prefix).parent
            outdir.mkdir(parents=True, exist_ok=True)
            for path in draw(name, frames, chunk, r, outdir):
                print(f"wrote {path}")
        results.append((name, r))
    if args.table:
        notes = [f"Written by `cdem spall` from the runs' files. C0 = {args.c0:.0f} m/s, "
                 f"rho = {args.rho:g} kg/m3; rupture planes: slices (by initial position) "
                 f"with mean damage >= {args.damage_threshold} whose pieces separate at >= "
                 f"{args.velocity_jump} m/s, except those within "
                 + (f"{spall.FACE_RADII:g} largest radii" if args.face_zone is None else
                    f"{args.face_zone * 1e3:g} mm") +
                 f" of the impacted face (the specimen leaving the driven layer: "
                 f"'face separation', with the velocity of the rest relative to the layer); "
                 f"V_e averaged from {args.settle * 1e6:g} us after "
                 f"rupture to the end. exp.: Table 1 of Hentz et al. (2004); paper: its "
                 f"Table 2 (strong: T = 4 / 5.1 MPa; rate: T_s = 2.8 MPa with the rate law; "
                 f"static: crushed, no numbers)."]
        spall.write_tables(results, f"{args.table}.csv", f"{args.table}.md", notes)
        print(f"wrote {args.table}.csv, {args.table}.md")


# ---------------------------------------------------------------------------------- figures

def _cut_panel(ax, fig, x, radius, values, cmap, norm, label, title):
    """The elements of the axial cut y = mean (positions x) coloured by values."""
    collection = figures.draw_axial_cut(ax, x, radius, values, norm, cmap=cmap)
    ax.set_title(title, fontsize=9)
    fig.colorbar(collection, ax=ax, label=label, shrink=0.9)


def plane_positions(r, first, cols):
    """The current z (m) of each rupture plane: the centre of mass, now, of the elements of its
    slice (by initial z), which the separating pieces share."""
    edges, w = r["edges"], spall.weights(cols)
    current = []
    for p in r["planes"]:
        k = p["index"]
        inside = (first["z"] >= edges[k]) & (first["z"] < edges[k + 1])
        current.append(float(np.sum(w[inside] * cols["z"][inside]) / np.sum(w[inside]))
                       if inside.any() else float(p["z"]))
    return current


def _run_title(name, r):
    s = r["settings"] or {}
    return f"{name} ({s.get('test', '?')}, {s.get('model', '?')}, driver {s.get('driver', '?')})"


def _plane_line(ax, z_mm, text=None):
    """A rupture plane across a panel: a dashed line visible on any colour (white halo)."""
    from matplotlib import patheffects
    halo = [patheffects.withStroke(linewidth=2.6, foreground="w")]
    ax.axhline(z_mm, color="k", lw=1.0, ls="--", path_effects=halo, gid="rupture plane")
    if text:
        ax.annotate(text, (1.0, z_mm), xycoords=("axes fraction", "data"), xytext=(-3, 4),
                    textcoords="offset points", ha="right", fontsize=7, path_effects=halo)


def map_figure(name, frames, r):
    """Damage and axial velocity on the axial cut, both at the current positions of the last
    snapshot (as Figs. 11, 14, 15 of the paper: the fragments apart), with the same axes, and
    the rupture planes where they are now."""
    plt = figures.pyplot()
    from matplotlib.colors import Normalize, TwoSlopeNorm
    cols, first = sorted_by_id(frames[-1]), sorted_by_id(frames[0])
    x = np.column_stack([cols["x"], cols["y"], cols["z"]])
    radius = cols["radius"] if "radius" in cols else 0.5 * cols["diameter"]
    t_ms = r["snapshot_time"] * 1e3
    fig, axes = plt.subplots(1, 2, figsize=(7.5, 7.0), layout="constrained")
    _cut_panel(axes[0], fig, x, radius, cols[r["damage_column"]], "viridis", Normalize(0, 1),
               figures.DAMAGE_LABEL, f"damage at t = {t_ms:.3g} ms")
    vz = cols["vz"]
    span = max(float(np.max(np.abs(vz))), 1e-9)
    _cut_panel(axes[1], fig, x, radius, vz, "coolwarm", TwoSlopeNorm(0.0, -span, span),
               "axial velocity vz (m/s)", f"axial velocity at t = {t_ms:.3g} ms")
    figures.share_limits(axes)
    for p, z in zip(r["planes"], plane_positions(r, first, cols)):
        for k, ax in enumerate(axes):
            _plane_line(ax, 1e3 * z, f"Z_c = {1e3 * p['Z_c']:.0f} mm" if k == 1 else None)
    fig.suptitle(f"axial cut y = {1e3 * np.mean(x[:, 1]):.2g} mm: {_run_title(name, r)}\n"
                 f"(dashed: rupture planes; current positions)", fontsize=9)
    return fig


def profile_figure(name, frames, r):
    """Mean damage and axial velocity of the slices against their initial z, the planes."""
    plt = figures.pyplot()
    cols, first = sorted_by_id(frames[-1]), sorted_by_id(frames[0])
    t_ms = r["snapshot_time"] * 1e3
    prof = r["profile"]
    fig, ax = plt.subplots(figsize=(6.4, 4.6), layout="constrained")
    mm = 1e3 * prof["centre"]
    ax.plot(mm, prof["mean_damage"], "o-", ms=3, label="mean damage of the slice")
    ax.axhline(r["damage_threshold"], color="0.5", lw=0.8, ls="--",
               label=f"threshold {r['damage_threshold']}")
    ax.set_xlabel("initial z (mm; impacted face at 0, free face at "
                  f"{1e3 * r['length']:.0f})")
    ax.set_ylabel(figures.DAMAGE_LABEL)
    ax.set_ylim(0, 1.02)
    right = ax.twinx()
    edges = r["edges"]
    index = np.clip(np.searchsorted(edges, first["z"], side="right") - 1, 0, len(edges) - 2)
    w = spall.weights(first)
    mass = np.bincount(index, weights=w, minlength=len(edges) - 1)
    mom = np.bincount(index, weights=w * cols["vz"], minlength=len(edges) - 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        right.plot(mm, mom / mass, "s-", ms=2.5, color="C3", lw=0.8,
                   label="mean axial velocity")
    right.set_ylabel("axial velocity (m/s)", color="C3")
    for p in r["planes"]:
        ax.axvline(1e3 * p["z"], color="k", lw=0.8, ls=":")
        ax.annotate(f"Z_c = {1e3 * p['Z_c']:.0f} mm", (1e3 * p["z"], 1.0),
                    xycoords=("data", "axes fraction"), xytext=(0, 2),
                    textcoords="offset points", fontsize=7, ha="center", va="bottom")
    ax.set_title(f"damage and velocity along the axis at t = {t_ms:.3g} ms: "
                 f"{_run_title(name, r)}", fontsize=9, pad=14)
    lines = ax.get_legend_handles_labels()
    lines2 = right.get_legend_handles_labels()
    # below the axis label, off the data
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], fontsize=7, loc="upper center",
              bbox_to_anchor=(0.5, -0.13), ncol=3, frameon=False)
    return fig


def active_until(r, fraction=None):
    """The end of an active window (s after impact), not past the end of the run: with a
    fraction, of the broken links: 1.5 times the later of the last rupture and the time by
    which they reached `fraction` of their final count; without, of the stress waves: 1.5
    times the later of the last rupture and 300 us."""
    t, broken = np.asarray(r["link_time"], float), np.asarray(r["link_broken"], float)
    ends = [p["t_rupture"] for p in r["planes"] if p["t_rupture"] is not None]
    if fraction is None:
        ends.append(300e-6)
    elif t.size and broken[-1] > 0:
        ends.append(float(t[np.argmax(broken >= fraction * broken[-1])]))
    else:
        ends.append(float(t[-1]) if t.size else 300e-6)
    last = max([float(t[-1]) if t.size else 0.0, float(np.max(r["chunk_times"]))])
    return min(1.5 * max(ends), last)


def references(r):
    """(sigma_td of the experiment, the paper's V_e values) for the run's test and model:
    Table 1 and Table 2 ('rate' unless the run is 'strong')."""
    s = r["settings"] or {}
    test = s.get("test")
    experiment = spall_reference.EXPERIMENTS.get(test)
    model = "strong" if s.get("model") == "strong" else "rate"
    simulation = spall_reference.SIMULATIONS.get((test, model))
    return (experiment["sigma_td"] if experiment else None,
            tuple(simulation["V_e"]) if simulation else (), model)


def _legend_outside(ax):
    """The legend below the panel's axis label, off the data."""
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2,
              frameon=False)


def history_figure(name, r):
    """Broken links (over the time they break), the stress of the slices and of the planes'
    slices (over the time the waves act), the relative velocity of the pieces (over the run),
    with the experiment's sigma_td and the paper's V_e."""
    plt = figures.pyplot()
    from matplotlib.colors import TwoSlopeNorm
    sigma_td, paper_V_e, model = references(r)
    test = (r["settings"] or {}).get("test", "?")
    links_end_us = 1e6 * active_until(r, fraction=0.95)
    t_end_us = 1e6 * active_until(r)
    fig, axes = plt.subplots(2, 2, figsize=(10, 8.0), layout="constrained")
    ax = axes[0, 0]
    ax.plot(1e6 * r["link_time"], r["link_broken"], lw=1.0)
    ax.set_xlim(0, links_end_us)
    ax.set_xlabel("time after impact (µs)")
    ax.set_ylabel("broken links")
    ax.set_title(f"broken links of {r['links_created']} created", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax = axes[0, 1]
    edges = r["edges"]
    t_us = 1e6 * r["chunk_times"]
    shown = t_us <= t_end_us
    sig = 1e-6 * r["sigma"][shown]
    lim = max(float(np.nanmax(np.abs(sig))), 1e-9)
    image = ax.imshow(sig, aspect="auto", origin="lower", cmap="coolwarm",
                      norm=TwoSlopeNorm(0.0, -lim, lim),
                      extent=(1e3 * edges[0], 1e3 * edges[-1], t_us[shown][0], t_us[shown][-1]))
    fig.colorbar(image, ax=ax, label="homogenized axial stress (MPa, tension > 0)")
    for p in r["planes"]:
        ax.axvline(1e3 * p["z"], color="k", lw=0.6, ls=":")
    ax.set_xlabel("initial z (mm)")
    ax.set_ylabel("time after impact (µs)")
    ax.set_title("homogenized axial stress of the slices", fontsize=9)
    ax = axes[1, 0]
    for j, p in enumerate(r["planes"]):
        ax.plot(t_us, 1e-6 * r["sigma"][:, p["index"]], lw=1.0,
                label=f"plane {j + 1} ($Z_\\mathrm{{c}}$ = {1e3 * p['Z_c']:.0f} mm)")
        if p["t_rupture"] is not None:
            ax.axvline(1e6 * p["t_rupture"], color=f"C{j}", lw=0.6, ls=":")
        if p["sigma_hom"] is not None:
            ax.plot(1e6 * p["t_sigma_hom"], 1e-6 * p["sigma_hom"], "o", color=f"C{j}", ms=4)
    if sigma_td is not None:
        ax.axhline(1e-6 * sigma_td, color="k", lw=0.8, ls="--", gid="reference sigma_td",
                   label=f"experiment {test}: $\\sigma_\\mathrm{{td}}$ = {1e-6 * sigma_td:.1f} MPa")
    ax.set_xlim(0, t_end_us)
    ax.set_xlabel("time after impact (µs)")
    ax.set_ylabel("homogenized axial stress (MPa)")
    ax.set_title("stress of the planes' slices (dot: before rupture)", fontsize=9)
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        _legend_outside(ax)
    ax = axes[1, 1]
    for j, p in enumerate(r["planes"]):
        ts = np.array(p["V_e_series"])
        ax.plot(1e3 * ts[:, 0], ts[:, 1], "o-", ms=2.5, lw=0.8,
                label=f"plane {j + 1}: $V_\\mathrm{{e}}$ = {p['V_e']:.2f} m/s")
    for k, v in enumerate(paper_V_e):
        ax.axhline(v, color="k", lw=0.8, ls=("--", "-.")[k % 2], gid="reference V_e",
                   label=f"paper, {test} {model}: $V_\\mathrm{{e}}$ = {v:.1f} m/s")
    ax.set_xlabel("time after impact (ms)")
    ax.set_ylabel("relative velocity of the pieces (m/s)")
    ax.set_title("fragments: free side minus impacted side", fontsize=9)
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        _legend_outside(ax)
    fig.suptitle(f"spalling run {_run_title(name, r)}", fontsize=10)
    return fig


def draw(name, frames, chunk, r, outdir):
    """The three figures of a run; returns their paths."""
    return [figures.save(map_figure(name, frames, r), outdir / f"{name}-spall-map.png"),
            figures.save(profile_figure(name, frames, r), outdir / f"{name}-spall-profile.png"),
            figures.save(history_figure(name, r), outdir / f"{name}-spall-history.png")]
