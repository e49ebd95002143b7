"""bench/run on a small block: the interactions it divides by are the FCC block's closed-form
counts, the goal is read on the median of the paired ratios, and --rotation runs concrete
with rotations and both styles with nve/sphere. No timing is asserted."""

import os
import re
import statistics
import subprocess
import sys
from pathlib import Path

import pytest

from lmprun import LMP

ROOT = Path(__file__).resolve().parents[2]
RUN = ROOT / "bench" / "run"
CELLS = 4


def bench(tmp_path, *extra):
    cmd = [sys.executable, str(RUN), "--lmp", LMP, "--cells", str(CELLS), "--steps", "40",
           "--repeat", "2", "--no-marginal", "--workdir", str(tmp_path), *extra]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600,
                          env=dict(os.environ, OMP_NUM_THREADS="1"))
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return proc.stdout


def row(text, name):
    line = next(l for l in text.splitlines() if l.startswith(name))
    return line[len(name):].split()


@pytest.mark.parametrize("extra", [(), ("--rotation",)], ids=["paper", "rotation"])
def test_bench_counts_and_goal(tmp_path, extra):
    out = bench(tmp_path, *extra)
    elements = 4 * CELLS**3
    assert row(out, "elements")[:2] == [str(elements)] * 2
    # FCC at a nearest-neighbour distance 0.995 d: links reach gamma (Ra + Rb) = 1.5 d, which
    # takes the 12 nearest and the 6 second neighbours (at 1.407 d, the third are at 1.723 d):
    # 9 links per element; only the 12 nearest touch: 6 contacts per element
    links, contacts, ratio = row(out, "interactions (links | contacts)")
    assert float(links) == 9 * elements
    assert float(contacts) == 6 * elements
    assert "WARNING" not in out
    paired = re.search(r"each repeat's pair of runs: ([\d.]+), ([\d.]+); median ([\d.]+)", out)
    assert paired, out
    a, b, med = map(float, paired.groups())
    assert med == pytest.approx(statistics.median([a, b]), abs=2e-3)
    goal = re.search(r"goal: interaction-steps/s ratio >= 2.0 \(median of 2 pairs\): ([\d.]+) "
                     r"\((met|not met)\)", out)
    assert goal, out
    assert float(goal[1]) == pytest.approx(med, abs=1e-3)
    assert (goal[2] == "met") == (med >= 2.0)
    logs = {s: (tmp_path / f"log.{s}.1").read_text() for s in ("concrete", "granular")}
    rotation = bool(extra)
    assert ("pair_style      concrete gamma 1.5 rotation yes" in logs["concrete"]) == rotation
    for text in logs.values():
        assert ("fix             integrate all nve/sphere" in text) == rotation
