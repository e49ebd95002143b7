"""Readers for LAMMPS text output: thermo blocks of a log file and text dumps.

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
        step = int(need(i + 1, "a timestep").split()[0])
        i += 2
        count_item = need(i, "ITEM: NUMBER OF ...")
        if not count_item.startswith("ITEM: NUMBER OF"):
            raise ValueError(f"{path}:{i + 1}: expected 'ITEM: NUMBER OF ...'")
        count = int(need(i + 1, "a count").split()[0])
        i += 2
        box = []
        if need(i, "ITEM").startswith("ITEM: BOX BOUNDS"):
            for k in range(3):
                box.append(np.array(need(i + 1 + k, "box bounds").split(), dtype=float))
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
            rows.append([float(w) for w in words])
        i += count
        data = np.array(rows, dtype=float).reshape(count, len(names))
        frames.append({"timestep": step, "natoms": count, "box": box,
                       "columns": {name: data[:, m] for m, name in enumerate(names)}})
    return frames


def sorted_by_id(frame, id_column="id"):
    """The columns of a dump frame with rows ordered by atom ID."""
    order = np.argsort(frame["columns"][id_column])
    return {name: col[order] for name, col in frame["columns"].items()}
