"""bench/scale on a tiny block: it runs, and what it prints is physics that must hold whatever
the speed. The same loading on one rank (on either core) and on two ranks breaks and softens
the same links, and the thrown fragment makes the box grow and, without fix balance, leaves
the rank beside the block with more atoms than the one beside the slab. No timing is asserted."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from lmprun import LMP

ROOT = Path(__file__).resolve().parents[2]
SCALE = ROOT / "bench" / "scale"


def table_rows(text, first_cell):
    rows = []
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("|") and cells[0] == first_cell:
            rows.append(cells)
    return rows


@pytest.fixture(scope="module")
def scale_output(tmp_path_factory):
    work = tmp_path_factory.mktemp("scale")
    cmd = [sys.executable, str(SCALE), "--lmp", LMP, "--side", "0.02", "--steps", "60",
           "--fragment-side", "0.02", "--fragment-steps", "400", "--workdir", str(work)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600,
                          env=dict(os.environ, OMP_NUM_THREADS="1"))
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return proc.stdout, work


def test_scale_same_links_broken_on_one_and_two_ranks(scale_output):
    text, _ = scale_output
    for load in ("tension", "compression"):
        rows = table_rows(text, load)
        assert [r[1] for r in rows] == ["1 rank, core 0", "1 rank, core 1", "2 ranks"]
        broken = {r[9] for r in rows}
        softening = {r[10] for r in rows}
        assert len(broken) == 1 and len(softening) == 1, rows
    # tension at 50 1/s over 60 steps softens links; the counts are read from the thermo rows
    tension = table_rows(text, "tension")[0]
    assert int(tension[10].replace(",", "")) > 0


def test_scale_block_counts_match_the_data_file(scale_output):
    text, work = scale_output
    m = re.search(r"block of ([\d,]+) elements, ([\d,]+) links", text)
    assert m, text
    data = work / "block-0.02.data"
    atoms = int(re.search(r"^(\d+) atoms$", data.read_text(), re.M).group(1))
    assert int(m.group(1).replace(",", "")) == atoms
    # gamma 1.5 on a create_packing assembly links each element to several neighbours
    assert 3.0 < int(m.group(2).replace(",", "")) / atoms < 10.0


def test_scale_fragment_unbalances_ranks_and_balance_evens_them(scale_output):
    text, _ = scale_output
    none = table_rows(text, "none")
    rcb = table_rows(text, "rcb every 100 steps")
    assert len(none) == 1 and len(rcb) == 1
    growth = float(none[0][6].split()[0])
    assert growth > 1.1    # the slab flew off: the box grew along x
    assert float(none[0][4]) > float(rcb[0][4])
    assert float(rcb[0][4]) < 1.1


def test_scale_rejects_an_unknown_loading(tmp_path):
    proc = subprocess.run([sys.executable, str(SCALE), "--lmp", LMP, "--loads", "shear",
                           "--no-fragment", "--workdir", str(tmp_path)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode != 0
    assert "shear" in proc.stderr
