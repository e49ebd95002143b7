"""The code blocks of the user documents, sorted into what the doc tests do with them.

A block is a fenced code block of a Markdown file. Its kind:

- `syntax`: under a "Syntax" heading (a template with placeholders, not a deck);
- `lammps`: every command line starts with a LAMMPS command (run by
  tests/lammps/test_doc_fragments.py with a stub for the context it needs);
- `shell`: command lines (cd, tools/cdem, tools/*.py, lmp, mpirun, ...), parsed by
  tests/tools/test_doc_commands.py;
- `python`: a block marked ```python;
- `text`: anything else (formulas, keyword lists, printed output). Each text block is listed
  with the reason in the test that owns it, so that a new block is looked at once.
"""

import os
import re
import shlex
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def user_documents():
    """The documents whose blocks are tested: README.md, doc/*.md, the examples' READMEs and
    potentials/README.md."""
    return [ROOT / "README.md", *sorted((ROOT / "doc").glob("*.md")),
            ROOT / "examples" / "README.md", *sorted((ROOT / "examples").glob("*/README.md")),
            ROOT / "potentials" / "README.md"]


# first words of LAMMPS input lines that the documents use (a LAMMPS block has no other)
LAMMPS_COMMANDS = {
    "atom_modify", "atom_style", "boundary", "comm_modify", "compute", "create_atoms",
    "create_box", "create_packing", "dump", "dump_modify", "fix", "group", "include", "lattice",
    "log", "neigh_modify", "neighbor", "newton", "pair_coeff", "pair_style", "plugin", "print",
    "read_data", "read_restart", "region", "run", "set", "thermo", "thermo_modify",
    "thermo_style", "timestep", "units", "unfix", "uncompute", "undump", "variable", "velocity",
    "write_data", "write_restart", "if", "label", "jump", "next", "shell", "displace_atoms",
}

SHELL_START = re.compile(r"^(cd\b|\.\./|\./|tools/|build/|scripts/|examples/|mpirun\b|cmake\b|"
                         r"ctest\b|for\b|[A-Z_]+=|/usr/bin/)")


@dataclass
class Block:
    path: Path          # the document
    line: int           # line of the opening fence (1-based)
    heading: str        # the last heading above the block
    language: str       # the fence's info string ('' if none)
    text: str           # the block's content

    @property
    def where(self):
        return f"{self.path.relative_to(ROOT)}:{self.line}"

    @property
    def first_line(self):
        return next((s.strip() for s in self.text.splitlines() if s.strip()), "")

    @property
    def key(self):
        """(document, first line): how the tests name a block, stable when lines move."""
        return (str(self.path.relative_to(ROOT)), self.first_line)

    @property
    def kind(self):
        if self.heading.strip().lower() == "syntax":
            return "syntax"
        if self.language == "python":
            return "python"
        lines = command_lines(self.text)
        if not lines:
            return "text"
        if all(line.split()[0] in LAMMPS_COMMANDS for line in lines):
            return "lammps"
        if SHELL_START.match(lines[0]):
            return "shell"
        return "text"


def blocks(path):
    """The fenced code blocks of a Markdown file."""
    lines = Path(path).read_text().splitlines()
    heading, found, i = "", [], 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("```"):
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            found.append(Block(Path(path), i + 1, heading, line[3:].strip(),
                               "\n".join(lines[i + 1:j])))
            i = j + 1
            continue
        if line.startswith("#"):
            heading = line.lstrip("#").strip()
        elif i + 1 < len(lines) and re.fullmatch(r"(-{3,}|={3,})", lines[i + 1]) and line:
            heading = line.strip()
        i += 1
    return found


def all_blocks():
    return [b for doc in user_documents() for b in blocks(doc)]


def command_lines(text):
    """The lines of a block with continuations ('\\' in shells, '&' in LAMMPS) joined and
    comments and blank lines dropped."""
    joined, pending = [], ""
    for raw in text.splitlines():
        line = raw.rstrip()
        if line.endswith("\\") or (line.endswith("&") and not line.endswith("&&")):
            pending += line[:-1] + " "
            continue
        line = pending + line
        pending = ""
        stripped = strip_comment(line).strip()
        if stripped:
            joined.append(stripped)
    if pending.strip():
        joined.append(strip_comment(pending).strip())
    return joined


def strip_comment(line):
    """The line without a trailing '# ...' comment ('#' outside quotes, at a word's start)."""
    quote = None
    for k, ch in enumerate(line):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (k == 0 or line[k - 1].isspace()):
            return line[:k]
    return line


def paragraphs(text):
    """The parts of a block separated by blank lines, each as text."""
    parts, current = [], []
    for line in text.splitlines():
        if line.strip():
            current.append(line)
        elif current:
            parts.append("\n".join(current))
            current = []
    if current:
        parts.append("\n".join(current))
    return parts


@dataclass
class Command:
    """One simple command of a shell block: its words after expansion and the folder (relative
    to the repository) it runs in."""
    words: list
    cwd: Path
    source: str


def shell_commands(block, substitutions=None):
    """The commands of a shell block, in order, as a user would run them: `cd` changes the
    folder (it starts in the document's folder, or at the repository's top when the first
    command only makes sense there), `NAME=value` lines set variables, `$NAME` and
    `$((arithmetic))` are expanded, a `for v in a b c; do ... done` loop runs its body once with
    the first value, `&&` and `;` separate commands. substitutions maps a placeholder word of
    the document (e.g. `L`) to the value the test uses."""
    substitutions = substitutions or {}
    variables = {}
    lines = command_lines(block.text)
    cwd = _start_folder(block, lines)
    found = []
    for line in lines:
        loop = re.fullmatch(r"for (\w+) in (\S+).*;\s*do", line)
        if loop:
            variables[loop.group(1)] = loop.group(2)
            continue
        if line == "done":
            continue
        line = re.sub(r"\$\(\((.+?)\)\)",
                      lambda m: str(eval(_expand(m.group(1), variables, bare=True), {})), line)
        line = _expand(line, variables)
        words = shlex.split(line)
        for part in _split(words, ("&&", ";")):
            if not part:
                continue
            part = [substitutions.get(w, w) for w in _unbracket(part)]
            part = [w for w in part if w is not None]
            if len(part) == 1 and re.fullmatch(r"[A-Za-z_]\w*=.*", part[0]):
                name, value = part[0].split("=", 1)
                variables[name] = value
                continue
            if part[0] == "cd":
                cwd = (ROOT / cwd / part[1]).resolve().relative_to(ROOT)
                continue
            found.append(Command(part, cwd, line))
    return found


def _unbracket(words):
    """Optional parts of a synopsis, [--flag VALUE], taken as given."""
    out, inside = [], False
    for w in words:
        if w.startswith("["):
            w, inside = w[1:], True
        if inside and w.endswith("]"):
            w, inside = w[:-1], False
        out.append(w)
    return out


def _exists(relative):
    # build/ is where scripts/build puts lmp; it counts as there before the build
    normal = os.path.normpath(relative)
    return (ROOT / normal).exists() or normal.startswith("build" + os.sep)


def _start_folder(block, lines):
    here = block.path.parent.relative_to(ROOT)
    first = lines[0].split()
    target = first[1] if first[0] == "cd" else next(
        (w for w in first if not re.fullmatch(r"[A-Z_]+=\S*", w)), first[0])
    if _exists(here / target) or not _exists(Path(target)):
        return here
    return Path(".")


def _expand(text, variables, bare=False):
    text = re.sub(r"\$\{?(\w+)\}?", lambda m: variables.get(m.group(1), m.group(0)), text)
    if bare:
        text = re.sub(r"\b([A-Za-z_]\w*)\b", lambda m: variables.get(m.group(1), m.group(1)),
                      text)
    return text


def _split(words, separators):
    part = []
    for w in words:
        stripped = w.rstrip(";")
        if w in separators:
            yield part
            part = []
        elif w != stripped:
            part.append(stripped)
            yield part
            part = []
        else:
            part.append(w)
    yield part
