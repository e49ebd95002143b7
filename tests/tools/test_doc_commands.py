"""Every command line shown in the user documents parses: `tools/cdem ...` and the Python tools
(tools/*.py, the examples' scripts) get exactly the options shown (parsed by their own
argparse parsers, stopped right after parsing); an `lmp -in DECK -var ...` finds its deck from
the folder the document runs it in, and every -var it sets is a variable the deck uses (LAMMPS
ignores an unknown one without a word); a specimen deck writes its data file into
examples/specimens, where the laboratories read it. Commands that only build or run the whole
package (scripts/demo, cmake, ...) are listed with the reason they are not parsed here."""

import argparse
import contextlib
import io
import re
import runpy
import sys
from pathlib import Path

import pytest

from docblocks import ROOT, all_blocks, shell_commands

BLOCKS = all_blocks()

# blocks that are neither commands nor decks, and why
TEXT_BLOCKS = {
    ("doc/fix_platen.md", "input bar:   v_in  = (2 sigma_i A_b - F_in) / Z"):
        "formulas of the bar coupling",
    ("doc/shpb_signals.md", "F_in  = A_b E_b (eps_i + eps_r)        V_in  = c_b (eps_i - eps_r)"):
        "formulas of the face forces and velocities",
    ("examples/python/README.md", "T (MPa)   peak stress (MPa)   peak / T   broken links"):
        "output of sweep.py (its numbers are checked by tests/lammps/test_python.py)",
    ("doc/fix_platen.md", "k_n = 2 Kn = E pi R (alpha + r) / (beta + chi r),      k_t = r k_n"):
        "formula of the face's stiffness (tests/unit/test_wall_contact.cpp checks it)",
    ("doc/create_packing.md", "f(rho) = 1                                        rho <= R1"):
        "the law of the size grading (tests/unit/test_packing.cpp checks it)",
    ("doc/shpb_signals.md", "shpb signals: warning: the record ends at T_END s, within the "
     "dispersion window of the"):
        "the text of a warning (tests/tools/test_shpb_signals.py checks it)",
    ("doc/compression.md", "mkdir -p study/cpm && cd study/cpm"):
        "YADE's runs of the peer row: minutes of a core each, with Debian's yade",
    ("doc/confinement.md", "mkdir -p cpm/p-0 cpm/p-0.1"):
        "YADE's runs of the peer row: tens of minutes of a core each, with Debian's yade",
}
PYTHON_BLOCKS = {
    ("doc/tools.md", '"""One-line summary shown by `cdem --help`.'):
        "a template of a subcommand module (NAME, ...)",
    ("doc/shpb_signals.md", "from concretedem import dispersion, shpb"):
        "run by test_docs_python_fragment_of_shpb_signals below",
}

# placeholders of synopsis blocks -> the values the test parses with (None: the word is left
# out, e.g. '[options]')
PLACEHOLDERS = {
    ("doc/calibration.md", "tools/cdem calibrate --rate --data SPECIMEN.data --length L --radius R \\"): {
        "SPECIMEN.data": "examples/specimens/compression.data", "L": "0.036", "R": "0.018",
        "potentials/NAME.concrete": "potentials/mine.concrete"},
    ("doc/calibration.md", "tools/cdem calibrate --data SPECIMEN.data --length L --radius R \\"): {
        "SPECIMEN.data": "examples/specimens/compression.data", "L": "0.036", "R": "0.018",
        "NAME": "mine", "potentials/NAME.concrete": "potentials/mine.concrete",
        "TALL.data": "tall.data", "2L": "0.072"},
    ("doc/shpb_signals.md", "tools/cdem signals RECORD --bar-E PA --bar-rho KG_M3 --bar-nu NU --bar-diameter M \\"): {
        "RECORD": "gauges.txt", "PA": "200e9", "KG_M3": "7850", "NU": "0.29", "M": "0.04",
        "options": None},
    ("doc/tools.md", "tools/cdem --help                      # the subcommands"): {
        "SUBCOMMAND": "curve"},
}

# programs shown but not parsed here, and why
NOT_PARSED = {
    "scripts/demo": "builds the package and runs the examples (run by CI)",
    "scripts/test": "builds the package and runs this test suite",
    "scripts/get-lammps": "downloads the LAMMPS source (run by scripts/build)",
    "cmake": "the build itself",
    "ctest": "runs this test suite",
    "python3 -c": "imports LAMMPS's Python module: tests/lammps/test_python.py does",
}

MPIRUN_OPTIONS_WITH_VALUE = {"-np", "-n", "--map-by", "--bind-to"}


@pytest.mark.parametrize("block", [b for b in BLOCKS if b.kind in ("text", "python")],
                         ids=lambda b: b.where)
def test_every_block_that_is_not_run_is_listed_with_its_reason(block):
    listed = TEXT_BLOCKS if block.kind == "text" else PYTHON_BLOCKS
    assert block.key in listed, (
        f"{block.where}: a {block.kind} block the doc tests do not know; run it or list it "
        f"with its reason in {Path(__file__).name}: {block.key!r}")


def test_the_lists_name_only_blocks_that_exist():
    keys = {b.key for b in BLOCKS}
    for listed in (TEXT_BLOCKS, PYTHON_BLOCKS, PLACEHOLDERS):
        stale = [k for k in listed if k not in keys]
        assert not stale, f"listed blocks that the documents no longer have: {stale}"


class _Parsed(Exception):
    def __init__(self, namespace):
        super().__init__("parsed")
        self.namespace = namespace


@contextlib.contextmanager
def _stop_after_parsing():
    """argparse.ArgumentParser.parse_args parses, then raises _Parsed instead of returning:
    the tool stops before it reads a file. A cdem subcommand that parses its own command line
    (cli.add_tool: tool_main in the namespace) goes on to its own parser, which then stops."""
    original = argparse.ArgumentParser.parse_args

    def parse_args(self, args=None, namespace=None):
        parsed = original(self, args, namespace)
        if getattr(parsed, "tool_main", None) is not None:
            return parsed
        raise _Parsed(parsed)

    argparse.ArgumentParser.parse_args = parse_args
    try:
        yield
    finally:
        argparse.ArgumentParser.parse_args = original


def parse_python_tool(script, argv):
    """Runs the script as __main__ with argv up to the end of its option parsing; returns None
    when the options parse (or --help was asked), else argparse's message."""
    err = io.StringIO()
    saved_argv, saved_path = sys.argv, list(sys.path)
    sys.argv = [str(script), *argv]
    sys.path.insert(0, str(script.parent))
    try:
        with _stop_after_parsing(), contextlib.redirect_stderr(err), \
                contextlib.redirect_stdout(io.StringIO()):
            runpy.run_path(str(script), run_name="__main__")
    except _Parsed:
        return None
    except SystemExit as e:
        return None if e.code in (0, None) else _last_line(err.getvalue())
    finally:
        sys.argv, sys.path[:] = saved_argv, saved_path
    return f"{script.name} ran to its end without parsing options"


def parse_cdem(argv):
    from concretedem.cli import main
    err = io.StringIO()
    try:
        with _stop_after_parsing(), contextlib.redirect_stderr(err), \
                contextlib.redirect_stdout(io.StringIO()):
            main(argv)
    except _Parsed:
        return None
    except SystemExit as e:
        return None if e.code in (0, None) else _last_line(err.getvalue())
    return None


def _last_line(text):
    """argparse's message without its usage lines."""
    lines = text.strip().splitlines()
    return lines[-1] if lines else "exit 2"


def deck_variables(deck_text):
    """The names a deck uses as variables: ${name}, $name, v_name, variable name ..."""
    names = set(re.findall(r"\$\{(\w+)\}", deck_text))
    names |= set(re.findall(r"\$([A-Za-z])\b", deck_text))
    names |= set(re.findall(r"\bv_(\w+)", deck_text))
    names |= set(re.findall(r"^\s*variable\s+(\w+)", deck_text, re.M))
    return names


def check_lmp(argv, cwd):
    """Problems of `lmp ARGS` run in cwd (relative to the repository)."""
    problems, deck, variables, k = [], None, {}, 0
    while k < len(argv):
        flag = argv[k]
        if flag in ("-in", "-i"):
            deck = argv[k + 1]
            k += 2
        elif flag in ("-var", "-v"):
            values = []
            k += 2
            while k < len(argv) and not argv[k].startswith("-"):
                values.append(argv[k])
                k += 1
            variables[argv[k - len(values) - 1]] = values
        elif flag in ("-log", "-l", "-screen", "-sc", "-echo", "-e", "-suffix", "-sf"):
            k += 2
        elif flag in ("-nocite", "-nc"):
            k += 1
        else:
            return [f"unknown lmp option {flag}"]
    if deck is None:
        return ["no -in DECK"]
    path = ROOT / cwd / deck
    if path.is_file():
        text = path.read_text()
    else:
        # a deck the documents show as a fragment to save under its name ('# in.NAME: ...')
        text = next((b.text for b in BLOCKS
                     if b.kind == "lammps" and b.first_line.startswith(f"# {deck}:")), None)
        if text is None:
            return [f"no deck {deck} in {cwd}, and no fragment of the documents named {deck}"]
    used = deck_variables(text)
    for name in variables:
        if name not in used:
            problems.append(f"-var {name}: {deck} has no variable {name} (LAMMPS ignores it)")
    if path.is_file() and path.resolve().parent == ROOT / "examples" / "specimens":
        default = re.search(r"^\s*variable\s+out\s+index\s+(\S+)", text, re.M)
        out = variables.get("out", [default.group(1) if default else None])[0]
        written = (ROOT / cwd / out).resolve()
        if written.parent != ROOT / "examples" / "specimens":
            problems.append(f"{deck} run in {cwd} writes {written.relative_to(ROOT)}, not into "
                            f"examples/specimens where the decks read it")
    return problems


def check_command(command):
    """What is wrong with one command line, or None (it parses, or NOT_PARSED lists it)."""
    words = list(command.words)
    while words and re.fullmatch(r"[A-Z_]+=\S*", words[0]):
        words.pop(0)
    if words[0] == "mpirun":
        k = 1
        while k < len(words) and words[k].startswith("-"):
            k += 2 if words[k] in MPIRUN_OPTIONS_WITH_VALUE else 1
        words = words[k:]
    program, argv = words[0], words[1:]
    if program in NOT_PARSED:
        return None
    path = (ROOT / command.cwd / program).resolve()
    if Path(program).name == "python3":
        if argv[:2] == ["-m", "concretedem"]:
            return parse_cdem(argv[2:])
        if argv[:1] == ["-c"] and "python3 -c" in NOT_PARSED:
            return None
        return f"{program} {argv[:1]}: not a command the test knows"
    rel = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
    if str(rel) in NOT_PARSED:
        return None
    if rel == Path("tools/cdem"):
        return parse_cdem(argv)
    if rel == Path("build/lmp"):
        problems = check_lmp(argv, command.cwd)
        return "; ".join(problems) or None
    if path.suffix == ".py":
        if not path.is_file():
            return f"no script {program} in {command.cwd}"
        return parse_python_tool(path, argv)
    return f"{program} (in {command.cwd}): not a command the test knows"


SHELL_BLOCKS = [b for b in BLOCKS if b.kind == "shell"]


@pytest.mark.parametrize("block", SHELL_BLOCKS, ids=lambda b: b.where)
def test_every_command_shown_parses(block):
    commands = shell_commands(block, PLACEHOLDERS.get(block.key))
    assert commands, f"{block.where}: no command"
    problems = []
    for command in commands:
        problem = check_command(command)
        if problem:
            problems.append(f"{' '.join(command.words)}\n    -> {problem}")
    assert not problems, f"{block.where}:\n" + "\n".join(problems)


def test_a_wrong_option_is_caught():
    """The checks can fail: the option names that examples/compression/README.md had."""
    assert "unrecognized arguments" in parse_cdem(["curve", "a.txt", "--x", "v_strain"])
    assert parse_cdem(["curve", "a.txt", "--strain", "v_strain"]) is None
    assert parse_python_tool(ROOT / "tools" / "wave_speed.py", ["--no-such-option"])
    # a tool with a parser of its own (cdem calibrate), through cdem and through its alias
    assert "cdem calibrate --rate: error: the following arguments are required: --data" in \
        parse_cdem(["calibrate", "--rate", "--no-such-option"])
    assert "required: --spread" in parse_cdem(["calibrate", "--spread-of", "F", "--data", "d",
                                               "--length", "1"])
    assert parse_python_tool(ROOT / "tools" / "calibrate.py", ["--data", "d", "--length", "1"])


def test_a_specimen_written_beside_the_laboratory_is_caught():
    """examples/spalling/README.md once ran ../specimens/in.spalling from examples/spalling,
    which wrote spalling.data there while in.spall reads ../specimens/spalling.data."""
    problems = check_lmp(["-in", "../specimens/in.spalling", "-log", "none"],
                         Path("examples/spalling"))
    assert problems and "not into examples/specimens" in problems[0]
    assert not check_lmp(["-in", "in.spalling"], Path("examples/specimens"))
    assert "no variable nosuch" in check_lmp(["-in", "in.spalling", "-var", "nosuch", "1"],
                                             Path("examples/specimens"))[0]


def test_a_deck_shown_as_a_fragment_is_checked_against_the_fragment():
    """doc/howto.md shows decks to save under their names (in.packing, in.striker) and then
    runs them: their -var names are checked against the fragment's variables."""
    assert not check_lmp(["-in", "in.packing", "-var", "height", "0.08"], Path("."))
    assert "no variable nosuch" in check_lmp(["-in", "in.striker", "-var", "nosuch", "1"],
                                             Path("."))[0]
    assert "no fragment of the documents named in.nosuch" in check_lmp(["-in", "in.nosuch"],
                                                                       Path("."))[0]


def test_docs_python_fragment_of_shpb_signals(tmp_path, monkeypatch):
    """doc/shpb_signals.md's Python use runs on a record of the virtual bars' format."""
    import numpy as np
    block = next(b for b in BLOCKS if b.key == ("doc/shpb_signals.md",
                                                "from concretedem import dispersion, shpb"))
    t = np.arange(0.0, 1.2e-3, 1e-7)
    rise = np.clip((t - 2e-4) / 2e-5, 0.0, 1.0) * np.clip((6e-4 - t) / 2e-5, 0.0, 1.0)
    eps_i = 4e-4 * rise
    eps_t = 0.5 * eps_i
    eps_r = eps_i - eps_t
    rows = np.column_stack([np.arange(t.size), t, eps_i, eps_r, eps_t, eps_t])
    np.savetxt(tmp_path / "gauges.txt", rows, header="TimeStep time eps_i eps_r eps_t x")
    monkeypatch.chdir(tmp_path)
    namespace = {}
    exec(compile(block.text, block.where, "exec"), namespace)
    assert np.isfinite(np.nanmax(namespace["q"]["sigma_3"]))


@pytest.mark.parametrize("lab", ["shpb", "spalling", "perforation"])
def test_the_laboratories_make_results_run_commands_that_parse(lab):
    """examples/LAB/make_results --dry-run prints each command after the folder it runs in
    (relative to the script's): the in.shpb, in.spall and in.slab runs (the shots: -var vs)
    and the cdem calls parse as the documents' commands do; an unknown option stops the
    script with status 2."""
    import shlex
    import subprocess

    from docblocks import Command
    script = ROOT / "examples" / lab / "make_results"
    proc = subprocess.run([str(script), "--dry-run", "--nprocs", "2"], capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    runs = sum("in.shpb" in ln or "in.spall" in ln or "-var vs" in ln for ln in lines)
    assert runs == {"shpb": 15, "spalling": 8, "perforation": 9}[lab]
    problems = []
    for line in lines:
        folder, *words = shlex.split(line)
        if words[0] in ("cp", "mkdir"):
            continue
        cwd = (script.parent / folder).resolve().relative_to(ROOT)
        problem = check_command(Command(words, cwd, line))
        if problem:
            problems.append(f"{line}\n    -> {problem}")
    assert not problems, "\n".join(problems)
    bad = subprocess.run([str(script), "--nosuch"], capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "unknown option '--nosuch'" in bad.stderr
