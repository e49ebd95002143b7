"""Damage maps on an axial cut and on cross-sections, as a PNG.

As Fig. 8 and 11 of the paper: the elements on an axial cut (a plane containing the
specimen's axis) and on cross-sections (planes normal to it), drawn as circles of their true
size coloured by damage (compute damage/atom), in one PNG with a colour bar.

By default a cut shows the elements the plane cuts, each as its circle of intersection; with
--half-width W it shows every element whose centre lies within W of the plane, at full size.

    cdem map atoms.dump -o map.png
    cdem map atoms.dump --axis z --normal y --at 0.0 --sections 0.01 0.02 0.03
    cdem map atoms.dump --sections          (the axial cut only)
"""

import numpy as np

from .. import figures
from ..cli import add_command
from ..damage import AXES, axis_index, damage_column, on_cut, positions
from ..errors import InputError
from ._dump import add_snapshot_options, snapshot


def register(subparsers):
    p = add_command(subparsers, "map", __doc__)
    p.add_argument("dump", help="per-atom dump with x y z, radius and a damage column")
    add_snapshot_options(p)
    p.add_argument("--axis", choices=list(AXES), default="z", help="the specimen's axis")
    p.add_argument("--normal", choices=list(AXES),
                   help="normal of the axial cut (default: y for the axis z, z for x, x for y)")
    p.add_argument("--at", type=float,
                   help="position of the axial cut along its normal, m (default: the "
                        "elements' mean)")
    p.add_argument("--sections", nargs="*", type=float, metavar="POS",
                   help="positions of the cross-sections along the axis, m (default: at 1/4, "
                        "1/2, 3/4 of the extent; none when given without values)")
    p.add_argument("--half-width", type=float,
                   help="show the elements with centres within this distance of each plane, m "
                        "(default: the elements the plane cuts)")
    p.add_argument("-o", "--output", default="map.png", help="image file")
    p.set_defaults(func=run)


def cut(x, radius, damage, normal, at, plane, half_width=None):
    """In-plane coordinates (M, 2) on the axes `plane` (two axis indexes), radii and damage of
    the elements on a cut with normal axis `normal` (0, 1, 2) at position `at`."""
    mask, r = on_cut(x, radius, normal, at, half_width)
    return x[mask][:, plane], r, damage[mask], plane


def run(args):
    frames, frame = snapshot(args.dump, args.step)
    columns = frame["columns"]
    name = damage_column(columns, args.damage, args.dump)
    if "radius" in columns:
        radius = columns["radius"]
    elif "diameter" in columns:
        radius = 0.5 * columns["diameter"]
    else:
        raise InputError(f"{args.dump}: no radius (or diameter) column to draw the elements")
    x = positions(columns, args.dump)
    damage = columns[name]
    k = axis_index(args.axis)
    normal = axis_index(args.normal) if args.normal else (k + 2) % 3
    if normal == k:
        raise InputError("the normal of the axial cut must differ from the axis")
    at = float(np.mean(x[:, normal])) if args.at is None else args.at
    if args.sections is None:
        lo, hi = x[:, k].min(), x[:, k].max()
        sections = [lo + f * (hi - lo) for f in (0.25, 0.5, 0.75)]
    else:
        sections = args.sections

    # the axial cut with the axis upwards; the sections in the axes after it, cyclically
    axial_plane = [3 - k - normal, k]
    section_plane = [(k + 1) % 3, (k + 2) % 3]
    panels = [(f"axial cut {AXES[normal]} = {1e3 * at:.4g} mm",
               cut(x, radius, damage, normal, at, axial_plane, args.half_width))]
    panels += [(f"section {args.axis} = {1e3 * s:.4g} mm",
                cut(x, radius, damage, k, s, section_plane, args.half_width))
               for s in sections]
    print(f"{args.dump}: damage from the column {name}, step {frame['timestep']}")
    for title, (xy, r, d, _) in panels:
        if len(r):
            print(f"{title}: {len(r)} elements, mean damage {d.mean():.4g}")
        else:
            print(f"{title}: no element, not drawn")
    panels = [p for p in panels if len(p[1][1])]
    if not panels:
        raise InputError(f"{args.dump}: no element on any of the cuts")

    plt = figures.pyplot()
    from matplotlib.colors import Normalize
    ncols = len(panels)
    fig, axes = plt.subplots(1, ncols, figsize=(3.2 * ncols + 1.2, 4.4), squeeze=False,
                             layout="constrained")
    norm = Normalize(0.0, 1.0)
    collection = None
    for ax, (title, (xy, r, d, plane)) in zip(axes[0], panels):
        collection = figures.draw_elements(ax, 1e3 * xy, 1e3 * r, d, norm)
        ax.set_xlabel(f"{AXES[plane[0]]} (mm)")
        ax.set_ylabel(f"{AXES[plane[1]]} (mm)")
        ax.set_title(title, fontsize=9)
    # the cross-sections of one specimen: the same axes in each (the axial cut has its own)
    sections = [ax for ax, (title, _) in zip(axes[0], panels) if title.startswith("section")]
    if sections:
        figures.share_limits(sections)
    fig.colorbar(collection, ax=list(axes[0]), label=figures.DAMAGE_LABEL, shrink=0.85)
    fig.suptitle(f"damage: {figures.run_name(args.dump)}, step {frame['timestep']}",
                 fontsize=10)
    figures.save(fig, args.output)
    print(f"wrote {args.output}")
