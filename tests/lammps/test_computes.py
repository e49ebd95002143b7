"""compute link/local and compute damage/atom (SPEC Section 8) against numbers found here
independently of the C++ code: brute-force link pairs and distances from a position dump, the
closed-form law of two elements pulled apart, and damage counted from the link rows.
"""

import math
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from concretedem.lammpsio import read_dump, read_thermo, sorted_by_id
from concretedem.links import pairs_within_range
from closed_form import link_stiffness
from lmprun import PLUGIN, LammpsError, run_deck

ROOT = Path(__file__).resolve().parents[2]
BLOCK = (ROOT / "examples" / "block" / "in.block").read_text()
POT = ROOT / "potentials" / "illustrative.concrete"
ATTRIBUTES = ["patom1", "patom2", "state", "d0", "dist", "u", "n", "fs", "umax", "strength"]
INTACT, SOFTENING, BROKEN, CONTACT = 0, 1, 2, 3


def link_columns(frame, compute="ll", names=ATTRIBUTES):
    """The columns of a dump local frame of 'c_<compute>[*]', by attribute name."""
    return {name: frame["columns"][f"c_{compute}[{k + 1}]"] for k, name in enumerate(names)}


def pair_ids(rows):
    return list(zip(rows["patom1"].astype(int), rows["patom2"].astype(int)))


# ---------------------------------------------------------------------------------------------
# link/local right after link creation: the brute-force pairs, each exactly once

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
region half block 0 0.01 INF INF INF INF
group half region half
variable inhalf atom gmask(half)
pair_style concrete gamma ${gamma}
pair_coeff * * ${potfile}
compute links all pair concrete
compute ll all link/local patom1 patom2 state d0 dist u n fs umax strength
compute llhalf half link/local patom1 patom2
compute llone all link/local d0
thermo_style custom step c_links[1] c_links[2]
thermo_modify format float %.16g
dump pos all custom 1 pos.dump id radius x y z v_inhalf
dump_modify pos format float %.16g
dump links all local 1 links.dump c_ll[*]
dump_modify links format float %.16g
dump half all local 1 half.dump c_llhalf[*]
dump one all local 1 one.dump c_llone
dump_modify one format float %.16g
run 0
"""
GAMMA = 1.6


@pytest.fixture(scope="module", params=[1, 2], ids=["1rank", "2ranks"])
def created(request, tmp_path_factory):
    work = tmp_path_factory.mktemp(f"created{request.param}")
    run_deck(RANDOM, work, nprocs=request.param,
             variables={"seed": 4711, "gamma": GAMMA, "potfile": POT})
    atoms = sorted_by_id(read_dump(work / "pos.dump")[0])
    x = np.column_stack([atoms["x"], atoms["y"], atoms["z"]])
    index_pairs = pairs_within_range(x, atoms["radius"], GAMMA)
    ids = atoms["id"].astype(int)
    expected = {(ids[a], ids[b]): np.linalg.norm(x[b] - x[a]) for a, b in index_pairs}
    return {
        "expected": expected,
        "atoms": atoms,
        "thermo": read_thermo(work / "log.lammps")[0],
        "rows": link_columns(read_dump(work / "links.dump")[0]),
        "half": link_columns(read_dump(work / "half.dump")[0], "llhalf", ["patom1", "patom2"]),
        "one": read_dump(work / "one.dump")[0]["columns"]["c_llone"],
    }


def test_link_rows_are_the_brute_force_pairs_each_once(created):
    expected, rows = created["expected"], created["rows"]
    assert len(expected) > 400    # a connected assembly, not a trivial one
    pairs = pair_ids(rows)
    assert all(a < b for a, b in pairs), "patom1 < patom2 on every row"
    assert len(pairs) == len(set(pairs)), "a link appears more than once"
    assert set(pairs) == set(expected)
    assert len(pairs) == created["thermo"]["c_links[1]"][-1]


def test_link_rows_hold_reference_distances_of_fresh_links(created):
    expected, rows = created["expected"], created["rows"]
    brute = np.array([expected[p] for p in pair_ids(rows)])
    np.testing.assert_allclose(rows["d0"], brute, rtol=1e-12)
    np.testing.assert_allclose(rows["dist"], brute, rtol=1e-12)
    np.testing.assert_allclose(rows["u"], 0.0, atol=1e-12 * brute.max())
    assert np.all(rows["state"] == INTACT)
    np.testing.assert_array_equal(rows["umax"], 0.0)
    np.testing.assert_array_equal(rows["strength"], 0.0)
    np.testing.assert_array_equal(rows["fs"], 0.0)
    # one attribute gives a vector: the same numbers
    np.testing.assert_array_equal(np.sort(created["one"]), np.sort(rows["d0"]))


def test_link_rows_of_a_group_have_both_atoms_in_it(created):
    atoms = created["atoms"]
    inside = set(atoms["id"][atoms["v_inhalf"] == 1].astype(int))
    assert 0 < len(inside) < len(atoms["id"])
    expected = {p for p in created["expected"] if p[0] in inside and p[1] in inside}
    pairs = pair_ids(created["half"])
    assert len(pairs) == len(set(pairs))
    assert set(pairs) == expected
    assert len(expected) < len(created["expected"])


# ---------------------------------------------------------------------------------------------
# two elements: the link row follows the closed-form law

T, COHESION, PHI_I = 2.8e6, 10e6, 30.0
R = 1e-3
D0 = 2.0 * R
S = math.pi * R**2
DT = 1e-7
V = 0.01    # m/s, 1e-9 m per step


def stiffness():
    """Kn, Ks from Eq. 3 inverted (SPEC Section 3)."""
    return link_stiffness(R, R, D0)


TWO = """
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -0.01 0.02 -0.01 0.01 -0.01 0.01
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single ${d0} 0 0
set atom * diameter ${d}
set atom * density 2500
{plugin}
pair_style concrete gamma 1.5
pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta ${zeta}
neighbor 0.5e-3 bin
timestep 1e-7
group two id 2
fix mv two move linear ${vx} ${vy} 0
compute ll all link/local patom1 patom2 state d0 dist u n fs umax strength
compute dmg all damage/atom
variable dx equal x[2]-x[1]
variable dy equal y[2]-y[1]
variable dmg1 equal C_dmg[1]
variable dmg2 equal C_dmg[2]
thermo_style custom step v_dx v_dy v_dmg1 v_dmg2
thermo_modify format float %.16g
thermo 1
dump links all local 1 links.dump c_ll[*]
dump_modify links format float %.16g
run ${nout}
unfix mv
fix mv two move linear -${vx} 0 0
run ${nback}
"""


def run_two(workdir, zeta=2.0, vx=V, vy=0.0, nout=500, nback=700, plugin=False):
    """Link rows and thermo values by step (the step shared by two runs appears once)."""
    deck = TWO.replace("{plugin}", f"plugin load {PLUGIN}" if plugin else "")
    run_deck(deck, workdir, variables={"d0": D0, "d": 2 * R, "zeta": zeta, "vx": vx, "vy": vy,
                                       "nout": nout, "nback": nback})
    frames = {f["timestep"]: f for f in read_dump(Path(workdir) / "links.dump")}
    steps = sorted(frames)
    assert all(frames[s]["natoms"] == 1 for s in steps), "one link, one row"
    rows = {name: np.array([link_columns(frames[s])[name][0] for s in steps])
            for name in ATTRIBUTES}
    thermo = {}
    for run in read_thermo(Path(workdir) / "log.lammps"):
        for k, step in enumerate(run["Step"].astype(int)):
            thermo[step] = {name: col[k] for name, col in run.items()}
    th = {name: np.array([thermo[s][name] for s in steps]) for name in thermo[steps[0]]}
    return np.array(steps), rows, th


def closed_form_n(u, zeta):
    """N(u) of a link along a monotonic extension path, 0 once broken."""
    kn, _ = stiffness()
    u_e = T * S / kn
    u_r = (1 + zeta) * u_e
    if u < u_e:
        return kn * u
    if u >= u_r:
        return 0.0
    return T * S * (u_r - u) / (u_r - u_e) if zeta > 0 else T * S


@pytest.fixture(scope="module")
def pulled(tmp_path_factory):
    return run_two(tmp_path_factory.mktemp("pulled"))


def test_pulled_link_row_follows_the_closed_form_law(pulled):
    steps, rows, th = pulled
    nout = 500
    pull = steps <= nout
    kn, _ = stiffness()
    zeta = 2.0
    u = th["v_dx"] - D0
    u_e = T * S / kn
    u_r = (1 + zeta) * u_e
    assert u[pull].max() > u_r, "the pull must break the link"

    np.testing.assert_array_equal(rows["patom1"], 1)
    np.testing.assert_array_equal(rows["patom2"], 2)
    np.testing.assert_array_equal(rows["d0"], D0)
    np.testing.assert_allclose(rows["dist"], th["v_dx"], rtol=1e-14)
    np.testing.assert_allclose(rows["u"], u, rtol=0, atol=1e-14 * D0)
    expected_n = np.array([closed_form_n(x, zeta) for x in u[pull]])
    np.testing.assert_allclose(rows["n"][pull], expected_n, rtol=1e-9, atol=1e-9 * T * S)
    # a pure pull: no shear, up to the round-off of n = dx / D
    np.testing.assert_allclose(rows["fs"], 0.0, atol=1e-15 * T * S)

    # state 0 -> 1 -> 2 at u_e and u_r, never back
    eps = 1e-15
    state = rows["state"]
    assert np.all(state[pull & (u < u_e - eps)] == INTACT)
    assert np.all(state[pull & (u > u_e + eps) & (u < u_r - eps)] == SOFTENING)
    assert np.all(state[pull & (u > u_r + eps)] == BROKEN)
    assert np.all(np.diff(state) >= 0)
    assert np.all(state[~pull] == BROKEN)

    # T S fixed at onset; u_max follows the extension while softening, then stays
    onset = state >= SOFTENING
    np.testing.assert_array_equal(rows["strength"][~onset], 0.0)
    np.testing.assert_allclose(rows["strength"][onset], T * S, rtol=1e-12)
    np.testing.assert_array_equal(rows["umax"][~onset], 0.0)
    soft = state == SOFTENING
    np.testing.assert_allclose(rows["umax"][soft], u[soft], rtol=1e-9)
    broken = state == BROKEN
    first_broken = np.argmax(broken)
    assert u[first_broken] >= u_r - eps
    np.testing.assert_allclose(rows["umax"][broken], u[first_broken], rtol=1e-9)


def test_pushed_back_broken_link_row_is_compression_only(pulled):
    steps, rows, th = pulled
    back = steps > 500
    kn, _ = stiffness()
    D = th["v_dx"][back]
    assert (D < D0 - 1e-7).any(), "the push-back never reached compression"
    # D_ref = min(D0, Ra + Rb) = D0 here
    np.testing.assert_allclose(rows["n"][back], np.where(D < D0, kn * (D - D0), 0.0),
                               rtol=1e-9, atol=1e-12)


def test_damage_of_two_elements_is_zero_then_one(pulled):
    steps, rows, th = pulled
    broken = rows["state"] == BROKEN
    for name in ("v_dmg1", "v_dmg2"):
        np.testing.assert_array_equal(th[name], np.where(broken, 1.0, 0.0))


def test_sheared_link_row_accumulates_ks_times_slip_up_to_the_cap(tmp_path):
    # element 2 moves sideways: each step |Fs| grows by Ks dt |v_t|, |v_t| = vy D0 / D,
    # capped at c S - N tan(phi_i) with N = Kn (D - D0) (rotation keeps the magnitude)
    steps, rows, th = run_two(tmp_path, vx=0.0, vy=V, nout=2500, nback=0)
    kn, ks = stiffness()
    D = np.hypot(th["v_dx"], th["v_dy"])
    N = kn * (D - D0)
    cap = COHESION * S - N * math.tan(math.radians(PHI_I))
    expected = np.zeros(len(steps))
    for m in range(1, len(steps)):
        assert steps[m] == steps[m - 1] + 1
        expected[m] = min(expected[m - 1] + ks * DT * V * D0 / D[m], cap[m])
    assert (expected == cap).any() and (expected < cap).any(), "both regimes are tested"
    np.testing.assert_allclose(rows["fs"], expected, rtol=1e-9, atol=1e-12 * COHESION * S)
    # D - D0 ~ y^2 / (2 D0) comes out of a difference of nearly equal numbers
    np.testing.assert_allclose(rows["n"], N, rtol=1e-9, atol=4 * kn * np.spacing(D0))
    assert np.all(rows["state"] == INTACT)


def test_plugin_computes_give_the_same_rows(tmp_path):
    _, ref, _ = run_two(tmp_path / "builtin", nout=200, nback=0)
    _, rows, _ = run_two(tmp_path / "plugin", nout=200, nback=0, plugin=True)
    for name in ATTRIBUTES:
        np.testing.assert_array_equal(rows[name], ref[name])


# ---------------------------------------------------------------------------------------------
# damage/atom on a stretched block

CREATE = """region          box block -1 5 -1 5 -1 10
create_box      1 box
region          specimen block 0 4 0 4 0 8
create_atoms    1 region specimen
"""
assert CREATE in BLOCK
RUN = "run             ${nsteps}"
assert RUN in BLOCK
OUTPUT = """compute         ll all link/local patom1 patom2 state
compute         dmg all damage/atom
compute         dmginner inner damage/atom
variable        ininner atom gmask(inner)
dump            links all local ${nsteps} links.dump c_ll[*]
dump            damage all custom ${nsteps} damage.dump id v_ininner c_dmg c_dmginner
dump_modify     damage format float %.16g
"""
# create_atoms numbers atoms differently on different processor grids: runs that are compared
# start from one data file, so atom IDs are the same
FROM_DATA = BLOCK.replace(CREATE, "read_data       ${datafile}\n").replace(RUN, OUTPUT + RUN)
NSTEPS = 3000


@pytest.fixture(scope="module")
def datafile(tmp_path_factory):
    work = tmp_path_factory.mktemp("data")
    run_deck(BLOCK.replace(RUN, "write_data      block.data nocoeff"), work,
             variables={"potfile": POT})
    return work / "block.data"


def stretched(workdir, datafile, nprocs):
    run_deck(FROM_DATA, workdir, nprocs=nprocs,
             variables={"nsteps": NSTEPS, "potfile": POT, "datafile": datafile})
    links = read_dump(Path(workdir) / "links.dump")[-1]
    atoms = read_dump(Path(workdir) / "damage.dump")[-1]
    assert links["timestep"] == atoms["timestep"] == NSTEPS
    thermo = read_thermo(Path(workdir) / "log.lammps")[0]
    return link_columns(links, names=["patom1", "patom2", "state"]), sorted_by_id(atoms), thermo


@pytest.fixture(scope="module")
def stretched_serial(tmp_path_factory, datafile):
    return stretched(tmp_path_factory.mktemp("stretched"), datafile, 1)


def counted_damage(rows, ids):
    """(broken links)/(links) of each atom, counted from the link rows."""
    links, broken = Counter(), Counter()
    for a, b, state in zip(rows["patom1"].astype(int), rows["patom2"].astype(int),
                           rows["state"]):
        for atom in (a, b):
            links[atom] += 1
            broken[atom] += state == BROKEN
    nlinks = np.array([links[i] for i in ids], dtype=float)
    nbroken = np.array([broken[i] for i in ids], dtype=float)
    damage = np.divide(nbroken, nlinks, out=np.zeros_like(nlinks), where=nlinks > 0)
    return damage, nlinks


def test_damage_is_broken_over_initial_links_of_each_element(stretched_serial):
    rows, atoms, thermo = stretched_serial
    nbroken = thermo["c_links[3]"][-1]
    assert nbroken > 0, "the test must break links to mean anything"
    assert np.count_nonzero(rows["state"] == BROKEN) == nbroken
    assert len(rows["state"]) == thermo["c_links[1]"][-1]
    ids = atoms["id"].astype(int)
    damage, nlinks = counted_damage(rows, ids)
    np.testing.assert_allclose(atoms["c_dmg"], damage, rtol=1e-15, atol=0)
    # every broken link damages both of its elements
    assert np.sum(atoms["c_dmg"] * nlinks) == pytest.approx(2 * nbroken, rel=1e-12)
    assert 0 < atoms["c_dmg"].max() <= 1


def test_damage_of_a_group_is_zero_outside(stretched_serial):
    _, atoms, _ = stretched_serial
    inside = atoms["v_ininner"] == 1
    assert inside.any() and not inside.all()
    np.testing.assert_array_equal(atoms["c_dmginner"][~inside], 0.0)
    np.testing.assert_array_equal(atoms["c_dmginner"][inside], atoms["c_dmg"][inside])
    assert atoms["c_dmginner"][inside].max() > 0


def test_damage_and_link_rows_same_on_two_ranks(tmp_path, stretched_serial, datafile):
    rows, atoms, thermo = stretched(tmp_path, datafile, 2)
    ref_rows, ref_atoms, _ = stretched_serial
    np.testing.assert_array_equal(atoms["id"], ref_atoms["id"])
    np.testing.assert_array_equal(atoms["c_dmg"], ref_atoms["c_dmg"])
    state = dict(zip(pair_ids(rows), rows["state"]))
    ref_state = dict(zip(pair_ids(ref_rows), ref_rows["state"]))
    assert len(state) == len(rows["state"]), "a link appears on both ranks"
    assert state == ref_state
    damage, _ = counted_damage(rows, atoms["id"].astype(int))
    np.testing.assert_allclose(atoms["c_dmg"], damage, rtol=1e-15, atol=0)


# ---------------------------------------------------------------------------------------------
# contacts keyword and bad input

def test_contacts_yes_adds_only_contact_rows(tmp_path):
    deck = RANDOM.replace("compute llone all link/local d0",
                          "compute llone all link/local d0\n"
                          "compute llc all link/local patom1 patom2 state contacts yes")
    deck = deck.replace("run 0", "dump c all local 1 contacts.dump c_llc[*]\nrun 0")
    run_deck(deck, tmp_path, variables={"seed": 4711, "gamma": GAMMA, "potfile": POT})
    links = pair_ids(link_columns(read_dump(tmp_path / "links.dump")[-1]))
    rows = link_columns(read_dump(tmp_path / "contacts.dump")[-1], "llc",
                        ["patom1", "patom2", "state"])
    pairs = pair_ids(rows)
    is_contact = rows["state"] == CONTACT
    assert sorted(p for p, c in zip(pairs, is_contact) if not c) == sorted(links)
    assert not set(p for p, c in zip(pairs, is_contact) if c) & set(links)


BAD = """
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block 0 0.01 0 0.01 0 0.01
create_box 1 box
create_atoms 1 single 0.004 0.005 0.005
create_atoms 1 single 0.006 0.005 0.005
set atom * diameter 2e-3
set atom * density 2500
{pair}
{compute}
dump d all custom 1 d.dump id c_c
run 0
"""
CONCRETE = ("pair_style concrete gamma 1.5\npair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 "
            "T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2")
NO_CONCRETE = "pair_style zero 0.01\npair_coeff * *"


@pytest.mark.parametrize("pair, compute, message", [
    (CONCRETE, "compute c all link/local patom1 speed", "unknown attribute 'speed'"),
    (CONCRETE, "compute c all link/local", "Illegal compute link/local command: missing"),
    (CONCRETE, "compute c all link/local patom1 contacts maybe", "boolean parameter"),
    (CONCRETE, "compute c all damage/atom 3", "Compute damage/atom takes no arguments"),
    (NO_CONCRETE, "compute c all damage/atom", "Compute damage/atom requires pair_style concrete"),
    (NO_CONCRETE, "compute c all link/local patom1",
     "Compute link/local requires pair_style concrete"),
], ids=["attribute", "none", "contacts", "damage-args", "damage-pair", "link-pair"])
def test_bad_compute_input_is_named(tmp_path, pair, compute, message):
    deck = BAD.format(pair=pair, compute=compute)
    if "link/local" in compute:
        deck = deck.replace("dump d all custom 1 d.dump id c_c", "dump d all local 1 d.dump c_c")
    with pytest.raises(LammpsError) as err:
        run_deck(deck, tmp_path)
    assert message in err.value.log
