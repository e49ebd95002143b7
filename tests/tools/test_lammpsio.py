"""Tests of the Python tools on small files written here with known contents."""

import numpy as np
import pytest

from concretedem.lammpsio import read_dump, read_thermo, sorted_by_id
from concretedem.links import fabric_tensor, pairs_within_range

LOG = """LAMMPS (4 Feb 2025)
pair concrete: created 3 links (gamma = 1.5)
   Step          v_u           v_N
         0   0              0
         1   1e-9           0.0673
WARNING: something (src/x.cpp:1)
         2   2e-9           0.1346
Loop time of 0.1 on 1 procs for 2 steps with 2 atoms

   Step          v_u           v_N
         2   2e-9           0.1346
         3   3e-9           0.2019
Loop time of 0.1 on 1 procs for 1 steps with 2 atoms
"""

DUMP = """ITEM: TIMESTEP
10
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS ff ff ff
0 1
0 1
0 1
ITEM: ATOMS id radius x y z
3 0.5 2.0 0 0
1 0.5 0.0 0 0
2 0.5 1.0 0 0
"""


def test_read_thermo_splits_runs_and_skips_warnings(tmp_path):
    (tmp_path / "log").write_text(LOG)
    runs = read_thermo(tmp_path / "log")
    assert len(runs) == 2
    np.testing.assert_array_equal(runs[0]["Step"], [0, 1, 2])
    np.testing.assert_allclose(runs[1]["v_N"], [0.1346, 0.2019])


def test_read_thermo_rejects_short_rows(tmp_path):
    (tmp_path / "log").write_text(LOG.replace("0.0673", ""))
    with pytest.raises(ValueError, match=r"log:5: 2 values under 3"):
        read_thermo(tmp_path / "log")


def test_read_dump_and_sort(tmp_path):
    (tmp_path / "d").write_text(DUMP + DUMP.replace("10\n", "20\n", 1))
    frames = read_dump(tmp_path / "d")
    assert [f["timestep"] for f in frames] == [10, 20]
    atoms = sorted_by_id(frames[0])
    np.testing.assert_array_equal(atoms["x"], [0.0, 1.0, 2.0])


def test_read_dump_truncated_names_line(tmp_path):
    (tmp_path / "d").write_text(DUMP.rsplit("\n", 2)[0] + "\n")
    with pytest.raises(ValueError, match=r"d:\d+: unexpected end of file"):
        read_dump(tmp_path / "d")


def test_pairs_within_range_brute_force():
    # a chain 0 - 1 - 2 with unit spacing and radius 0.5: gamma 1.5 links neighbours only,
    # gamma 2 also links 0 and 2 (D = 2 = 2 (Ra + Rb))
    x = [[0, 0, 0], [1, 0, 0], [2, 0, 0]]
    r = [0.5, 0.5, 0.5]
    assert len(pairs_within_range(x, r, 1.5)) == 2
    assert len(pairs_within_range(x, r, 2.0)) == 3


def test_fabric_tensor_of_cubic_directions_is_isotropic():
    x = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    f = fabric_tensor(x, np.array([[0, 1], [0, 2], [0, 3]]))
    np.testing.assert_allclose(f, np.eye(3) / 3)


LOCAL = """ITEM: TIMESTEP
0
ITEM: NUMBER OF ENTRIES
2
ITEM: BOX BOUNDS ff ff ff
0 1
0 1
0 1
ITEM: ENTRIES c_ll[1] c_ll[2] c_ll[3]
1 2 0
1 3 2
ITEM: TIMESTEP
5
ITEM: NUMBER OF ENTRIES
0
ITEM: BOX BOUNDS ff ff ff
0 1
0 1
0 1
ITEM: ENTRIES c_ll[1] c_ll[2] c_ll[3]
"""


def test_read_dump_local_with_an_empty_frame(tmp_path):
    # what compute link/local writes through dump local; a group without links gives no rows
    (tmp_path / "d").write_text(LOCAL)
    first, empty = read_dump(tmp_path / "d")
    np.testing.assert_array_equal(first["columns"]["c_ll[3]"], [0, 2])
    assert empty["timestep"] == 5 and empty["natoms"] == 0
    assert len(empty["columns"]["c_ll[1]"]) == 0
