"""Readers for LAMMPS text output: thermo blocks of a log file, fix ave/time files and text
dumps.

Only numpy is needed. The readers are strict: a malformed file raises ValueError that names
the file and the line, never returns partial numbers silently.
"""

import numpy as np


def read_thermo(path):
    """Thermo blocks of a LAMMPS log file.

    Returns a list of dicts, one per run, mapping each column name of the thermo header
    ("Step", "c_links[1]", ...) to a numpy array.
    """
    return [run["columns"] for run in read_log(path)]


# the time step LAMMPS uses when a deck gives none, by unit style (s)
DEFAULT_TIMESTEP = {"si": 1.0e-8, "cgs": 1.0e-8}


def read_log(path):
    """The runs of a LAMMPS log (log.lammps, a deck's own `log` file or the screen output), one
    dict per thermo block in order:

        "block"     its number in the log, from 1
        "columns"   the thermo columns, name -> numpy array (as read_thermo)
        "first", "last"  its first and last step (the Step column; None without one)
        "steps"     the steps it ran ("Loop time ... for N steps"; None if the run stopped
                    before that line)
        "timestep"  its time step: the last `timestep X` command echoed before it (the log
                    echoes `timestep ${dt}` with the variable substituted), or the "Time step :"
                    line of a screen log's run setup, or the unit style's default; None if
                    the log gives none

    A run 0 of a set-up is one of them, with "steps" 0.
    """
    runs = []
    header = None
    rows = []
    timestep, units = None, None

    def close():
        columns = _columns(header, rows)
        steps = columns.get("Step")
        has_steps = steps is not None and len(steps)
        dt = timestep if timestep is not None else DEFAULT_TIMESTEP.get(units)
        runs.append({"block": len(runs) + 1, "columns": columns,
                     "first": int(steps[0]) if has_steps else None,
                     "last": int(steps[-1]) if has_steps else None,
                     "steps": None, "timestep": dt})

    with open(path) as fh:
        for lineno, line in enumerate(fh, 1):
            words = line.split()
            if header is None:
                if words[:1] == ["Step"] or (len(words) > 1 and words[1:2] == ["Step"]):
                    header = words
                    rows = []
                elif len(words) == 2 and words[0] == "timestep":
                    timestep = _number_or(words[1], timestep)
                elif words[:2] == ["Time", "step"] and words[2:3] == [":"] and len(words) == 4:
                    timestep = _number_or(words[3], timestep)
                elif len(words) == 2 and words[0] == "units":
                    units = words[1]
                elif words[:3] == ["Loop", "time", "of"] and runs and runs[-1]["steps"] is None:
                    runs[-1]["steps"] = _loop_steps(words)
                continue
            if words[:1] == ["Loop"] or not words:
                close()
                header = None
                if words[:3] == ["Loop", "time", "of"]:
                    runs[-1]["steps"] = _loop_steps(words)
                continue
            try:
                values = [float(w) for w in words]
            except ValueError:
                # a warning or other message inside the block: skip it
                continue
            if len(values) != len(header):
                raise ValueError(f"{path}:{lineno}: {len(values)} values under "
                                 f"{len(header)} thermo columns")
            rows.append(values)
    if header is not None:
        close()
    return runs


def _number_or(text, default):
    try:
        return float(text)
    except ValueError:
        return default      # `timestep ${dt}` before its substitution


def _loop_steps(words):
    """N of 'Loop time of T on P procs for N steps with M atoms'."""
    try:
        return int(words[words.index("for") + 1])
    except (ValueError, IndexError):
        return None


def describe_block(run):
    """How a message names a thermo block of read_log: 'thermo block 2 (steps 0 to 4460)'."""
    if run["first"] is None:
        return f"thermo block {run['block']}"
    if run["first"] == run["last"]:
        return f"thermo block {run['block']} (step {run['first']})"
    return f"thermo block {run['block']} (steps {run['first']} to {run['last']})"


def read_ave_time(path):
    """The columns of a scalar-mode `fix ave/time ... file` output.

    The file starts with the header LAMMPS writes (title1 and title2 may replace it):
        # Time-averaged data for fix ID
        # TimeStep v_a v_b c_c[3] ...
    then one row per output step. Returns a dict mapping "TimeStep" and each value's name to a
    numpy array. All rows of the file are returned, also when the fix wrote through several
    runs. Vector-mode files ("# TimeStep Number-of-rows") are refused.
    """
    header = None
    rows = []
    with open(path) as fh:
        for lineno, line in enumerate(fh, 1):
            words = line.split()
            if not words:
                continue
            if words[0].startswith("#"):
                if rows:
                    raise ValueError(f"{path}:{lineno}: comment line after the data rows")
                names = line.lstrip("#").split()
                if names[:2] == ["TimeStep", "Number-of-rows"]:
                    raise ValueError(f"{path}:{lineno}: a vector-mode fix ave/time file; only "
                                     f"scalar mode (one row per output step) is read")
                if names[:1] == ["TimeStep"]:
                    header = names
                continue
            if header is None:
                raise ValueError(f"{path}:{lineno}: data before the '# TimeStep ...' header "
                                 f"line: not a fix ave/time file")
            if len(words) != len(header):
                raise ValueError(f"{path}:{lineno}: {len(words)} values under "
                                 f"{len(header)} columns")
            rows.append(_numbers(words, path, lineno))
    if header is None:
        raise ValueError(f"{path}: no '# TimeStep ...' header line: not a fix ave/time file")
    if len(set(header)) != len(header):
        raise ValueError(f"{path}: a column name appears twice in {' '.join(header)!r}")
    return _columns(header, rows)


def is_ave_time_file(path):
    """Whether the file starts like the output of fix ave/time (a '#' line first)."""
    with open(path) as fh:
        for line in fh:
            if line.strip():
                return line.lstrip().startswith("#")
    return False


def read_series(path, names, held=()):
    """Columns `names` (and `held`) of a thermo log or of a fix ave/time file, recognised by
    its '#' header. Returns a dict name -> numpy array (thermo_series without the sources)."""
    table = thermo_series(path, names, held)[0]
    return {n: table[n] for n in list(names) + list(held)}


def thermo_series(path, names, held=()):
    """(table, sources): the columns `names` of a thermo log over all thermo blocks that have
    them all (the first row of a block dropped when it repeats the last step of the previous
    one), or of a fix ave/time file; table maps each name to a numpy array, sources each name
    to where it was found ("thermo block 2 (steps 0 to 4460)", ...).

    held: columns of values that stay as they were once computed (the links created by a
    set-up `run 0`, whose thermo block is not the loaded run's): each row takes the value of
    the block's own column if it has one, else the last value at or before the row's step in
    an earlier block that has it. With a log, the table also holds "block", the number of the
    thermo block of each row (read_log).
    """
    names, held = list(names), [h for h in held if h not in names]
    if is_ave_time_file(path):
        table = read_ave_time(path)
        missing = [n for n in names + held if n not in table]
        if missing:
            raise ValueError(f"{path}: no column {', '.join(map(repr, missing))} in the fix "
                             f"ave/time file (columns: {' '.join(table)})")
        return ({n: table[n] for n in names + held},
                {n: "the fix ave/time file" for n in names + held})
    runs = read_log(path)
    having = [r for r in runs if all(n in r["columns"] for n in names)]
    if not having:
        raise ValueError(f"{path}: no thermo block has the column(s) "
                         f"{', '.join(map(repr, names))} together: {_where_columns(runs, names)}")
    parts = {n: [] for n in names + held + ["block"]}
    last_step = None
    for run in having:
        c = run["columns"]
        start = 0
        if "Step" in c and len(c["Step"]) and last_step is not None and c["Step"][0] == last_step:
            start = 1
        for n in names:
            parts[n].append(c[n][start:])
        parts["block"].append(np.full(len(c[names[0]]) - start, run["block"]))
        for h in held:
            parts[h].append(_held_values(path, runs, run, h)[start:])
        if "Step" in c and len(c["Step"]):
            last_step = c["Step"][-1]
    table = {n: np.concatenate(v) for n, v in parts.items()}
    sources = {n: _blocks_text([r for r in having]) for n in names}
    for h in held:
        sources[h] = _blocks_text([r for r in runs if h in r["columns"]
                                   and r["block"] <= having[-1]["block"]])
    return table, sources


def run_times(runs, blocks, steps):
    """Times (s) of thermo rows, given by their blocks and steps, in the runs of read_log: each
    run's steps times its own time step, counted on from the end of the run before (as
    LAMMPS's `time` keyword counts them). None when a run with steps has no time step."""
    start, elapsed = {}, 0.0
    for run in runs:
        start[run["block"]] = elapsed
        ran = run["steps"] if run["steps"] is not None else (
            run["last"] - run["first"] if run["first"] is not None else 0)
        if ran:
            if run["timestep"] is None:
                return None
            elapsed += ran * run["timestep"]
    by_block = {r["block"]: r for r in runs}
    out = np.empty(len(steps))
    for k, (b, step) in enumerate(zip(blocks, steps)):
        run = by_block[int(b)]
        out[k] = start[run["block"]] + (step - run["first"]) * (run["timestep"] or 0.0)
    return out


def _held_values(path, runs, run, name):
    """The held column `name` at each row of `run` (thermo_series)."""
    c = run["columns"]
    if name in c:
        return c[name]
    earlier = [r for r in runs if r["block"] < run["block"] and name in r["columns"]
               and len(r["columns"][name])]
    if not earlier:
        raise ValueError(f"{path}: {name!r} is in no thermo block up to {describe_block(run)} "
                         f"(its rows need it): {_where_columns(runs, [name])}")
    if "Step" not in c or not all("Step" in r["columns"] for r in earlier):
        return np.full(len(next(iter(c.values()), [])), earlier[-1]["columns"][name][-1])
    steps = np.concatenate([r["columns"]["Step"] for r in earlier])
    values = np.concatenate([r["columns"][name] for r in earlier])
    # the last value printed at or before each row's step (the earlier blocks in log order)
    out = np.empty(len(c["Step"]))
    for k, step in enumerate(c["Step"]):
        before = np.nonzero(steps <= step)[0]
        out[k] = values[before[-1]] if len(before) else values[0]
    return out


def _blocks_text(runs):
    return ", ".join(describe_block(r) for r in runs)


def _where_columns(runs, names):
    """Which thermo blocks have each of `names`, and every block's columns, for a message."""
    found = "; ".join(f"{n!r} in " + (_blocks_text([r for r in runs if n in r["columns"]])
                                       or "none")
                      for n in names)
    blocks = "; ".join(f"{describe_block(r)}: {' '.join(r['columns'])}" for r in runs)
    return f"{found} (columns: {blocks or 'none'})"


def _numbers(words, path, lineno):
    try:
        return [float(w) for w in words]
    except ValueError:
        raise ValueError(f"{path}:{lineno}: not a number in {' '.join(words)!r}") from None


def _columns(header, rows):
    data = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return {name: data[:, k] for k, name in enumerate(header)}


def read_dump(path, steps=None):
    """Frames of a LAMMPS text dump (dump custom or dump local).

    Returns a list of dicts with keys "timestep", "natoms" (number of rows), "box" (list of
    bound lines as float arrays) and "columns" (name -> numpy array); with steps (a collection
    of timesteps) only the frames at those timesteps, the others' rows skipped unread.
    """
    frames = []
    with open(path) as fh:
        lines = fh.readlines()
    i = 0
    n = len(lines)

    def need(k, what):
        if k >= n:
            raise ValueError(f"{path}:{k + 1}: unexpected end of file, expected {what}")
        return lines[k]

    while i < n:
        if not lines[i].strip():
            i += 1
            continue
        if not lines[i].startswith("ITEM: TIMESTEP"):
            raise ValueError(f"{path}:{i + 1}: expected 'ITEM: TIMESTEP', got {lines[i].strip()!r}")
        step = _integer(need(i + 1, "a timestep"), path, i + 2)
        i += 2
        count_item = need(i, "ITEM: NUMBER OF ...")
        if not count_item.startswith("ITEM: NUMBER OF"):
            raise ValueError(f"{path}:{i + 1}: expected 'ITEM: NUMBER OF ...'")
        count = _integer(need(i + 1, "a count"), path, i + 2)
        i += 2
        box = []
        if need(i, "ITEM").startswith("ITEM: BOX BOUNDS"):
            for k in range(3):
                words = need(i + 1 + k, "box bounds").split()
                box.append(np.array(_numbers(words, path, i + 2 + k), dtype=float))
            i += 4
        item = need(i, "ITEM: ATOMS or ITEM: ENTRIES")
        if not (item.startswith("ITEM: ATOMS") or item.startswith("ITEM: ENTRIES")):
            raise ValueError(f"{path}:{i + 1}: expected 'ITEM: ATOMS' or 'ITEM: ENTRIES'")
        names = item.split()[2:]
        i += 1
        if steps is not None and step not in steps:
            i += count
            continue
        rows = []
        for k in range(count):
            words = need(i + k, f"{count} data rows").split()
            if len(words) != len(names):
                raise ValueError(f"{path}:{i + k + 1}: {len(words)} values for {len(names)} columns")
            rows.append(_numbers(words, path, i + k + 1))
        i += count
        data = np.array(rows, dtype=float).reshape(count, len(names))
        frames.append({"timestep": step, "natoms": count, "box": box,
                       "columns": {name: data[:, m] for m, name in enumerate(names)}})
    return frames


def _integer(line, path, lineno):
    words = line.split()
    try:
        return int(words[0])
    except (ValueError, IndexError):
        raise ValueError(f"{path}:{lineno}: expected an integer, got {line.strip()!r}") from None


def sorted_by_id(frame, id_column="id"):
    """The columns of a dump frame with rows ordered by atom ID."""
    order = np.argsort(frame["columns"][id_column])
    return {name: col[order] for name, col in frame["columns"].items()}


def read_ave_chunk(path):
    """The blocks of a `fix ave/chunk ... file` output (one block per output step).

    The file starts with the three comment lines LAMMPS writes,
        # Chunk-averaged data for fix ID and group NAME
        # Timestep Number-of-chunks Total-count
        # Chunk Coord1 Ncount vz c_stress[3] ...
    then per output step a line 'timestep nchunks total' and nchunks rows. Returns a dict with
    "timestep" (array, one per block), "total" (the total counts) and "columns" (name -> array
    of shape (blocks, chunks)). Every block must have the same number of chunks (bins with a
    fixed `bound`).
    """
    names = None
    steps, totals, blocks = [], [], []
    nchunks = None
    with open(path) as fh:
        lines = fh.readlines()
    i, n = 0, len(lines)
    while i < n:
        words = lines[i].split()
        if not words:
            i += 1
            continue
        if words[0].startswith("#"):
            if blocks:
                raise ValueError(f"{path}:{i + 1}: comment line after the data blocks")
            text = lines[i].lstrip("#").split()
            if text[:1] == ["Chunk"] or text[:2] == ["Coord1", "Ncount"]:
                names = text
            i += 1
            continue
        if names is None:
            raise ValueError(f"{path}:{i + 1}: data before the '# Chunk ...' header line: not "
                             f"a fix ave/chunk file")
        if len(words) != 3:
            raise ValueError(f"{path}:{i + 1}: expected 'timestep chunks total-count', got "
                             f"{lines[i].strip()!r}")
        step, count, total = (int(v) for v in _numbers(words, path, i + 1))
        if nchunks is None:
            nchunks = count
        elif count != nchunks:
            raise ValueError(f"{path}:{i + 1}: {count} chunks in this block, {nchunks} in the "
                             f"first: only a fixed number of chunks is read")
        if i + 1 + count > n:
            raise ValueError(f"{path}:{n + 1}: unexpected end of file, expected {count} rows "
                             f"of the block at step {step}")
        rows = []
        for k in range(count):
            row = lines[i + 1 + k].split()
            if len(row) != len(names):
                raise ValueError(f"{path}:{i + 2 + k}: {len(row)} values under {len(names)} "
                                 f"columns")
            rows.append(_numbers(row, path, i + 2 + k))
        steps.append(step)
        totals.append(total)
        blocks.append(rows)
        i += 1 + count
    if names is None:
        raise ValueError(f"{path}: no '# Chunk ...' header line: not a fix ave/chunk file")
    data = np.array(blocks, dtype=float).reshape(len(blocks), nchunks or 0, len(names))
    return {"timestep": np.array(steps, dtype=int), "total": np.array(totals, dtype=int),
            "columns": {name: data[:, :, m] for m, name in enumerate(names)}}


def dump_timesteps(path):
    """The timesteps of a text dump's frames, without reading their rows."""
    steps = []
    with open(path) as fh:
        expect = False
        for lineno, line in enumerate(fh, 1):
            if expect:
                steps.append(_integer(line, path, lineno))
                expect = False
            elif line.startswith("ITEM: TIMESTEP"):
                expect = True
    return steps


def run_timestep(dump, steps=None):
    """(time step in s, where from) of the run that wrote a dump: the `timestep` line of the
    run's .info file (the laboratory decks write PREFIX.info beside PREFIX.atoms.dump,
    PREFIX.dump, ...), else the log of the run (PREFIX.log, or log.lammps in the dump's folder;
    a log file or the screen output): the time step of the run whose steps cover the dump's
    timesteps (steps: default those of the dump), or of the last run with steps, the source
    saying which. Returns (None, None) when no such file is found, (None, the log) when the log
    gives no time step; ValueError when the dump's steps span runs with different time
    steps."""
    from pathlib import Path
    dump = Path(dump)
    prefixes, name = [], dump.name
    while "." in name:
        name = name.rsplit(".", 1)[0]
        prefixes.append(dump.with_name(name))
    for prefix in prefixes:
        info = prefix.with_name(prefix.name + ".info")
        if info.is_file():
            for line in info.read_text().splitlines():
                words = line.split()
                if len(words) == 2 and words[0] == "timestep":
                    return float(words[1]), info
    logs = [p.with_name(p.name + ".log") for p in prefixes] + [dump.with_name("log.lammps")]
    for log in logs:
        if log.is_file():
            if steps is None:
                steps = dump_timesteps(dump)
            return log_timestep(log, steps)
    return None, None


def log_timestep(log, steps):
    """(time step in s, where from) of the run of a LAMMPS log that wrote the dump frames at
    `steps` (run_timestep); (None, log) if the log has no run with a time step."""
    runs = [r for r in read_log(log) if r["timestep"] is not None]
    moved = [r for r in runs if r["first"] is not None and r["last"] > r["first"]]
    if not moved:
        moved = runs
    if not moved:
        return None, log
    lo, hi = (min(steps), max(steps)) if len(steps) else (None, None)

    def name(r):
        return f"{log}, the run of {describe_block(r)}"

    over = [r for r in moved if lo is not None and r["first"] is not None
            and r["first"] <= hi and r["last"] >= lo]
    dts = sorted({r["timestep"] for r in over})
    if len(dts) > 1:
        spans = ", ".join(f"{describe_block(r)}: {r['timestep']:g} s" for r in over)
        raise ValueError(f"{log}: the dump's steps {lo} to {hi} span runs with different time "
                         f"steps ({spans}): give --timestep")
    if over:
        if len(over) == 1:
            return over[0]["timestep"], f"{name(over[0])}, which holds the dump's steps"
        return dts[0], (f"{log}, the runs of " + ", ".join(describe_block(r) for r in over)
                        + ", which hold the dump's steps")
    last = moved[-1]
    where = f"steps {lo} to {hi}" if lo is not None else "no steps"
    return last["timestep"], (f"{name(last)}, the last run with steps (no run of the log "
                              f"holds the dump's {where})")
