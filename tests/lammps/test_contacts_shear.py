"""Contacts and shear of two elements driven by fix move (SPEC Sections 3 and 4).

Every expected value is computed here from the closed form: Kn, Ks from the macro-micro
relations, the caps c S + Fn tan(phi_i) of a link and Fn tan(phi_c) of a contact, and the
reference distance Ra + Rb of a contact between elements that were never linked.
"""

import math

import numpy as np

from concretedem.lammpsio import read_thermo
from closed_form import link_stiffness
from lmprun import run_deck

T, C, PHI_I, PHI_C, ZETA = 2.8e6, 10e6, 30.0, 20.0, 2.0
RA, RB = 1.0e-3, 0.8e-3
DT = 1e-7


def stiffness(dref):
    return link_stiffness(RA, RB, dref)


HEAD = """
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -0.01 0.02 -0.01 0.01 -0.01 0.01
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single ${d} 0 0
set atom 1 diameter 2.0e-3
set atom 2 diameter 1.6e-3
set atom * density 2500
pair_style concrete gamma 1.5 ${extra}
pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2
neighbor 0.5e-3 bin
neigh_modify every 1 delay 0 check yes
timestep 1e-7
group two id 2
compute links all pair concrete
variable dx equal x[2]-x[1]
variable dy equal y[2]-y[1]
variable dz equal z[2]-z[1]
variable f1x equal fx[1]
variable f1y equal fy[1]
variable f1z equal fz[1]
thermo_style custom step v_dx v_dy v_dz v_f1x v_f1y v_f1z c_links[1] c_links[3] c_links[5]
thermo_modify format float %.17g
thermo 1
"""


def normal_and_shear(run):
    """Normal force N (positive in tension) and shear force on b from the force on a.

    The force on a is N n - Fs (the force on b is -N n + Fs).
    """
    d = np.column_stack([run["v_dx"], run["v_dy"], run["v_dz"]])
    D = np.linalg.norm(d, axis=1)
    n = d / D[:, None]
    fa = np.column_stack([run["v_f1x"], run["v_f1y"], run["v_f1z"]])
    N = np.einsum("ij,ij->i", fa, n)
    Fs = N[:, None] * n - fa
    return D, n, N, Fs


def test_never_linked_pair_is_a_compression_only_contact(tmp_path):
    deck = HEAD + """
fix mv two move linear -0.1 0 0
run 300
unfix mv
fix mv two move linear 0.1 0 0
run 400
"""
    rsum = RA + RB
    run_deck(deck, tmp_path, variables={"d": rsum + 1e-6, "extra": "links off"})
    approach, retreat = read_thermo(tmp_path / "log.lammps")
    kn, _ = stiffness(rsum)    # D_ref = Ra + Rb for a pair that was never linked
    for run in (approach, retreat):
        D = run["v_dx"]
        expected = np.where(D < rsum, kn * (D - rsum), 0.0)
        np.testing.assert_allclose(run["v_f1x"], expected, rtol=1e-9, atol=1e-9)
        np.testing.assert_array_equal(run["c_links[5]"], (D < rsum).astype(float))
        assert np.all(run["c_links[1]"] == 0)    # links off: no link is ever created
    assert approach["v_dx"].min() < rsum - 1e-6, "the pair never touched"
    assert retreat["v_dx"][-1] > rsum, "the pair never separated again"


def test_contact_friction_is_capped_at_fn_tan_phi_c(tmp_path):
    # press to an overlap, then slide sideways: elastic shear Ks * slip, then Coulomb
    rsum = RA + RB
    deck = HEAD + """
fix mv two move linear -0.02 0 0
run 100
unfix mv
fix mv two move linear 0 0.02 0
run 400
"""
    run_deck(deck, tmp_path, variables={"d": rsum + 1e-7, "extra": "links off"})
    _, slide = read_thermo(tmp_path / "log.lammps")
    D, n, N, Fs = normal_and_shear(slide)
    assert np.all(N < 0)    # in compression all along
    _, ks = stiffness(rsum)
    mag = np.linalg.norm(Fs, axis=1)
    cap = -N * math.tan(math.radians(PHI_C))
    assert np.all(mag <= cap * (1 + 1e-9))
    # first steps: elastic, |Fs| = Ks x slip (slip 0.02 m/s x dt per step after the setup
    # row, small rotation)
    slip = 0.02 * DT * np.arange(len(mag))
    early = slip * ks < 0.5 * cap
    assert early.sum() > 5
    np.testing.assert_allclose(mag[early], ks * slip[early], rtol=2e-3)
    # then sliding on the Coulomb cap
    late = slice(len(mag) // 2, None)
    np.testing.assert_allclose(mag[late], cap[late], rtol=1e-9)
    # the shear force opposes the sliding of b (+y) and stays in the tangent plane
    assert np.all(Fs[1:, 1] < 0)
    np.testing.assert_allclose(np.einsum("ij,ij->i", Fs, n), 0.0, atol=1e-9 * mag.max())


def test_link_shear_cap_under_compression_then_contact_cap_after_rupture(tmp_path):
    d0 = 0.99 * (RA + RB)    # an overlapping link, as in compacted packings: D_ref = D0
    deck = HEAD + """
fix mv two move linear -0.01 0 0
run 100
unfix mv
fix mv two move linear 0 0.02 0
run 1500
unfix mv
fix mv two move linear 0.1 0 0
run 100
unfix mv
fix mv two move linear -0.1 0 0
run 150
unfix mv
fix mv two move linear 0 0.02 0
run 600
"""
    run_deck(deck, tmp_path, variables={"d": d0, "extra": ""})
    _, shear1, _, _, shear2 = read_thermo(tmp_path / "log.lammps")

    # linked, compressed: the cap is c S + Fn tan(phi_i), Fn = -N
    _, _, N, Fs = normal_and_shear(shear1)
    assert np.all(shear1["c_links[3]"] == 0)
    S = math.pi * min(RA, RB) ** 2
    cap = C * S - N * math.tan(math.radians(PHI_I))
    mag = np.linalg.norm(Fs, axis=1)
    assert np.all(N < 0)
    assert np.all(mag <= cap * (1 + 1e-9))
    np.testing.assert_allclose(mag[-100:], cap[-100:], rtol=1e-9)
    # the cap is above the cohesion-only value because of the compression
    assert cap[-1] > C * S * 1.01

    # broken, pushed back into compression: contact with D_ref = min(D0, Ra + Rb)
    assert np.all(shear2["c_links[3]"] == 1)
    D, _, N, Fs = normal_and_shear(shear2)
    dref = min(d0, RA + RB)
    kn, _ = stiffness(dref)
    np.testing.assert_allclose(N, np.where(D < dref, kn * (D - dref), 0.0), rtol=1e-9, atol=1e-9)
    touching = N < 0
    assert touching.sum() > 100
    mag = np.linalg.norm(Fs, axis=1)
    cap = -N * math.tan(math.radians(PHI_C))
    assert np.all(mag[touching] <= cap[touching] * (1 + 1e-9))
    sliding = np.flatnonzero(touching)[-100:]
    np.testing.assert_allclose(mag[sliding], cap[sliding], rtol=1e-9)


def test_shear_force_stays_tangent_under_rigid_rotation(tmp_path):
    """With rotation yes, a pair turned rigidly (spins equal to the orbit rate) keeps its
    shear force: same magnitude, in the tangent plane, turned with the pair."""
    d0 = 1.2 * (RA + RB)
    deck = HEAD + """
fix mv two move linear 0 0.01 0
run 300
unfix mv
variable period equal 4*1500*1e-7
fix rot all move rotate 0 0 0 0 0 1 ${period}
run 1500
"""
    run_deck(deck, tmp_path, variables={"d": d0, "extra": "rotation yes"})
    shear, rot = read_thermo(tmp_path / "log.lammps")
    _, n0, _, Fs0 = normal_and_shear(shear)
    _, n, N, Fs = normal_and_shear(rot)
    mag0 = np.linalg.norm(Fs0[-1])
    assert mag0 > 1.0    # a real shear force was built up
    mag = np.linalg.norm(Fs, axis=1)
    np.testing.assert_allclose(mag, mag0, rtol=1e-9)
    np.testing.assert_allclose(np.einsum("ij,ij->i", Fs, n), 0.0, atol=1e-9 * mag0)
    # a quarter turn about z: the normal and the shear force (from -y to about +x) turned
    quarter = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    assert Fs0[-1, 1] < -0.99 * mag0
    np.testing.assert_allclose(n[-1], quarter @ n0[-1], atol=1e-9)
    np.testing.assert_allclose(Fs[-1] / mag0, quarter @ Fs0[-1] / mag0, atol=2e-3)
    # the normal force does not change under a rigid rotation
    np.testing.assert_allclose(N, N[0], rtol=1e-6, atol=1e-9)


def test_rotation_yes_gives_torques_of_the_shear_force(tmp_path):
    d0 = 1.2 * (RA + RB)
    deck = HEAD + """
fix mv two move linear 0 0.01 0.005
dump tq all custom 1 tq.dump id x y z fx fy fz tqx tqy tqz
dump_modify tq format float %.17g
run 200
"""
    run_deck(deck, tmp_path, variables={"d": d0, "extra": "rotation yes"})
    from concretedem.lammpsio import read_dump, sorted_by_id
    frame = sorted_by_id(read_dump(tmp_path / "tq.dump")[-1])
    x = np.column_stack([frame["x"], frame["y"], frame["z"]])
    f = np.column_stack([frame["fx"], frame["fy"], frame["fz"]])
    tq = np.column_stack([frame["tqx"], frame["tqy"], frame["tqz"]])
    d = x[1] - x[0]
    D = np.linalg.norm(d)
    n = d / D
    N = f[0] @ n
    Fs = N * n - f[0]
    assert np.linalg.norm(Fs) > 0.1
    la = D * RA / (RA + RB)
    lb = D - la
    np.testing.assert_allclose(tq[0], -la * np.cross(n, Fs), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(tq[1], -lb * np.cross(n, Fs), rtol=1e-9, atol=1e-12)
    # no net force, and the torques balance the moment of the pair of forces
    np.testing.assert_allclose(f[0] + f[1], 0.0, atol=1e-12)
    moment = np.cross(x[0], f[0]) + np.cross(x[1], f[1]) + tq[0] + tq[1]
    np.testing.assert_allclose(moment, 0.0, atol=1e-12)


def test_link_stiffnesses_are_the_closed_form_for_unequal_radii(tmp_path):
    """Kn = E S (alpha + r) / (D0 (beta + chi r)), Ks = r Kn, S = pi min(Ra, Rb)^2, for a link
    created at D0 = 1.3 (Ra + Rb): a small extension, then a small sideways slip."""
    d0 = 1.3 * (RA + RB)
    deck = HEAD + """
fix mv two move linear 0.001 0 0
run 20
unfix mv
fix mv two move linear 0 0.001 0
run 20
"""
    run_deck(deck, tmp_path, variables={"d": d0, "extra": ""})
    pull, slide = read_thermo(tmp_path / "log.lammps")
    kn, ks = stiffness(d0)
    u = pull["v_dx"] - d0
    np.testing.assert_allclose(pull["v_f1x"], kn * u, rtol=1e-9, atol=1e-12)
    assert u[-1] > 1e-9
    _, _, N, Fs = normal_and_shear(slide)
    slip = 0.001 * DT * np.arange(len(N))    # the setup row has no increment
    np.testing.assert_allclose(np.linalg.norm(Fs, axis=1), ks * slip, rtol=1e-6, atol=1e-12)
