"""Damage profile along an axis, as a CSV table and a PNG.

The elements of a dump snapshot are sorted into equal slices by their centre; per slice: the
number of elements, their mean damage (compute damage/atom: broken / initial links) and the
fraction of them with damage >= --broken-at. Positions in the table and the output are in mm
(as in every subcommand's output); --range is in m, the dump's unit.

    cdem profile atoms.dump --axis z --slices 24 -o profile.png --csv profile.csv
    cdem profile atoms.dump --positions initial      (slices of the elements' first positions)
"""

import numpy as np

from .. import figures
from ..cli import add_command
from ..damage import axis_index, damage_column, positions, slice_edges, slice_profile
from ..errors import InputError
from ._dump import add_snapshot_options, snapshot


def register(subparsers):
    p = add_command(subparsers, "profile", __doc__)
    p.add_argument("dump", help="per-atom dump (dump custom) with x y z and a damage column")
    add_snapshot_options(p)
    p.add_argument("--axis", choices=list("xyz"), default="z", help="axis of the profile")
    p.add_argument("--slices", type=int, default=20, help="number of equal slices")
    p.add_argument("--range", nargs=2, type=float, metavar=("LO", "HI"),
                   help="extent of the slices along the axis, m (default: the elements' extent)")
    p.add_argument("--broken-at", type=float, default=0.5,
                   help="damage from which an element counts as broken")
    p.add_argument("--positions", choices=["current", "initial"], default="current",
                   help="slice by the positions of the snapshot or of the dump's first one "
                        "(matched by id)")
    p.add_argument("-o", "--output", default="profile.png", help="image file")
    p.add_argument("--csv", default="profile.csv", help="table of the slices")
    p.set_defaults(func=run)


def profile_of_snapshot(frames, frame, axis="z", nslices=20, bounds=None, broken_at=0.5,
                        damage=None, initial_positions=False, where="the dump"):
    """The slice profile (damage.slice_profile) of one frame of a dump."""
    columns = frame["columns"]
    name = damage_column(columns, damage, where)
    k = axis_index(axis)
    if initial_positions:
        first = frames[0]["columns"]
        if "id" not in columns or "id" not in first:
            raise InputError(f"{where}: --positions initial needs an id column")
        start = dict(zip(first["id"].astype(int), positions(first, where)[:, k]))
        try:
            coordinate = np.array([start[int(i)] for i in columns["id"]])
        except KeyError as missing:
            raise InputError(f"{where}: atom {missing} is not in the first snapshot") from None
    else:
        coordinate = positions(columns, where)[:, k]
    edges = slice_edges(coordinate, nslices, bounds)
    return slice_profile(coordinate, columns[name], edges, broken_at), name


def run(args):
    frames, frame = snapshot(args.dump, args.step)
    prof, name = profile_of_snapshot(frames, frame, args.axis, args.slices, args.range,
                                     args.broken_at, args.damage,
                                     args.positions == "initial", args.dump)
    with open(args.csv, "w") as fh:
        fh.write(f"# damage profile along {args.axis} of {args.dump}, step {frame['timestep']}, "
                 f"column {name}, broken at damage >= {args.broken_at}\n")
        fh.write("lo (mm),hi (mm),centre (mm),elements,mean damage,broken fraction\n")
        for row in zip(prof["lo"], prof["hi"], prof["centre"], prof["count"],
                       prof["mean_damage"], prof["broken_fraction"]):
            fh.write(f"{1e3 * row[0]:.4f},{1e3 * row[1]:.4f},{1e3 * row[2]:.4f},{int(row[3])},"
                     f"{row[4]:.6g},{row[5]:.6g}\n")
    print(f"wrote {args.csv}")
    peak = int(np.nanargmax(prof["mean_damage"])) if np.any(prof["count"]) else None
    if peak is not None:
        print(f"largest mean damage {prof['mean_damage'][peak]:.4g} in the slice "
              f"{args.axis} = {1e3 * prof['lo'][peak]:.4g} to {1e3 * prof['hi'][peak]:.4g} mm")

    plt = figures.pyplot()
    fig, ax = plt.subplots(figsize=(6, 4.2))
    mm = 1e3 * prof["centre"]
    ax.plot(mm, prof["mean_damage"], "o-", ms=3, label="mean damage")
    ax.plot(mm, prof["broken_fraction"], "s--", ms=3,
            label=f"fraction of elements with damage ≥ {args.broken_at:g}")
    where = "first" if args.positions == "initial" else "current"
    ax.set_xlabel(f"{args.axis} ({where} positions, mm)")
    ax.set_ylabel(f"{figures.DAMAGE_LABEL}, fraction")
    ax.set_ylim(0, 1.02)
    ax.set_title(f"damage along {args.axis}: {figures.run_name(args.dump)}, "
                 f"step {frame['timestep']}", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    figures.save(fig, args.output)
    print(f"wrote {args.output}")
