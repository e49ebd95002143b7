"""create_packing in LAMMPS: fraction, overlaps and bounds checked by brute force in numpy,
determinism for a seed, the same atoms (IDs, radii, positions to the last bit) on 1 and 2
ranks and two processor grids, the atoms working with write_data and pair_style concrete, and
bad input stopped with an error that names the keyword or value.

Small specimens keep the file fast; the paper's specimens are in examples/specimens and
bench/packing."""

from pathlib import Path

import numpy as np
import pytest

from concretedem.lammpsio import read_dump, read_thermo, sorted_by_id
from concretedem.links import pairs_within_range
from concretedem.specimen import Cylinder, check, read_sphere_data
from lmprun import PLUGIN, LammpsError, run_deck

ROOT = Path(__file__).resolve().parents[2]
POT = ROOT / "potentials" / "illustrative.concrete"

# a cylinder of radius 6 mm and height 12 mm along z, diameters 0.8 to 1.6 mm
R, H = 6.0e-3, 12.0e-3
DECK = """
${plugin}
units           si
atom_style      sphere
atom_modify     map array
boundary        f f f
processors      ${grid}
region          box block -0.007 0.007 -0.007 0.007 -0.001 0.013 units box
create_box      1 box
region          specimen cylinder z 0 0 6.0e-3 0 12.0e-3 units box
create_packing  1 specimen dmin 0.8e-3 dmax 1.6e-3 ${options}
print           "RESULT ${packing_count} ${packing_fraction} ${packing_overlap} ${packing_coordination} ${packing_density}"
dump            atoms all custom 1 atoms.dump id type radius mass x y z
dump_modify     atoms format float %.17g
run             0
"""
OPTIONS = "distribution volume fraction 0.56 seed 4711"


def pack(workdir, options=OPTIONS, nprocs=1, grid="* * *", deck=DECK, plugin=False):
    text = deck.replace("${grid}", grid).replace("${options}", options)
    text = text.replace("${plugin}", f"plugin load {PLUGIN}" if plugin else "")
    log = run_deck(text, workdir, nprocs=nprocs)
    words = [line.split() for line in log.splitlines() if line.startswith("RESULT ")][0]
    count, fraction, overlap, coordination, density = (float(w) for w in words[1:])
    atoms = sorted_by_id(read_dump(Path(workdir) / "atoms.dump")[0])
    return {"count": count, "fraction": fraction, "overlap": overlap,
            "coordination": coordination, "density": density, "atoms": atoms, "log": log}


def positions(atoms):
    return np.column_stack([atoms["x"], atoms["y"], atoms["z"]])


def max_overlap(x, r):
    """Largest 1 - D/(Ra + Rb) over all pairs, brute force."""
    worst = -np.inf
    for a in range(len(x) - 1):
        d = np.linalg.norm(x[a + 1:] - x[a], axis=1)
        worst = max(worst, np.max(1.0 - d / (r[a] + r[a + 1:])))
    return worst


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    return pack(tmp_path_factory.mktemp("serial"))


def test_fraction_from_the_radii_and_the_region_volume(serial):
    r = serial["atoms"]["radius"]
    assert len(r) == serial["count"] > 500
    fraction = np.sum(4.0 / 3.0 * np.pi * r**3) / (np.pi * R**2 * H)
    assert fraction == pytest.approx(serial["fraction"], rel=1e-12)
    assert fraction == pytest.approx(0.56, abs=0.003)
    assert r.min() >= 0.4e-3 and r.max() <= 0.8e-3


def test_no_overlap_above_the_tolerance(serial):
    atoms = serial["atoms"]
    worst = max_overlap(positions(atoms), atoms["radius"])
    assert worst <= 1e-3
    assert serial["overlap"] == pytest.approx(max(worst, 0.0), abs=1e-12)


def test_every_sphere_lies_inside_the_cylinder(serial):
    atoms = serial["atoms"]
    x, r = positions(atoms), atoms["radius"]
    assert np.all(np.hypot(x[:, 0], x[:, 1]) + r <= R)
    assert np.all(x[:, 2] - r >= 0.0) and np.all(x[:, 2] + r <= H)


def test_default_density_is_one_and_ids_are_consecutive(serial):
    atoms = serial["atoms"]
    np.testing.assert_allclose(atoms["mass"], 4.0 / 3.0 * np.pi * atoms["radius"]**3, rtol=1e-14)
    assert serial["density"] == 1.0
    np.testing.assert_array_equal(atoms["id"], np.arange(1, len(atoms["id"]) + 1))
    assert np.all(atoms["type"] == 1)


def test_coordination_is_the_brute_force_pair_count(serial):
    atoms = serial["atoms"]
    pairs = pairs_within_range(positions(atoms), atoms["radius"], 1.5)
    assert serial["coordination"] == pytest.approx(2.0 * len(pairs) / len(atoms["id"]),
                                                   rel=1e-12)


def test_same_seed_same_packing_other_seed_other_packing(tmp_path, serial):
    again = pack(tmp_path / "again")
    for key in ("radius", "x", "y", "z"):
        np.testing.assert_array_equal(again["atoms"][key], serial["atoms"][key])
    other = pack(tmp_path / "other", OPTIONS.replace("4711", "4712"))
    assert not np.array_equal(other["atoms"]["x"], serial["atoms"]["x"])


@pytest.mark.parametrize("grid", ["2 1 1", "1 1 2"])
def test_same_atoms_on_two_ranks(tmp_path, serial, grid):
    par = pack(tmp_path, nprocs=2, grid=grid)
    assert par["count"] == serial["count"]
    for key in ("id", "radius", "mass", "x", "y", "z"):
        np.testing.assert_array_equal(par["atoms"][key], serial["atoms"][key])


def test_plugin_gives_the_same_packing(tmp_path, serial):
    plug = pack(tmp_path, plugin=True)
    for key in ("id", "radius", "mass", "x", "y", "z"):
        np.testing.assert_array_equal(plug["atoms"][key], serial["atoms"][key])


def test_specimen_density_gives_the_specimen_mass(tmp_path):
    res = pack(tmp_path, OPTIONS + " specimen_density 2500")
    mass = res["atoms"]["mass"].sum()
    assert mass == pytest.approx(2500.0 * np.pi * R**2 * H, rel=1e-12)
    assert res["density"] == pytest.approx(2500.0 / res["fraction"], rel=1e-12)


def test_count_and_a_grading_table(tmp_path):
    table = tmp_path / "grading.txt"
    table.write_text("# diameter (m)  cumulative volume fraction\n0.8e-3 0\n1.2e-3 0.2\n"
                     "1.6e-3 1\n")
    res = pack(tmp_path, f"distribution {table} count 400 seed 3")
    r = res["atoms"]["radius"]
    assert len(r) == 400
    v = r**3
    below = v[2 * r <= 1.2e-3].sum() / v.sum()
    assert below == pytest.approx(0.2, abs=0.04)
    assert max_overlap(positions(res["atoms"]), r) <= 1e-3


BLOCK_DECK = """
units           si
atom_style      sphere
atom_modify     map array
boundary        p f m
region          box block 0 0.01 0 0.012 0 0.014 units box
create_box      1 box
region          specimen ${shape} units box
create_packing  1 specimen dmin 0.8e-3 dmax 1.4e-3 seed 5 fraction 0.52
print           "RESULT ${packing_count} ${packing_fraction} ${packing_overlap} 0 0"
dump            atoms all custom 1 atoms.dump id radius x y z
dump_modify     atoms format float %.17g
run             0
"""


@pytest.mark.parametrize("shape, inside", [
    ("block 0.001 0.009 INF INF 0.002 EDGE",
     lambda x, r: np.all((x - r[:, None] >= [0.001, 0, 0.002])
                         & (x + r[:, None] <= [0.009, 0.012, 0.014]))),
    ("cylinder x 0.006 0.007 0.004 0.001 0.009",
     lambda x, r: np.all((np.hypot(x[:, 1] - 0.006, x[:, 2] - 0.007) + r <= 0.004)
                         & (x[:, 0] - r >= 0.001) & (x[:, 0] + r <= 0.009))),
    ("cylinder y 0.005 0.007 0.0045 INF INF",
     lambda x, r: np.all((np.hypot(x[:, 0] - 0.005, x[:, 2] - 0.007) + r <= 0.0045)
                         & (x[:, 1] - r >= 0.0) & (x[:, 1] + r <= 0.012))),
])
def test_blocks_and_cylinders_along_any_axis(tmp_path, shape, inside):
    log = run_deck(BLOCK_DECK.replace("${shape}", shape), tmp_path)
    count, fraction, overlap = (float(w) for w in
                                [ln.split() for ln in log.splitlines()
                                 if ln.startswith("RESULT ")][0][1:4])
    atoms = sorted_by_id(read_dump(tmp_path / "atoms.dump")[0])
    x, r = positions(atoms), atoms["radius"]
    assert len(r) == count > 100
    assert inside(x, r)
    assert max_overlap(x, r) <= 1e-3
    assert fraction == pytest.approx(0.52, abs=0.01)


PAIR_DECK = """
units           si
atom_style      sphere
atom_modify     map array
boundary        f f f
comm_modify     vel yes
region          box block -0.007 0.007 -0.007 0.007 -0.001 0.013 units box
create_box      1 box
region          specimen cylinder z 0 0 6.0e-3 0 12.0e-3 units box
create_packing  1 specimen dmin 0.8e-3 dmax 1.6e-3 distribution volume fraction 0.56 &
                seed 4711 specimen_density 2500
write_data      packed.data
pair_style      concrete gamma 1.5
pair_coeff      * * ${potfile}
neighbor        0.1e-3 bin
compute         links all pair concrete
thermo_style    custom step c_links[1] c_links[2] ke
timestep        1e-8
fix             nve all nve
run             20
"""


def test_atoms_work_with_write_data_and_pair_concrete(tmp_path, serial):
    run_deck(PAIR_DECK, tmp_path, variables={"potfile": POT})
    (thermo,) = read_thermo(tmp_path / "log.lammps")
    atoms = serial["atoms"]
    expected = len(pairs_within_range(positions(atoms), atoms["radius"], 1.5))
    np.testing.assert_array_equal(thermo["c_links[1]"], expected)
    np.testing.assert_array_equal(thermo["c_links[2]"], expected)    # nothing breaks
    assert thermo["KinEng"].max() < 1e-12    # links at rest length: no force, no motion
    # the data file holds the packing (first line of Atoms: id type diameter density x y z)
    text = (tmp_path / "packed.data").read_text()
    rows = text.split("Atoms")[1].split("Velocities")[0].strip().splitlines()[1:]
    data = np.array([row.split()[:7] for row in rows if row.strip()], dtype=float)
    data = data[np.argsort(data[:, 0])]
    np.testing.assert_allclose(data[:, 2], 2.0 * atoms["radius"], rtol=1e-15)
    np.testing.assert_allclose(data[:, 4:7], positions(atoms), rtol=0, atol=1e-18)


ERROR_DECK = """
units           si
atom_style      sphere
region          box block 0 0.01 0 0.01 0 0.01 units box
create_box      1 box
region          specimen block 0.001 0.009 0.001 0.009 0.001 0.009 units box
region          ball sphere 0.005 0.005 0.005 0.004 units box
region          tiny block 0.001 0.0015 0.001 0.009 0.001 0.009 units box
region          outside cylinder z 0.005 0.005 0.004 -0.01 0.009 units box
create_packing  ${args}
"""


@pytest.mark.parametrize("args, message", [
    ("1 nowhere dmin 1e-3 dmax 2e-3 seed 1", "Create_packing region nowhere does not exist"),
    ("1 ball dmin 1e-3 dmax 2e-3 seed 1", "region ball has style sphere: only block and"),
    ("1 specimen dmin 2e-3 dmax 1e-3 seed 1", "dmin 0.002 is larger than dmax 0.001"),
    ("1 tiny dmin 0.6e-3 dmax 1e-3 seed 1", "region tiny is too small for one sphere of dmin"),
    ("1 specimen dmin 1e-3 dmax 9e-3 seed 1", "too small for a sphere of dmax 0.009"),
    ("1 outside dmin 1e-3 dmax 2e-3 seed 1", "region outside extends outside the simulation box"),
    ("1 specimen dmin 1e-3 dmax 2e-3 seed 1 fraction 1.2", "fraction 1.2 must be between 0 and"),
    ("1 specimen dmin 1e-3 dmax 2e-3 seed 0", "seed 0 must be positive"),
    ("1 specimen dmin 1e-3 dmax 2e-3", "needs the keyword seed"),
    ("1 specimen dmax 2e-3 seed 1", "needs the keyword dmin"),
    ("1 specimen dmin 1e-3 dmax 2e-3 seed 1 count 10 fraction 0.5", "either fraction or count"),
    ("1 specimen dmin 1e-3 dmax 2e-3 seed 1 colour red", "Unknown create_packing keyword colour"),
    ("2 specimen dmin 1e-3 dmax 2e-3 seed 1", "atom type 2 is out of range"),
    ("1 specimen dmin 1e-3 dmax 2e-3 seed 1 tolerance 0", "tolerance 0 must be in (0, 0.5)"),
    ("1 specimen dmin 1e-3 dmax 2e-3 seed 1 distribution /no/such/file",
     "cannot open size distribution file '/no/such/file'"),
    ("1 specimen dmin 1e-4 dmax 2e-4 seed 1 fraction 1e-9", "holds less than one sphere"),
])
def test_bad_input_is_named(tmp_path, args, message):
    with pytest.raises(LammpsError) as err:
        run_deck(ERROR_DECK.replace("${args}", args), tmp_path)
    assert message in err.value.log


def test_unreachable_fraction_stops_with_the_fraction_reached(tmp_path):
    args = "1 specimen dmin 1.0e-3 dmax 1.1e-3 seed 1 fraction 0.7"
    with pytest.raises(LammpsError) as err:
        run_deck(ERROR_DECK.replace("${args}", args), tmp_path, timeout=120)
    log = err.value.log
    assert "solid fraction 0.7 not reached after" in log
    reached = float(log.split("the spheres fill ")[1].split(":")[0])
    assert 0.3 < reached < 0.7


@pytest.mark.parametrize("deck, cylinder, count", [
    ("in.compression", Cylinder(2, 0.0, 0.0, 0.018, 0.0, 0.036), 6790),
    ("in.spalling", Cylinder(2, 0.0, 0.0, 0.020, 0.0, 0.120), 7001),
])
def test_the_paper_specimens_of_the_examples(tmp_path, deck, cylinder, count):
    """examples/specimens: both specimens of the paper, checked from their data files."""
    text = (ROOT / "examples" / "specimens" / deck).read_text()
    run_deck(text, tmp_path)
    atoms = read_sphere_data(tmp_path / (deck[3:] + ".data"))
    s = check(atoms["x"], atoms["diameter"] / 2, cylinder, gamma=1.5)
    assert s["count"] == count
    assert s["fraction"] >= 0.60
    assert s["max_overlap"] <= 1e-3
    assert s["min_clearance"] >= 0.0
    assert np.all(np.abs(s["fabric_eigenvalues"] - 1 / 3) <= 0.1 / 3)
    # element density: the assembly has the specimen's mass
    mass = np.sum(atoms["density"] * np.pi / 6 * atoms["diameter"]**3)
    rho = 2500.0 if "compression" in deck else 2350.0
    assert mass == pytest.approx(rho * cylinder.volume(), rel=1e-9)
