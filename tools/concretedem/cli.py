"""cdem: the command line of concrete-dem's post-processing, one subcommand per tool.

    cdem curve log.lammps                      stress-strain curve (thermo log or fix ave/time)
    cdem profile atoms.dump                    damage per slice along an axis (CSV + PNG)
    cdem map atoms.dump                        damage on an axial cut and cross-sections (PNG)
    cdem links log.lammps                      broken links versus time (PNG)
    cdem vtk atoms.dump --links link_rows.dump ParaView series (.pvd of .vtu)
    cdem signals gauges.txt --bar-E ...        SHPB gauge records to face forces, platen tables
    cdem shpb ms2b_inertia ms5b_inertia        SHPB runs of in.shpb: curves, DIF, damage, table
    cdem spall BE16-rate --table results       spalling runs: rupture planes, Z_c, V_e, stress
    cdem dynamic --data ... --rates 1,10,100   homogeneous dynamic test: the assembly's DIF
    cdem triaxial --data ... --fractions 0,0.1 confined compression: the slope k
    cdem confinement --variants file,crush-60  the study of k over variants of a file
    cdem SUBCOMMAND --help                     every option, with its meaning and default

Also `python3 -m concretedem ...` with tools/ on PYTHONPATH.
"""

import argparse
import importlib

from .errors import EXIT_INPUT_ERROR, run_guarded

PROG = "cdem"

# The subcommands, in the order `cdem --help` lists them. Each is a module with
# register(subparsers): it adds its parser with add_command() below and sets func, a function
# of the parsed arguments that returns None or an exit status. The analysis itself lives in
# plain functions of the package (lammpsio, damage, vtu, ...), the modules only wire options to
# them. To add a subcommand, write concretedem/commands/NAME.py and add one line here.
SUBCOMMANDS = [
    "concretedem.commands.curve",
    "concretedem.commands.profile",
    "concretedem.commands.damage_map",
    "concretedem.commands.links",
    "concretedem.commands.vtk_export",
    "concretedem.shpb_signals",
    "concretedem.commands.shpb",
    "concretedem.commands.spall",
    "concretedem.commands.dynamic",
    "concretedem.commands.triaxial",
    "concretedem.commands.confinement",
]


class HelpFormatter(argparse.RawDescriptionHelpFormatter, argparse.ArgumentDefaultsHelpFormatter):
    """Descriptions as written; every option's default after its help (unless it is None:
    then the help says what happens)."""

    def _get_help_string(self, action):
        if action.default is None:
            return action.help
        return super()._get_help_string(action)


def add_command(subparsers, name, doc):
    """The parser of a subcommand: the first line of doc is its one-line summary in
    `cdem --help`, the whole doc its description."""
    return subparsers.add_parser(name, help=doc.strip().splitlines()[0], description=doc,
                                 formatter_class=HelpFormatter)


def build_parser():
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__, formatter_class=HelpFormatter)
    subparsers = parser.add_subparsers(title="subcommands", dest="command", metavar="SUBCOMMAND")
    for name in SUBCOMMANDS:
        importlib.import_module(name).register(subparsers)
    return parser


def main(argv=None):
    """Runs a subcommand; returns its exit status (2 for a bad command line or input file)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return EXIT_INPUT_ERROR
    return run_guarded(args.func, args, prog=f"{PROG} {args.command}")
