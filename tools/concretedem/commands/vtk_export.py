"""VTK export for ParaView: a .pvd series of .vtu point clouds (and links).

One .vtu per snapshot of a per-atom dump, with point data id, type, radius, damage, velocity,
displacement (from the dump's compute displace/atom columns, else from the first snapshot)
and every other column; optionally the links of a dump local of compute link/local as a
second series of line cells, with the link attributes (state, d0, dist, n, fs, ...) as cell
data. The .vtu files are ASCII VTK XML, written without the vtk package.

    cdem vtk atoms.dump                       -> atoms.pvd, atoms/atoms_0000.vtu, ...
    cdem vtk atoms.dump --links link_rows.dump
                                              -> also atoms_links.pvd, atoms/atoms_links_0000.vtu

The series' times are in seconds: the time step is the run's own, read from the .info file of
the laboratory decks (PREFIX.info beside PREFIX.atoms.dump) or from the run's log (PREFIX.log,
or log.lammps beside the dump; the log file or the screen output): the time step of the run
whose steps hold the dump's (a set-up `run 0` with another time step before it does not
count), else of the last run with steps; the output says which. --timestep gives it for a
dump without either; without any, the times are step numbers.
"""

from pathlib import Path

from ..cli import add_command
from ..damage import damage_column
from ..errors import InputError
from ..lammpsio import read_dump, run_timestep
from ..vtu import (DEFAULT_LINK_ATTRIBUTES, atom_arrays, link_cells, link_columns, write_pvd,
                   write_vtu)


def register(subparsers):
    p = add_command(subparsers, "vtk", __doc__)
    p.add_argument("dump", help="per-atom dump (dump custom) with x y z")
    p.add_argument("--links", metavar="DUMP",
                   help="dump local of compute link/local with patom1 patom2 (default: no links)")
    p.add_argument("--link-attributes", nargs="+", default=list(DEFAULT_LINK_ATTRIBUTES),
                   metavar="NAME",
                   help="the compute link/local attributes of the links dump's columns, in order")
    p.add_argument("--damage", metavar="COLUMN",
                   help="damage column, exported as 'damage' (default: the one column named "
                        "like *damage* or *dmg*, if any)")
    p.add_argument("--timestep", type=float,
                   help="time step, s, for a dump whose run left no .info or log beside it "
                        "(default: the run's own, from its .info or log)")
    p.add_argument("-o", "--output",
                   help="the .pvd file; the .vtu files go in a folder of the same name "
                        "(default: the dump's name with .pvd)")
    p.set_defaults(func=run)


def export(dump, output, links=None, link_attributes=DEFAULT_LINK_ATTRIBUTES, damage=None,
           timestep=None):
    """Writes the series; returns the list of files written (the .pvd files first)."""
    frames = read_dump(dump)
    if not frames:
        raise InputError(f"{dump}: no snapshot in the dump")
    output = Path(output)
    folder = output.with_suffix("")
    folder.mkdir(parents=True, exist_ok=True)
    stem = folder.name
    first = frames[0]["columns"]
    name = None
    if damage is not None or any("damage" in c.lower() or "dmg" in c.lower() for c in first):
        name = damage_column(first, damage, dump)
    reference = None
    if "id" in first:
        points, _ = atom_arrays(first, where=dump)
        reference = {int(i): p for i, p in zip(first["id"], points)}
    link_frames = {}
    if links is not None:
        link_frames = {f["timestep"]: f for f in read_dump(links)}

    def time_of(step):
        return step * timestep if timestep is not None else step

    atoms_series, link_series, written = [], [], []
    for k, frame in enumerate(frames):
        where = f"{dump} (step {frame['timestep']})"
        points, data = atom_arrays(frame["columns"], name, reference, where)
        vtu = folder / f"{stem}_{k:04d}.vtu"
        write_vtu(vtu, points, data)
        atoms_series.append((time_of(frame["timestep"]), f"{stem}/{vtu.name}"))
        written.append(vtu)
        if links is None:
            continue
        lf = link_frames.get(frame["timestep"])
        if lf is None:
            print(f"{links}: no links at step {frame['timestep']}: none drawn")
            continue
        if "id" not in data:
            raise InputError(f"{dump}: an 'id' column is needed to draw links")
        rows = link_columns(lf["columns"], link_attributes, f"{links} (step {lf['timestep']})")
        lines, cell_data, skipped = link_cells(rows, data["id"])
        if skipped:
            print(f"{links}: step {lf['timestep']}: {skipped} links with an element missing "
                  f"from the dump: skipped")
        lvtu = folder / f"{stem}_links_{k:04d}.vtu"
        write_vtu(lvtu, points, {"id": data["id"]}, lines=lines, cell_data=cell_data)
        link_series.append((time_of(frame["timestep"]), f"{stem}/{lvtu.name}"))
        written.append(lvtu)
    pvds = [write_pvd(output, atoms_series)]
    if links is not None:
        pvds.append(write_pvd(output.with_name(f"{stem}_links.pvd"), link_series))
    return pvds + written


def run(args):
    output = args.output or Path(args.dump).with_suffix(".pvd").name
    if not str(output).endswith(".pvd"):
        raise InputError(f"the output must be a .pvd file, not {output}")
    timestep = args.timestep
    if timestep is None:
        timestep, source = run_timestep(args.dump)
        if timestep is not None:
            print(f"time step {timestep:g} s from {source}")
        elif source is not None:
            print(f"{source}: no time step in the log: times are step numbers (give "
                  f"--timestep for seconds)")
        else:
            print(f"{args.dump}: no .info or log of its run beside it: times are step numbers "
                  f"(give --timestep for seconds)")
    files = export(args.dump, output, args.links, args.link_attributes, args.damage, timestep)
    pvds = [f for f in files if str(f).endswith(".pvd")]
    print(f"wrote {' and '.join(map(str, pvds))} ({len(files) - len(pvds)} .vtu files in "
          f"{Path(output).with_suffix('')}/)")
