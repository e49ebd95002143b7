"""examples/calibration/in.triaxial and in.dynamic (cdem triaxial, cdem dynamic) on a small
FCC cylinder, against closed forms of an elastic solid whose E and nu the unconfined test of
the same cylinder measures:

- the membrane's total force is p times the current lateral area (the deck's own check);
- under the hydrostatic stage the axial stress reaches the lateral pressure and the lateral
  strain the axial one, p (1 - 2 nu) / E (a cubic lattice loaded along a cube axis is isotropic
  under a hydrostatic pressure);
- at a held pressure the axial stage has the unconfined moduli: d(sigma1 - sigma3)/d eps1 = E,
  d eps_lat / d eps1 = -nu;
- the homogeneous dynamic test with the lateral velocity field of uniaxial stress rises as
  E edot t (sigma = E eps);
- a dynamic test with rupture gives the same peak, the same links broken on 1 and 2 ranks;
- impossible input stops with a message: a tensile pressure, a rate outside the range, a
  specimen that is not a cylinder about z.
"""


import numpy as np
import pytest

from concretedem.dynamic import read_dynamic_curve, run_dynamic
from concretedem.triaxial import read_triaxial_curve, run_triaxial
from lmprun import run_deck

A = 2.8284271247461903e-3    # FCC lattice constant: nearest neighbours 2 mm apart
R = 1e-3
PREP = f"""
units si
atom_style sphere
atom_modify map array
lattice fcc {A!r}
region box block -6 6 -6 6 -1 12
create_box 1 box
region s cylinder z 0 0 4.0 0 10
create_atoms 1 region s
set type 1 diameter {2 * R!r}
set type 1 density 3378
write_data cylinder.data nocoeff
region b block 0 3 0 3 0 10
delete_atoms region s
create_atoms 1 region b
set type 1 diameter {2 * R!r}
set type 1 density 3378
write_data block.data nocoeff
"""
ELASTIC = "E 30e9\nnu 0.05\nalpha 3\nbeta 5\nchi 8\nT 1e15\nc 1e15\nphi_i 30\nphi_c 20\nzeta 3\n"
BREAKING = ELASTIC.replace("T 1e15", "T 2e6").replace("c 1e15", "c 6e6")


def geometry(datafile):
    """(length, radius) of a cylinder of elements of radius R about the z axis: the centres'
    extent plus one radius at each end, their largest distance from the axis plus one."""
    rows = [line.split() for line in datafile.read_text().split("Atoms # sphere")[1]
            .split("Velocities")[0].strip().splitlines()]
    xyz = np.array([[float(w) for w in r[4:7]] for r in rows])
    reach = np.hypot(xyz[:, 0] - xyz[:, 0].mean(), xyz[:, 1] - xyz[:, 1].mean()).max()
    return float(np.ptp(xyz[:, 2]) + 2 * R), float(reach + R)


@pytest.fixture(scope="module")
def cylinder(tmp_path_factory):
    work = tmp_path_factory.mktemp("material")
    run_deck(PREP, work)
    (work / "elastic.concrete").write_text(ELASTIC)
    (work / "breaking.concrete").write_text(BREAKING)
    length, radius = geometry(work / "cylinder.data")
    return work, length, radius


def fit(x, y):
    return float(np.polyfit(x, y, 1)[0])


@pytest.fixture(scope="module")
def moduli(cylinder):
    """E and nu of the cylinder from the unconfined test (pressure 0)."""
    work, length, radius = cylinder
    _, curve = run_triaxial(work / "cylinder.data", length, radius, work / "elastic.concrete",
                            work / "p0", 0.0, 30e9, 0.05, strain_rate=2.0, max_strain=3e-4,
                            stop_fraction=0)
    c = read_triaxial_curve(curve)
    keep = c["v_strain_platens"] > 1.5e-4    # past the ramp
    E = fit(c["v_strain_gauge"][keep], c["v_sigma1"][keep])
    nu = fit(c["v_strain_gauge"][keep], c["v_lateral_strain"][keep])    # expansion
    # the same modulus over the platens' gauge (the strain of the dynamic test)
    E_platens = fit(c["v_strain_platens"][keep], c["v_sigma1"][keep])
    assert 10e9 < E < 60e9 and 0.0 < nu < 0.4
    return E, nu, E_platens


def test_confined_elastic_cylinder_follows_the_closed_forms(cylinder, moduli):
    work, length, radius = cylinder
    E, nu, _ = moduli
    p = 5e6
    result, curve = run_triaxial(work / "cylinder.data", length, radius,
                                 work / "elastic.concrete", work / "p5", p, E, nu,
                                 strain_rate=2.0, max_strain=3e-4, stop_fraction=0)
    c = read_triaxial_curve(curve)
    assert np.asarray(c["v_membrane_check"]) == pytest.approx(1.0, abs=1e-9)
    eps_h = p * (1 - 2 * nu) / E
    # the last row of the hydrostatic stage, at the pressure p_h reached there
    p_h = result.hydrostatic_p
    assert 0.5 * p < p_h <= p
    print(f"E {E:.4g} Pa, nu {nu:.4f}; hydrostatic: sigma1 / p = "
          f"{result.hydrostatic_sigma1 / p_h:.4f}, lateral / eps_h = "
          f"{-result.hydrostatic_lateral / (eps_h * p_h / p):.4f}")
    # within 6 % on this cylinder of 8 elements across (0.5 % on examples/specimens/spalling.data
    # with spalling-42.concrete at 4.2 MPa)
    assert result.hydrostatic_sigma1 == pytest.approx(p_h, rel=0.06)
    assert -result.hydrostatic_lateral == pytest.approx(eps_h * p_h / p, rel=0.06)
    axial = (np.asarray(c["v_stage"]) > 0.5) & (c["v_strain_platens"] > eps_h + 1.5e-4)
    dev = c["v_sigma1"][axial] - c["v_p"][axial]
    assert fit(c["v_strain_gauge"][axial], dev) == pytest.approx(E, rel=0.02)
    assert fit(c["v_strain_gauge"][axial], c["v_lateral_strain"][axial]) == \
        pytest.approx(nu, rel=0.05)


def test_homogeneous_dynamic_test_rises_as_E_edot_t(cylinder, moduli):
    work, length, radius = cylinder
    E, nu, E_platens = moduli
    _, curve = run_dynamic(work / "cylinder.data", length, radius, work / "elastic.concrete",
                           work / "dyn-elastic", mode="tension", edot=100.0, nu_field=nu,
                           max_strain=2e-4, stop_fraction=0)
    c = read_dynamic_curve(curve)
    slope = fit(c["v_strain"], c["v_stress"])
    print(f"dynamic: stress / strain {slope:.4g} Pa against E {E_platens:.4g} Pa (quasi-static, "
          f"the same gauge; {E:.4g} Pa over the inner gauge)")
    assert slope == pytest.approx(E_platens, rel=0.02)
    # the strain is the end layers' and grows as edot t from the first step
    assert np.asarray(c["v_strain"]) == pytest.approx(100.0 * np.asarray(c["v_t"]), rel=1e-9,
                                                      abs=1e-12)


def test_dynamic_rupture_is_the_same_on_one_and_two_ranks(cylinder):
    work, length, radius = cylinder
    results = []
    for nprocs in (1, 2):
        r, _ = run_dynamic(work / "cylinder.data", length, radius, work / "breaking.concrete",
                           work / f"dyn-np{nprocs}", mode="tension", edot=50.0,
                           max_strain=1.5e-3, nprocs=nprocs)
        results.append(r)
    one, two = results
    print(f"peak {one.peak:.6g} / {two.peak:.6g} Pa, broken {one.broken} / {two.broken}")
    assert one.broken > 0
    assert two.peak == pytest.approx(one.peak, rel=1e-9)
    assert two.strain_at_peak == one.strain_at_peak
    assert two.broken == one.broken and two.softening == one.softening


def deck_fails(func, message):
    with pytest.raises(RuntimeError, match=message):
        func()


def test_impossible_input_stops_the_decks_with_a_message(cylinder):
    work, length, radius = cylinder
    data, pot = work / "cylinder.data", work / "elastic.concrete"
    from concretedem.uniaxial import run_lammps
    from concretedem.triaxial import DECK as TRIAXIAL
    from concretedem.dynamic import DECK as DYNAMIC
    common = {"datafile": data, "length": length, "radius": radius, "potential": pot}
    with pytest.raises(RuntimeError, match="pressure = -1e6 Pa must be >= 0"):
        run_lammps(TRIAXIAL, {**common, "pressure": "-1e6", "E": "30e9"}, work)
    with pytest.raises(RuntimeError, match="needs the assembly E"):
        run_lammps(TRIAXIAL, {**common, "pressure": "1e6"}, work)
    with pytest.raises(RuntimeError, match="edot = 5000 1/s lies outside the range"):
        run_lammps(DYNAMIC, {**common, "edot": "5000"}, work)
    # the block: its corners reach beyond the radius of its half width
    block = {**common, "datafile": work / "block.data", "radius": 1.5 * A + R,
             "length": 10 * A + 2 * R}
    with pytest.raises(RuntimeError, match="not a cylinder of radius"):
        run_lammps(DYNAMIC, {**block, "edot": "10"}, work)
    with pytest.raises(RuntimeError, match="not a specimen of length"):
        run_lammps(TRIAXIAL, {**common, "length": 2 * length}, work)
