"""VTK export (cdem vtk) read back with VTK's own reader (Debian's python3-vtk9): point counts,
array names and values equal the dump's."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest
# not skipped when missing: the check is VTK's reader (python3-vtk9, listed in scripts/lib.sh)
import vtk
from vtk.util.numpy_support import vtk_to_numpy

from concretedem.commands.vtk_export import export
from concretedem.errors import InputError
from concretedem.vtu import link_columns, write_vtu

HEADER = """ITEM: TIMESTEP
{step}
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS ff ff ff
-1 1
-1 1
-1 1
ITEM: ATOMS id type radius x y z vx vy vz c_elem_damage fx
"""
# two atoms, written in reverse id order in the second snapshot
TWO = (HEADER.format(step=0)
       + "7 1 0.001 0.1 0.2 0.3 1 2 3 0 0.5\n"
       + "3 2 0.0015 -0.1 0.25 0.125 -1 0 0.5 0 -2\n"
       + HEADER.format(step=100)
       + "3 2 0.0015 -0.09 0.25 0.125 -1 0 0.5 0.25 -2\n"
       + "7 1 0.001 0.1 0.2 0.3125 1 2 3 0.5 0.5\n")

LINKS = """ITEM: TIMESTEP
{step}
ITEM: NUMBER OF ENTRIES
2
ITEM: BOX BOUNDS ff ff ff
-1 1
-1 1
-1 1
ITEM: ENTRIES c_ll[1] c_ll[2] c_ll[3] c_ll[4]
3 7 {state} 0.0025
3 9 0 0.002
"""


def read_vtu(path):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    grid = reader.GetOutput()
    assert grid is not None and grid.GetNumberOfPoints() > 0, f"VTK could not read {path}"
    point = grid.GetPointData()
    cell = grid.GetCellData()
    return {
        "points": vtk_to_numpy(grid.GetPoints().GetData()),
        "ncells": grid.GetNumberOfCells(),
        "cell_types": [grid.GetCellType(k) for k in range(grid.GetNumberOfCells())],
        "cells": [[grid.GetCell(k).GetPointId(j)
                   for j in range(grid.GetCell(k).GetNumberOfPoints())]
                  for k in range(grid.GetNumberOfCells())],
        "point": {point.GetArrayName(k): vtk_to_numpy(point.GetArray(k))
                  for k in range(point.GetNumberOfArrays())},
        "cell": {cell.GetArrayName(k): vtk_to_numpy(cell.GetArray(k))
                 for k in range(cell.GetNumberOfArrays())},
        "scalars": point.GetScalars().GetName() if point.GetScalars() else None,
        "vectors": point.GetVectors().GetName() if point.GetVectors() else None,
    }


def test_a_snapshot_of_two_atoms_reads_back_equal(tmp_path):
    (tmp_path / "two.dump").write_text(TWO)
    files = export(tmp_path / "two.dump", tmp_path / "two.pvd")
    assert [f.name for f in files] == ["two.pvd", "two_0000.vtu", "two_0001.vtu"]
    g = read_vtu(tmp_path / "two" / "two_0001.vtu")
    assert len(g["points"]) == 2 and g["ncells"] == 2
    assert g["cell_types"] == [vtk.VTK_VERTEX] * 2
    assert set(g["point"]) == {"id", "type", "radius", "damage", "velocity", "displacement",
                               "fx"}
    assert (g["scalars"], g["vectors"]) == ("damage", "velocity")
    # the rows of the dump in its order, exact
    np.testing.assert_array_equal(g["point"]["id"], [3, 7])
    np.testing.assert_array_equal(g["point"]["type"], [2, 1])
    np.testing.assert_array_equal(g["points"], [[-0.09, 0.25, 0.125], [0.1, 0.2, 0.3125]])
    np.testing.assert_array_equal(g["point"]["radius"], [0.0015, 0.001])
    np.testing.assert_array_equal(g["point"]["damage"], [0.25, 0.5])
    np.testing.assert_array_equal(g["point"]["velocity"], [[-1, 0, 0.5], [1, 2, 3]])
    np.testing.assert_array_equal(g["point"]["fx"], [-2, 0.5])
    # displacement from the first snapshot, matched by id, not by row
    np.testing.assert_allclose(g["point"]["displacement"], [[0.01, 0, 0], [0, 0, 0.0125]],
                               rtol=0, atol=1e-16)


def test_the_pvd_lists_the_snapshots_with_their_times(tmp_path):
    (tmp_path / "two.dump").write_text(TWO)
    export(tmp_path / "two.dump", tmp_path / "out" / "series.pvd", timestep=5e-8)
    root = ET.parse(tmp_path / "out" / "series.pvd").getroot()
    assert root.get("type") == "Collection"
    sets = root.findall("./Collection/DataSet")
    assert [s.get("file") for s in sets] == ["series/series_0000.vtu", "series/series_0001.vtu"]
    assert [float(s.get("timestep")) for s in sets] == [0.0, 100 * 5e-8]
    for s in sets:
        assert (tmp_path / "out" / s.get("file")).is_file()


def test_displacement_columns_of_the_dump_are_used_when_present(tmp_path):
    text = TWO.replace("c_elem_damage fx", "c_elem_damage c_disp[1] c_disp[2] c_disp[3]")
    text = text.replace(" 0 0.5\n", " 0 1e-3 2e-3 3e-3\n").replace(" 0 -2\n", " 0 4 5 6\n")
    text = text.replace(" 0.25 -2\n", " 0.25 -4 -5 -6\n").replace(" 0.5 0.5\n", " 0.5 7 8 9\n")
    (tmp_path / "d.dump").write_text(text)
    export(tmp_path / "d.dump", tmp_path / "d.pvd")
    g = read_vtu(tmp_path / "d" / "d_0001.vtu")
    np.testing.assert_array_equal(g["point"]["displacement"], [[-4, -5, -6], [7, 8, 9]])
    assert not any(name.startswith("c_disp") for name in g["point"])


def test_links_become_lines_with_their_attributes(tmp_path):
    (tmp_path / "two.dump").write_text(TWO)
    (tmp_path / "ll.dump").write_text(LINKS.format(step=0, state=0)
                                      + LINKS.format(step=100, state=2))
    files = export(tmp_path / "two.dump", tmp_path / "two.pvd", links=tmp_path / "ll.dump",
                   link_attributes=["patom1", "patom2", "state", "d0"])
    assert (tmp_path / "two_links.pvd") in files
    g = read_vtu(tmp_path / "two" / "two_links_0001.vtu")
    # the link 3-9 has an element outside the dump: one line, between rows 0 (id 3), 1 (id 7)
    assert g["ncells"] == 1 and g["cell_types"] == [vtk.VTK_LINE]
    assert g["cells"] == [[0, 1]]
    np.testing.assert_array_equal(g["cell"]["state"], [2])
    np.testing.assert_array_equal(g["cell"]["d0"], [0.0025])
    np.testing.assert_array_equal(g["cell"]["patom1"], [3])


def test_links_dump_with_other_columns_needs_the_attributes(tmp_path):
    (tmp_path / "two.dump").write_text(TWO)
    (tmp_path / "ll.dump").write_text(LINKS.format(step=0, state=0))
    with pytest.raises(InputError, match=r"4 columns .* for the 7 link attributes"):
        export(tmp_path / "two.dump", tmp_path / "two.pvd", links=tmp_path / "ll.dump")
    # named columns (dump_modify colname) need none
    named = link_columns({"patom1": np.ones(1), "patom2": np.ones(1), "n": np.zeros(1)})
    assert list(named) == ["patom1", "patom2", "n"]


def test_writer_refuses_arrays_of_the_wrong_length(tmp_path):
    with pytest.raises(ValueError, match="3 values for 2 points"):
        write_vtu(tmp_path / "x.vtu", np.zeros((2, 3)), {"a": np.zeros(3)})


def _times(pvd):
    return [float(s.get("timestep")) for s in ET.parse(pvd).getroot().findall("./Collection/DataSet")]


def _cdem_vtk(cwd, *args):
    import subprocess
    import sys
    from pathlib import Path
    tools = Path(__file__).resolve().parents[2] / "tools"
    return subprocess.run([sys.executable, str(tools / "cdem"), "vtk", *args], cwd=cwd,
                          capture_output=True, text=True)


def test_cdem_vtk_takes_the_time_step_of_the_run_from_its_info_file(tmp_path):
    """A laboratory run: PREFIX.atoms.dump beside PREFIX.info (timestep 4.705e-08) and a log
    that says otherwise: the .info is the run's record."""
    (tmp_path / "ms2b_inertia.atoms.dump").write_text(TWO)
    (tmp_path / "ms2b_inertia.info").write_text("test ms2b\ntimestep 4.705e-08\nfoot 1e-5\n")
    (tmp_path / "log.lammps").write_text("  Time step     : 5.496e-08\n")
    r = _cdem_vtk(tmp_path, "ms2b_inertia.atoms.dump")
    assert r.returncode == 0, r.stderr
    assert "4.705e-08 s from" in r.stdout and "ms2b_inertia.info" in r.stdout
    np.testing.assert_allclose(_times(tmp_path / "ms2b_inertia.atoms.pvd"),
                               [0.0, 100 * 4.705e-8], rtol=1e-12)


def screen_log(*runs):
    """The screen output of LAMMPS for runs (timestep, first step, steps): the setup lines
    with the time step, a thermo block, the loop line."""
    text = "LAMMPS (4 Feb 2025)\n"
    for dt, first, steps in runs:
        text += (f"Setting up Verlet run ...\n  Unit style    : si\n  Current step  : {first}\n"
                 f"  Time step     : {dt:g}\n   Step          Temp\n")
        text += "".join(f"{s:10d}   0\n" for s in sorted({first, first + steps}))
        text += f"Loop time of 0.5 on 1 procs for {steps} steps with 2 atoms\n\n"
    return text


def log_file(*runs):
    """log.lammps for the same runs: no setup lines, the deck's commands echoed, `timestep
    ${dt}` followed by its substituted line."""
    text = "LAMMPS (4 Feb 2025)\nunits si\n"
    for dt, first, steps in runs:
        text += f"variable dt equal {dt:g}\ntimestep ${{dt}}\ntimestep {dt:g}\nrun {steps}\n"
        text += "Per MPI rank memory allocation (min/avg/max) = 5 | 5 | 5 Mbytes\n"
        text += "   Step          Temp\n"
        text += "".join(f"{s:10d}   0\n" for s in sorted({first, first + steps}))
        text += f"Loop time of 0.5 on 1 procs for {steps} steps with 2 atoms\n\n"
    return text


# the how-to's deck: a set-up run 0 at 1e-9 s, then the loaded run at 6.10703e-08 s
SETUP_THEN_LOADED = ((1e-9, 0, 0), (6.10703e-8, 0, 500))


@pytest.mark.parametrize("write", [screen_log, log_file])
def test_cdem_vtk_takes_the_time_step_of_the_run_that_holds_the_dump(tmp_path, write):
    """log.lammps and the screen output of a deck with a set-up run 0 at another time step:
    the time step of the run whose steps hold the dump's, named in the output."""
    (tmp_path / "atoms.dump").write_text(TWO)
    (tmp_path / "log.lammps").write_text(write(*SETUP_THEN_LOADED))
    r = _cdem_vtk(tmp_path, "atoms.dump")
    assert r.returncode == 0, r.stderr
    assert "time step 6.10703e-08 s from" in r.stdout
    assert "thermo block 2 (steps 0 to 500)" in r.stdout
    np.testing.assert_allclose(_times(tmp_path / "atoms.pvd"), [0.0, 100 * 6.10703e-8],
                               rtol=1e-12)
    # a typed --timestep still wins (a dump whose log is elsewhere)
    r = _cdem_vtk(tmp_path, "atoms.dump", "--timestep", "1e-7", "-o", "typed.pvd")
    np.testing.assert_allclose(_times(tmp_path / "typed.pvd"), [0.0, 100 * 1e-7], rtol=1e-12)


def test_run_timestep_of_a_dump_in_one_of_several_runs(tmp_path):
    """Runs at 5e-8 (steps 0-200) and 1e-7 (200-400): a dump of steps 250-300 is the second
    run's; one outside every run takes the last run's and says so; one across both stops."""
    from concretedem.lammpsio import log_timestep
    (tmp_path / "log.lammps").write_text(log_file((5e-8, 0, 200), (1e-7, 200, 200)))
    log = tmp_path / "log.lammps"
    dt, source = log_timestep(log, [250, 300])
    assert dt == 1e-7 and "thermo block 2 (steps 200 to 400)" in source
    dt, source = log_timestep(log, [0, 100])
    assert dt == 5e-8 and "thermo block 1" in source
    dt, source = log_timestep(log, [900])
    assert dt == 1e-7 and "the last run with steps" in source
    with pytest.raises(ValueError, match=r"steps 100 to 300 span runs with different time "
                                         r"steps .*give --timestep"):
        log_timestep(log, [100, 300])


def test_cdem_vtk_without_a_record_of_the_run_writes_steps_and_says_so(tmp_path):
    (tmp_path / "atoms.dump").write_text(TWO)
    r = _cdem_vtk(tmp_path, "atoms.dump")
    assert r.returncode == 0, r.stderr
    assert "times are step numbers" in r.stdout
    assert _times(tmp_path / "atoms.pvd") == [0.0, 100.0]


def test_a_dump_across_runs_of_two_time_steps_asks_for_one(tmp_path):
    (tmp_path / "atoms.dump").write_text(TWO)
    (tmp_path / "log.lammps").write_text(screen_log((5e-8, 0, 50), (1e-7, 50, 50)))
    r = _cdem_vtk(tmp_path, "atoms.dump")
    assert r.returncode == 2 and "give --timestep" in r.stderr
