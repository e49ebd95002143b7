"""Broken links versus time from a thermo log, as a PNG.

As Fig. 12, 13 of the paper, from the columns of compute pair concrete (c_ID[1] created,
[2] intact, [3] broken, [4] softening).

The time axis is the Time column when the log has one (thermo keyword time), else Step times
--timestep, else the steps of each run times that run's own time step (the log's `timestep`
commands), else steps. With --initial the broken fraction is printed and drawn too; the
created links may be in another run's thermo block than the broken ones (a set-up `run 0`):
each column is read from the block that has it, and the output names the blocks.

    cdem links log.lammps -o links.png
    cdem links log.lammps --broken c_links[3] --initial c_links[1] --timestep 5e-8
"""

from .. import figures
from ..cli import add_command
from ..curves import TIME_UNITS, link_history
from ..lammpsio import read_series


def register(subparsers):
    p = add_command(subparsers, "links", __doc__)
    p.add_argument("log", help="LAMMPS log file (or fix ave/time file)")
    p.add_argument("--broken", default="c_links[3]", help="column of the broken links")
    p.add_argument("--initial", help="column of the created links, e.g. c_links[1] "
                                     "(default: no broken fraction)")
    p.add_argument("--softening", help="column of the softening links, e.g. c_links[4], drawn "
                                       "too (default: not drawn)")
    p.add_argument("--time", help="column of the time in s (default: Time if present, else "
                                  "Step)")
    p.add_argument("--timestep", type=float,
                   help="time step, s, to turn steps into time (default: plot steps)")
    p.add_argument("--time-unit", choices=list(TIME_UNITS), default="us",
                   help="unit of the time axis")
    p.add_argument("-o", "--output", default="links.png", help="image file")
    p.add_argument("--csv", help="also write the series to this CSV file")
    p.set_defaults(func=run)


def run(args):
    h = link_history(args.log, args.broken, args.time, args.timestep, args.initial)
    for name in [args.broken] + ([args.initial] if args.initial else []):
        print(f"{args.log}: {name} from {h['sources'][name]}")
    print(f"{args.log}: times from {h['time_source']}")
    soft = None
    if args.softening:
        soft = read_series(args.log, [args.softening])[args.softening]
        if len(soft) != len(h["broken"]):
            soft = None
            print(f"{args.log}: {args.softening} is not in every run with {args.broken}: "
                  f"not drawn")
    if h["time_unit"] == "s":
        t = h["time"] * TIME_UNITS[args.time_unit]
        tlabel = f"time ({args.time_unit.replace('us', 'µs')})"
    else:
        t = h["time"]
        tlabel = "step"
    final = f"{int(h['broken'][-1])} broken links at the end" if len(t) else "no rows"
    if "fraction" in h and len(t):
        final += f" ({100 * h['fraction'][-1]:.3g} % of the created links)"
    print(f"{args.log}: {final}")

    plt = figures.pyplot()
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.plot(t, h["broken"], "-", lw=1.2, label="broken")
    if soft is not None:
        ax.plot(t, soft, "--", lw=1.0, label="softening")
        ax.legend(fontsize=8)
    ax.set_xlabel(tlabel)
    ax.set_ylabel("links")
    scale = h["created"].max() if "created" in h and len(t) else 0
    if scale > 0:
        # the created links are constant once created: one scale for the fraction
        right = ax.secondary_yaxis("right", functions=(lambda n: n / scale,
                                                       lambda f: f * scale))
        right.set_ylabel(f"fraction of the {int(scale)} created links")
    ax.set_title(f"broken links: {figures.run_name(args.log)}", fontsize=10)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    figures.save(fig, args.output)
    print(f"wrote {args.output}")
    if args.csv:
        with open(args.csv, "w") as fh:
            unit = args.time_unit if h["time_unit"] == "s" else "step"
            extra = ",broken fraction" if "fraction" in h else ""
            fh.write(f"time ({unit}),broken links{extra}\n")
            for k in range(len(t)):
                tail = f",{h['fraction'][k]!r}" if "fraction" in h else ""
                fh.write(f"{t[k]!r},{h['broken'][k]!r}{tail}\n")
        print(f"wrote {args.csv}")
