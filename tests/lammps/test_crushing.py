"""Crushing (crush_strength C, doc/pair_concrete.md) on a two-element link, against closed
forms: compressed past C S the link's force stays at the yield force while it compacts, it
unloads elastically from the compacted rest length, its tensile strength is then reached at
u - u_p = u_e, and the energy of the compaction, C S |u_p|, is counted as damage energy."""

import math

import numpy as np
import pytest

from closed_form import TWO_ELEMENTS, link_stiffness
from concretedem.lammpsio import read_thermo
from lmprun import LammpsError, run_deck

R = 1.0e-3
D0 = 2.0 * R
S = math.pi * R ** 2
KN = link_stiffness(R, R, D0, alpha=3.0, beta=2.0, chi=1.0)[0]
C, T = 30e6, 2.8e6
U_C, U_E = C * S / KN, T * S / KN

DECK = TWO_ELEMENTS + """pair_style concrete gamma 1.5
pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2 &
           crush_strength 30e6 ${hardening}
neighbor 0.5e-3 bin
timestep ${dt}
group two id 2
variable vx equal "v_v0 * ternary(step <= v_n1, -1.0, 1.0)"
fix mv two move variable NULL NULL NULL v_vx NULL NULL
compute links all pair concrete
compute n all link/local n
compute N all reduce sum c_n inputs local
variable dx equal x[2]-x[1]
thermo_style custom step v_dx c_N c_links[3] c_links[4] c_links[5] c_links[7]
thermo_modify format float %.16g
thermo 1
run ${n}
"""


def run(tmp_path, hardening="", beyond=1.5):
    """Compressed to u = -3 u_c, then pulled to u - u_p = beyond u_e."""
    dt, v0 = 1e-9, 0.05
    n1 = int(round(3.0 * U_C / (v0 * dt)))          # compressed to u = -3 u_c
    n = n1 + int(round((2.0 * U_C + beyond * U_E) / (v0 * dt)))
    run_deck(DECK, tmp_path, variables={"d0": D0, "dt": dt, "v0": v0, "n1": n1, "n": n,
                                        "hardening": hardening})
    (r,) = read_thermo(tmp_path / "log.lammps")
    return r, n1


def test_a_crushed_link_yields_compacts_and_unloads_from_its_compacted_length(tmp_path):
    r, n1 = run(tmp_path)
    u = r["v_dx"] - D0
    N = r["c_N"]
    # elastic up to the yield force, then the force stays at -C S
    elastic = u > -0.999 * U_C
    np.testing.assert_allclose(N[elastic & (np.arange(len(u)) <= n1)],
                               KN * u[elastic & (np.arange(len(u)) <= n1)], rtol=1e-9, atol=1e-9)
    flowing = (u < -1.01 * U_C) & (np.arange(len(u)) <= n1)
    np.testing.assert_allclose(N[flowing], -C * S, rtol=1e-9)
    # the compaction at the turn: u_p = u_turn + u_c; the plastic work C S |u_p|
    u_p = u[n1] + U_C
    assert u_p == pytest.approx(-2.0 * U_C, rel=1e-3)
    assert r["c_links[7]"][n1] == pytest.approx(C * S * -u_p, rel=1e-6)
    # unloading and tension from the compacted rest length, elastic with Kn
    back = (np.arange(len(u)) > n1 + 2) & (r["c_links[4]"] == 0) & (r["c_links[3]"] == 0)
    np.testing.assert_allclose(N[back], KN * (u[back] - u_p), rtol=1e-6, atol=1e-6 * C * S)
    # the tensile strength at u - u_p = u_e: onset between two steps there
    onset = int(np.argmax(r["c_links[4]"] > 0))
    assert onset > n1
    assert u[onset - 1] - u_p < U_E <= u[onset] - u_p + 1e-15
    # no energy dissipated while it unloads
    assert r["c_links[7]"][onset - 1] == pytest.approx(r["c_links[7]"][n1], rel=1e-9)


def test_a_crushed_link_broken_in_tension_leaves_its_elements_apart(tmp_path):
    """Pulled from its compacted length past its rupture (zeta 2: u - u_p = u_r = 3 u_e), the
    link breaks with its elements still 2 u_c - 3 u_e closer than D0: the contact that takes over
    starts from the compacted rest length, so it carries no force (from D0 it would push
    them apart with Kn (D - D0), about -18 T S, and create energy)."""
    r, n1 = run(tmp_path, beyond=4.0)
    u = r["v_dx"] - D0
    broken = int(np.argmax(r["c_links[3]"] > 0))
    assert broken > n1 and r["c_links[3]"][-1] == 1
    u_p = u[n1] + U_C
    assert u[broken] - u_p == pytest.approx(3.0 * U_E, rel=1e-3)
    assert u[broken] < -U_C
    assert np.all(r["c_N"][broken:] == 0.0) and np.all(r["c_links[5]"][broken:] == 0)
    # what the link dissipated: the plastic work and the area of its softening, 0.5 T S u_r
    assert r["c_links[7]"][-1] == pytest.approx(C * S * -u_p + 1.5 * T * S * U_E, rel=1e-3)


def test_hardening_raises_the_yield_force_with_the_compaction(tmp_path):
    r, n1 = run(tmp_path, "crush_hardening 0.5")
    u = r["v_dx"] - D0
    # u_p = (u + u_c) / (1 + h); N = Kn (u - u_p) = -(C S - h Kn u_p)
    u_p = (u[n1] + U_C) / 1.5
    assert r["c_N"][n1] == pytest.approx(-(C * S - 0.5 * KN * u_p), rel=1e-6)
    assert r["c_links[7]"][n1] == pytest.approx(-u_p * (C * S + 0.5 * (-0.5 * KN * u_p)),
                                                rel=1e-6)


SHEAR_DECK = TWO_ELEMENTS + """pair_style concrete gamma 1.5 shear_rupture yes
pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2 &
           crush_strength 30e6
neighbor 0.5e-3 bin
timestep ${dt}
group two id 2
variable vx equal "ternary(step <= v_n1, -v_v0, 0.0)"
variable vy equal "ternary(step > v_n1, v_v0, 0.0)"
fix mv two move variable NULL NULL NULL v_vx v_vy NULL
compute links all pair concrete
compute n all link/local n
compute N all reduce sum c_n inputs local
variable D equal sqrt((x[2]-x[1])^2+(y[2]-y[1])^2)
thermo_style custom step v_D c_N c_links[3] c_links[5] c_links[7]
thermo_modify format float %.16g
thermo 1
run ${n}
"""


def test_a_crushed_link_that_breaks_in_shear_hands_its_force_over_to_the_contact(tmp_path):
    """Compressed to u = -3 u_c (compaction u_p = -2 u_c), then sheared at the yield force
    until its cap c S + C S tan(phi_i) breaks it: the contact that takes over starts from the
    compacted rest length D0 + u_p, so its force is the link's -C S (not Kn (D - D0) = -3 C S,
    which would create 0.5 Kn (9 - 1) u_c^2 at the hand-over), and the damage energy grows by
    the shear spring's energy 0.5 cap^2 / Ks only."""
    dt, v0 = 1e-9, 0.05
    ks = link_stiffness(R, R, D0, alpha=3.0, beta=2.0, chi=1.0)[1]
    cap = 10e6 * S + C * S * math.tan(math.radians(30.0))
    n1 = int(round(3.0 * U_C / (v0 * dt)))
    n = n1 + int(round(1.5 * cap / ks / (v0 * dt)))
    run_deck(SHEAR_DECK, tmp_path, variables={"d0": D0, "dt": dt, "v0": v0, "n1": n1, "n": n})
    (r,) = read_thermo(tmp_path / "log.lammps")
    broken = int(np.argmax(r["c_links[3]"] > 0))
    assert broken > n1 and r["c_links[3]"][-1] == 1 and r["c_links[5]"][broken] == 1
    u_p = r["v_D"][n1] - D0 + U_C
    assert u_p == pytest.approx(-2.0 * U_C, rel=1e-3)
    # the link's force before, the contact's after: Kn (D - D0 - u_p), about -C S
    for step in (broken - 1, broken, broken + 1):
        assert r["c_N"][step] == pytest.approx(KN * (r["v_D"][step] - D0 - u_p), rel=1e-6)
        # (the sideways displacement lengthens D a little: the link unloads by 0.3 %)
        assert r["c_N"][step] == pytest.approx(-C * S, rel=1e-2)
    released = r["c_links[7]"][broken] - r["c_links[7]"][broken - 1]
    assert released == pytest.approx(0.5 * cap ** 2 / ks, rel=2e-2)


@pytest.mark.parametrize("coeffs, message", [
    ("crush_strength -1", "crush_strength = -1 must be >= 0"),
    ("crush_hardening 1", "crush_hardening = 1 without crush_strength"),
])
def test_impossible_crushing_values_stop_with_a_message(tmp_path, coeffs, message):
    deck = TWO_ELEMENTS + f"""pair_style concrete gamma 1.5
pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2 {coeffs}
"""
    with pytest.raises(LammpsError) as err:
        run_deck(deck, tmp_path, variables={"d0": D0})
    assert message in err.value.log
