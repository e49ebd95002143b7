"""LAMMPS-level tests on assemblies: link creation against a brute-force count, the same
results on 1 and 2 MPI ranks, and restarts that continue exactly."""

from pathlib import Path

import numpy as np
import pytest

from concretedem.lammpsio import read_dump, read_thermo, sorted_by_id
from concretedem.links import pairs_within_range
from lmprun import run_deck

ROOT = Path(__file__).resolve().parents[2]
BLOCK = (ROOT / "examples" / "block" / "in.block").read_text()
POT = ROOT / "potentials" / "illustrative.concrete"

RANDOM = """
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block 0 0.02 0 0.02 0 0.02
create_box 1 box
create_atoms 1 random 400 ${seed} box
variable dia atom 1.0e-3+2.0e-3*random(0,1,${seed})
set type 1 diameter v_dia
set type 1 density 2500
pair_style concrete gamma ${gamma}
pair_coeff * * ${potfile}
compute links all pair concrete
thermo_style custom step c_links[1] c_links[2]
dump pos all custom 1 pos.dump id radius x y z
run 0
undump pos
run 0
"""


@pytest.mark.parametrize("nprocs", [1, 2])
def test_links_created_equal_brute_force_count(tmp_path, nprocs):
    gamma = 1.6
    run_deck(RANDOM, tmp_path, nprocs=nprocs,
             variables={"seed": 4711, "gamma": gamma, "potfile": POT})
    runs = read_thermo(tmp_path / "log.lammps")
    atoms = sorted_by_id(read_dump(tmp_path / "pos.dump")[0])
    x = np.column_stack([atoms["x"], atoms["y"], atoms["z"]])
    expected = len(pairs_within_range(x, atoms["radius"], gamma))
    assert expected > 400    # a meaningful count: the assembly is connected
    assert runs[0]["c_links[1]"][-1] == expected
    # a second run creates none
    assert runs[1]["c_links[1]"][-1] == expected


def final_state(workdir):
    frames = read_dump(Path(workdir) / "atoms.dump")
    atoms = sorted_by_id(frames[-1])
    thermo = read_thermo(Path(workdir) / "log.lammps")
    return atoms, thermo


def positions(atoms):
    return np.column_stack([atoms["x"], atoms["y"], atoms["z"]])


# create_atoms numbers atoms differently on different processor grids: the runs that are
# compared start from one data file so that atom IDs, and link orders, are the same
CREATE = """region          box block -1 5 -1 5 -1 10
create_box      1 box
region          specimen block 0 4 0 4 0 8
create_atoms    1 region specimen
"""
assert CREATE in BLOCK
FROM_DATA = BLOCK.replace(CREATE, "read_data       ${datafile}\n")


@pytest.fixture(scope="module")
def datafile(tmp_path_factory):
    work = tmp_path_factory.mktemp("data")
    prep = BLOCK.replace("run             ${nsteps}", "write_data      block.data nocoeff")
    run_deck(prep, work, variables={"potfile": POT})
    return work / "block.data"


@pytest.fixture(scope="module")
def serial_run(tmp_path_factory, datafile):
    work = tmp_path_factory.mktemp("serial")
    run_deck(FROM_DATA, work, variables={"nsteps": 2000, "potfile": POT, "datafile": datafile})
    return final_state(work)


@pytest.mark.parametrize("grid", ["2 1 1", "1 1 2"])
def test_two_ranks_match_one_rank(tmp_path, serial_run, datafile, grid):
    deck = FROM_DATA.replace("lattice         fcc", f"processors {grid}\nlattice         fcc")
    run_deck(deck, tmp_path, nprocs=2,
             variables={"nsteps": 2000, "potfile": POT, "datafile": datafile})
    atoms, thermo = final_state(tmp_path)
    ref_atoms, ref_thermo = serial_run
    broken = thermo[0]["c_links[3]"][-1]
    assert broken > 0, "the test must break links to mean anything"
    assert broken == ref_thermo[0]["c_links[3]"][-1]
    assert thermo[0]["c_links[1]"][-1] == ref_thermo[0]["c_links[1]"][-1]
    scale = np.abs(positions(ref_atoms)).max()
    np.testing.assert_allclose(positions(atoms), positions(ref_atoms), rtol=0, atol=1e-10 * scale)


RESTART = """
read_restart    half.restart
comm_modify     vel yes
neighbor        0.2e-3 bin
neigh_modify    every 10 delay 0 check yes
region          bot block INF INF INF INF INF 0.1
fix             integrate all nve
fix             hold bot setforce 0.0 0.0 0.0
fix             pull top setforce 0.0 0.0 0.0
compute         links all pair concrete
thermo_style    custom step c_links[1] c_links[2] c_links[3] c_links[4]
thermo          100
dump            atoms all custom 1000 atoms.dump id type radius x y z fx fy fz
dump_modify     atoms format float %.16g
run             1000
"""


@pytest.mark.parametrize("nprocs", [1, 2])
def test_restart_continues_exactly(tmp_path, serial_run, datafile, nprocs):
    first = FROM_DATA.replace("run             ${nsteps}",
                              "run             ${nsteps}\nwrite_restart   half.restart")
    run_deck(first, tmp_path, nprocs=nprocs,
             variables={"nsteps": 1000, "potfile": POT, "datafile": datafile})
    out = run_deck(RESTART, tmp_path, nprocs=nprocs)
    assert "created" not in out, "read_restart must not create links again"
    atoms, thermo = final_state(tmp_path)
    ref_atoms, ref_thermo = serial_run
    assert thermo[0]["Step"][-1] == 2000
    assert thermo[0]["c_links[3]"][-1] == ref_thermo[0]["c_links[3]"][-1] > 0
    scale = np.abs(positions(ref_atoms)).max()
    np.testing.assert_allclose(positions(atoms), positions(ref_atoms), rtol=0, atol=1e-10 * scale)


def test_the_example_block_breaks_in_its_gauge_length_not_at_its_grips(tmp_path):
    """examples/block/in.block as the demo runs it (4,000 steps): every broken link lies
    between the gauge's ends (z = 2.25 to 5.75 cells; the grips are the held bottom and the
    pulled top layer), and enough break to show a crack. A uniform block breaks at the grips:
    its broken links are next to the top and bottom layers."""
    run_deck(BLOCK, tmp_path, variables={"potfile": POT})
    first, last = read_dump(tmp_path / "atoms.dump")[0], read_dump(tmp_path / "link_rows.dump")[-1]
    z0 = dict(zip(first["columns"]["id"].astype(int), first["columns"]["z"]))
    rows = last["columns"]
    p1, p2, state = (rows[c] for c in list(rows)[:3])      # patom1 patom2 state of in.block
    broken = state == 2
    assert broken.sum() >= 50, f"only {broken.sum()} links broke: no crack to show"
    cell = 2.0e-3 * np.sqrt(2.0)
    middle = np.array([0.5 * (z0[int(i)] + z0[int(j)]) for i, j in zip(p1[broken], p2[broken])])
    assert middle.min() > 2.25 * cell and middle.max() < 5.75 * cell, \
        (f"broken links from z = {middle.min() / cell:.2f} to {middle.max() / cell:.2f} cells: "
         f"outside the gauge (2.25 to 5.75)")
