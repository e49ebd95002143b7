"""Links under MPI: a stretched block drifting across sub-domain boundaries (gamma = 1.6, small
skin, frequent reneighboring) on 1 and 2 ranks, two processor grids, newton on and off; the
per-atom virial against the global one; links created on a configuration reached with
`links off`."""

from pathlib import Path

import numpy as np
import pytest

from concretedem.lammpsio import read_dump, read_thermo, sorted_by_id
from concretedem.links import pairs_within_range
from closed_form import link_stiffness
from lmprun import run_deck

ROOT = Path(__file__).resolve().parents[2]
POT = ROOT / "potentials" / "illustrative.concrete"

PREP = """
units           si
atom_style      sphere
atom_modify     map array
boundary        f f f
lattice         fcc 2.8284271247461903e-3
region          box block -8 12 -8 12 -5 12
create_box      1 box
region          specimen block 0 4 0 4 0 6
create_atoms    1 region specimen
set             type 1 diameter 2.0e-3
set             type 1 density 3378
write_data      block.data nocoeff
"""

DRIFT = """
units           si
atom_style      sphere
atom_modify     map array
boundary        f f f
comm_modify     vel yes
newton          ${newton}
processors      ${grid}
read_data       ${datafile}
lattice         fcc 2.8284271247461903e-3

region          bot block INF INF INF INF INF 0.1
region          top block INF INF INF INF 5.9 INF
group           bot region bot
group           top region top

pair_style      concrete gamma 1.6
pair_coeff      * * ${potfile}
neighbor        0.05e-3 bin
neigh_modify    every 1 delay 0 check yes

timestep        5.0e-8
fix             integrate all nve
fix             hold bot setforce 0.0 0.0 0.0
fix             pull top setforce 0.0 0.0 0.0
# the whole block drifts by about 4.5 mm (two sub-domain crossings for many atoms) while
# its top layer pulls away at 0.2 m/s
variable        vd equal 30.0
velocity        all set ${vd} ${vd} ${vd} units box
velocity        all ramp vz ${vd} $(v_vd+0.2) z 0 $(6*2.8284271247461903e-3) sum no units box

compute         links all pair concrete
compute         proc all property/atom proc
compute         s all stress/atom NULL virial
compute         sxx all reduce sum c_s[1]
compute         syy all reduce sum c_s[2]
compute         szz all reduce sum c_s[3]
compute         pv all pressure NULL virial
variable        pvxx equal -c_pv[1]*vol
variable        pvyy equal -c_pv[2]*vol
variable        pvzz equal -c_pv[3]*vol
thermo_style    custom step c_links[1] c_links[2] c_links[3] c_sxx v_pvxx c_syy v_pvyy c_szz v_pvzz
thermo_modify   format float %.17g
thermo          500
dump            atoms all custom 3000 atoms.dump id x y z c_proc
dump_modify     atoms format float %.17g
run             3000
"""


@pytest.fixture(scope="module")
def datafile(tmp_path_factory):
    work = tmp_path_factory.mktemp("data")
    run_deck(PREP, work)
    return work / "block.data"


def drift_run(workdir, datafile, nprocs, grid, newton):
    run_deck(DRIFT, workdir, nprocs=nprocs,
             variables={"datafile": datafile, "potfile": POT, "grid": grid, "newton": newton})
    first, last = (sorted_by_id(f) for f in read_dump(Path(workdir) / "atoms.dump"))
    (thermo,) = read_thermo(Path(workdir) / "log.lammps")
    return first, last, thermo


@pytest.fixture(scope="module")
def reference(tmp_path_factory, datafile):
    return drift_run(tmp_path_factory.mktemp("serial"), datafile, 1, "1 1 1", "on")


def positions(atoms):
    return np.column_stack([atoms["x"], atoms["y"], atoms["z"]])


def test_reference_run_breaks_links(reference):
    _, _, thermo = reference
    assert thermo["c_links[3]"][-1] > 50, "the comparisons only mean something with breakage"
    # every link lives on: created stays constant, intact + broken = created
    created = thermo["c_links[1]"]
    assert np.all(created == created[0])
    np.testing.assert_array_equal(thermo["c_links[2]"] + thermo["c_links[3]"], created)


@pytest.mark.parametrize("nprocs, grid, newton", [(2, "2 1 1", "on"), (2, "1 1 2", "on"),
                                                   (2, "1 2 1", "off"), (1, "1 1 1", "off")])
def test_same_links_and_breakage_on_any_decomposition(tmp_path, datafile, reference, nprocs,
                                                      grid, newton):
    first, last, thermo = drift_run(tmp_path, datafile, nprocs, grid, newton)
    ref_first, ref_last, ref_thermo = reference
    if nprocs > 1:
        moved = (first["c_proc"] != last["c_proc"]).sum()
        assert moved > 0.2 * len(first["id"]), f"only {moved} atoms changed rank"
    np.testing.assert_array_equal(thermo["c_links[1]"], ref_thermo["c_links[1]"])
    # forces on an atom are summed in another order on another decomposition (links to
    # ghost partners arrive by reverse communication): round-off differences, far below
    # any physical scale, may let a link at its threshold break one step apart
    broken, ref_broken = thermo["c_links[3]"], ref_thermo["c_links[3]"]
    assert np.all(np.abs(broken - ref_broken) <= 0.01 * ref_broken + 2)
    drift = np.abs(positions(ref_last) - positions(ref_first)).max()
    np.testing.assert_allclose(positions(last), positions(ref_last), rtol=0, atol=1e-9 * drift)


@pytest.mark.parametrize("nprocs, newton", [(1, "on"), (2, "on"), (2, "off")])
def test_per_atom_virial_sums_to_the_global_virial(tmp_path, datafile, nprocs, newton):
    _, _, thermo = drift_run(tmp_path, datafile, nprocs, "* * *", newton)
    for axis in "xyz":
        total = thermo[f"c_s{axis}{axis}"]
        expected = thermo[f"v_pv{axis}{axis}"]
        assert np.abs(expected).max() > 0
        np.testing.assert_allclose(total, expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())


LINKS_LATER = """
units si
atom_style sphere
atom_modify map array
boundary m m m
comm_modify vel yes
region box block 0 0.02 0 0.02 0 0.02
create_box 1 box
create_atoms 1 random 400 4711 box
variable dia atom 1.5e-3+2.0e-3*random(0,1,4711)
set type 1 diameter v_dia
set type 1 density 2500
pair_style concrete gamma ${gamma} links off
pair_coeff * * ${potfile}
neighbor 0.3e-3 bin
compute links all pair concrete
thermo_style custom step c_links[1] c_links[5]
thermo 10
# random overlaps push the elements apart: nve/limit keeps it gentle
fix nve all nve/limit 1e-6
timestep 2e-8
run 50
pair_style concrete gamma ${gamma} links setup
dump pos all custom 1 pos.dump id radius x y z
dump_modify pos format float %.17g
run 0
undump pos
run 20
"""


@pytest.mark.parametrize("nprocs", [1, 2])
def test_links_created_on_the_configuration_reached_with_links_off(tmp_path, nprocs):
    gamma = 1.3
    run_deck(LINKS_LATER, tmp_path, nprocs=nprocs, variables={"gamma": gamma, "potfile": POT})
    contacts_only, created, later = read_thermo(tmp_path / "log.lammps")
    assert np.all(contacts_only["c_links[1]"] == 0)
    assert contacts_only["c_links[5]"].max() > 10, "random overlaps must act as contacts"
    atoms = sorted_by_id(read_dump(tmp_path / "pos.dump")[0])
    x = np.column_stack([atoms["x"], atoms["y"], atoms["z"]])
    expected = len(pairs_within_range(x, atoms["radius"], gamma))
    assert created["c_links[1]"][0] == expected
    assert np.all(later["c_links[1]"] == expected)    # a later run creates none


# create_atoms numbers atoms by processor grid: one data file for all runs
PERIODIC_DATA = """
units           si
atom_style      sphere
boundary        p p p
lattice         fcc $(2.0e-3*0.995*sqrt(2.0))
region          box block 0 4 0 4 0 4
create_box      1 box
create_atoms    1 box
set             type 1 diameter 2.0e-3
set             type 1 density 3378
write_data      periodic.data nocoeff
"""

PERIODIC = """
units           si
atom_style      sphere
atom_modify     map array
boundary        p p p
comm_modify     vel yes
processors      ${grid}
read_data       ${datafile}
pair_style      concrete gamma 1.5
pair_coeff      * * ${potfile}
neighbor        0.1e-3 bin
neigh_modify    every 1 delay 0 check yes
compute         links all pair concrete
thermo_style    custom step c_links[1] c_links[3] pe ke
thermo_modify   format float %.17g
thermo          100
timestep        2.0e-8
fix             nve all nve
velocity        all create ${temp} 4711 loop geom
dump            atoms all custom 600 atoms.dump id x y z
dump_modify     atoms format float %.17g sort id
run             600
"""


def test_periodic_block_links_across_boundaries_on_one_and_two_ranks(tmp_path):
    # FCC with nearest neighbours at 0.995 d: the 12 nearest and 6 second neighbours are
    # within gamma (Ra + Rb) = 1.5 d, the third shell (1.72 d) is not: 9 links per element,
    # half of them through periodic boundaries for a 4-cell box
    runs = {}
    datafile = tmp_path / "periodic.data"
    run_deck(PERIODIC_DATA, tmp_path)
    for nprocs, grid in [(1, "1 1 1"), (2, "2 1 1"), (2, "1 1 2")]:
        work = tmp_path / grid.replace(" ", "")
        run_deck(PERIODIC, work, nprocs=nprocs,
                 variables={"grid": grid, "potfile": POT, "temp": 1e18, "datafile": datafile})
        (thermo,) = read_thermo(work / "log.lammps")
        first, last = (sorted_by_id(f) for f in read_dump(work / "atoms.dump"))
        runs[grid] = (thermo, first, last)
    thermo, first, last = runs["1 1 1"]
    natoms = len(first["id"])
    assert natoms == 256
    assert np.all(thermo["c_links[1]"] == 9 * natoms)
    assert thermo["c_links[3]"][-1] > 20, "the thermal agitation must break some links"
    for grid in ["2 1 1", "1 1 2"]:
        other, _, other_last = runs[grid]
        np.testing.assert_array_equal(other["c_links[1]"], thermo["c_links[1]"])
        assert np.all(np.abs(other["c_links[3]"] - thermo["c_links[3]"]) <=
                      0.01 * thermo["c_links[3]"] + 2)
        # unwrapped coordinates are not dumped: compare modulo the box
        L = 4 * 2.0e-3 * 0.995 * np.sqrt(2.0)
        d = positions(other_last) - positions(last)
        d -= L * np.round(d / L)
        np.testing.assert_allclose(d, 0.0, atol=1e-12)


CONTACT_ROWS = """
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block 0 0.02 0 0.02 0 0.02
create_box 1 box
create_atoms 1 random 400 4711 box
variable dia atom 1.5e-3+2.0e-3*random(0,1,4711)
set type 1 diameter v_dia
set type 1 density 2500
pair_style concrete gamma 1.5 links off
pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2
neighbor 0.3e-3 bin
compute links all pair concrete
compute ll all link/local patom1 patom2 state dist n contacts yes
thermo_style custom step c_links[1] c_links[5]
dump pos all custom 1 pos.dump id radius x y z
dump_modify pos format float %.17g
dump rows all local 1 rows.dump c_ll[*]
dump_modify rows format float %.17g
run 0
"""


@pytest.mark.parametrize("nprocs", [1, 2])
def test_contacts_of_never_linked_elements_are_the_overlapping_pairs(tmp_path, nprocs):
    run_deck(CONTACT_ROWS, tmp_path, nprocs=nprocs)
    atoms = sorted_by_id(read_dump(tmp_path / "pos.dump")[0])
    x = np.column_stack([atoms["x"], atoms["y"], atoms["z"]])
    r = atoms["radius"]
    overlapping = pairs_within_range(x, r, 1.0)    # D <= Ra + Rb
    frame = read_dump(tmp_path / "rows.dump")[0]
    rows = frame["columns"] if "columns" in frame else frame
    cols = [rows[k] for k in sorted(rows) if k.startswith("c_ll")]
    a, b, state, dist, n = (np.asarray(c) for c in cols)
    found = sorted(zip(a.astype(int), b.astype(int)))
    assert len(overlapping) > 20
    assert found == sorted((int(atoms["id"][i]), int(atoms["id"][j])) for i, j in overlapping)
    assert np.all(state == 3)
    # n = Kn (D - (Ra + Rb)), Kn with D_ref = Ra + Rb, S = pi min(Ra, Rb)^2
    index = {int(t): k for k, t in enumerate(atoms["id"])}
    ia = np.array([index[int(t)] for t in a])
    ib = np.array([index[int(t)] for t in b])
    rsum = r[ia] + r[ib]
    kn, _ = link_stiffness(r[ia], r[ib], rsum)
    np.testing.assert_allclose(dist, np.linalg.norm(x[ib] - x[ia], axis=1), rtol=1e-12)
    np.testing.assert_allclose(n, kn * (dist - rsum), rtol=1e-9)
    (thermo,) = read_thermo(tmp_path / "log.lammps")
    assert thermo["c_links[1]"][0] == 0 and thermo["c_links[5]"][0] == len(overlapping)
