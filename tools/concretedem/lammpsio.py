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
    runs = []
    header = None
    rows = []
    with open(path) as fh:
        for lineno, line in enumerate(fh, 1):
            words = line.split()
            if header is None:
                if words[:1] == ["Step"] or (len(words) > 1 and words[1:2] == ["Step"]):
                    header = words
                    rows = []
                continue
            if words[:1] == ["Loop"] or not words:
                runs.append(_columns(header, rows))
                header = None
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
        runs.append(_columns(header, rows))
    return runs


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


def read_series(path, names):
    """Columns `names` of a thermo log (over all runs that have them all, the first row of a
    run dropped when it repeats the last step of the previous one) or of a fix ave/time file,
    recognised by its '#' header. Returns a dict name -> numpy array."""
    if is_ave_time_file(path):
        table = read_ave_time(path)
        missing = [n for n in names if n not in table]
        if missing:
            raise ValueError(f"{path}: no column {', '.join(map(repr, missing))} in the fix "
                             f"ave/time file (columns: {' '.join(table)})")
        return {n: table[n] for n in names}
    runs = read_thermo(path)
    having = [r for r in runs if all(n in r for n in names)]
    if not having:
        seen = sorted({n for r in runs for n in r})
        raise ValueError(f"{path}: no thermo block has the column(s) "
                         f"{', '.join(map(repr, names))} (columns: {' '.join(seen) or 'none'})")
    parts = {n: [] for n in names}
    last_step = None
    for run in having:
        start = 0
        if "Step" in run and len(run["Step"]) and last_step is not None \
                and run["Step"][0] == last_step:
            start = 1
        for n in names:
            parts[n].append(run[n][start:])
        if "Step" in run and len(run["Step"]):
            last_step = run["Step"][-1]
    return {n: np.concatenate(parts[n]) for n in names}


def _numbers(words, path, lineno):
    try:
        return [float(w) for w in words]
    except ValueError:
        raise ValueError(f"{path}:{lineno}: not a number in {' '.join(words)!r}") from None


def _columns(header, rows):
    data = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return {name: data[:, k] for k, name in enumerate(header)}


def read_dump(path):
    """Frames of a LAMMPS text dump (dump custom or dump local).

    Returns a list of dicts with keys "timestep", "natoms" (number of rows), "box" (list of
    bound lines as float arrays) and "columns" (name -> numpy array).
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


def run_timestep(dump):
    """The time step (s) of the run that wrote a dump, and the file it comes from: the
    `timestep` line of the run's .info file (the laboratory decks write PREFIX.info beside
    PREFIX.atoms.dump, PREFIX.dump, ...), else the "Time step :" line that LAMMPS prints at the
    setup of each run in PREFIX.log or in log.lammps of the dump's folder. Returns (None, None)
    when no such file is found; ValueError when the log's runs used different time steps."""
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
            steps = {float(line.split(":", 1)[1]) for line in log.read_text().splitlines()
                     if line.strip().startswith("Time step") and ":" in line}
            if len(steps) > 1:
                raise ValueError(f"{log}: runs with different time steps "
                                 f"({', '.join(f'{s:g}' for s in sorted(steps))}): "
                                 f"give --timestep")
            if steps:
                return steps.pop(), log
    return None, None
