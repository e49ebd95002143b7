"""Rolling and twisting resistance (options of the link law beyond the paper, SPEC Section 3
"compression like concrete"), on two elements, against closed forms written here from the
doc's text: K = beta Ks R^2 with R = Ra Rb / (Ra + Rb), a moment capped at eta R F_cap; their
state across a restart and on two ranks; the errors of these options and of slip softening
(whose closed forms are in test_law_options.py)."""

import math

import numpy as np
import pytest

from concretedem.lammpsio import read_thermo
from closed_form import TWO_ELEMENTS, link_stiffness
from lmprun import LammpsError, run_deck

C = 10e6                                # the cohesion of the decks (Pa)
R = 1e-3
S = math.pi * R ** 2
RM = R * R / (2 * R)                    # the moments' radius Ra Rb / (Ra + Rb)
MASS = 2500 * 4.0 / 3.0 * math.pi * R ** 3
INERTIA = 0.4 * MASS * R ** 2
KS = link_stiffness(R, R, 2 * R)[1]
W0 = 50.0                               # rad/s

SPIN_DECK = TWO_ELEMENTS + """pair_style concrete gamma 1.5 rotation yes
pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2 &
  LAW
neighbor 0.5e-3 bin
timestep ${dt}
compute om all property/atom omegax omegay omegaz
group first id 1
group second id 2
compute w1 first reduce sum c_om[1] c_om[2] c_om[3]
compute w2 second reduce sum c_om[1] c_om[2] c_om[3]
thermo_style custom step c_w1[1] c_w1[3] c_w2[1] c_w2[3]
thermo_modify format float %.16g
thermo 1
set atom 1 omega ${wx1} 0 ${wz1}
set atom 2 omega ${wx2} 0 ${wz2}
fix nve all nve/sphere
"""


# on two ranks: a cut between the elements (at x = 0 and 2 mm in a box from -10 to 20 mm)
SPLIT = "balance 1.0 x 0.36\n"


def spin_run(tmp_path, law, axis, steps, dt, nprocs=1, restart_at=None):
    """Two linked elements spun against each other about x (along the link: twisting) or z
    (across it: rolling, which moves no contact point for equal radii); returns the steps
    and the spins of atoms 1 and 2 about that axis. On two ranks each element has its own."""
    w = {"wx1": 0.0, "wx2": 0.0, "wz1": 0.0, "wz2": 0.0}
    w[f"w{axis}1"], w[f"w{axis}2"] = -W0, W0
    split = SPLIT if nprocs == 2 else ""
    deck = SPIN_DECK.replace("LAW", law).replace("create_box", "processors 2 1 1\ncreate_box"
                                                 if nprocs == 2 else "create_box") + split
    if restart_at is None:
        deck += f"run {steps}\n"
    else:
        deck += (f"run {restart_at}\nwrite_restart spin.restart\nclear\n"
                 f"read_restart spin.restart\n{split}"
                 "pair_style concrete gamma 1.5 rotation yes\n"
                 "pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 "
                 f"phi_c 20 zeta 2 {law}\nneighbor 0.5e-3 bin\ntimestep ${{dt}}\n"
                 "compute om all property/atom omegax omegay omegaz\n"
                 "compute w1 first reduce sum c_om[1] c_om[2] c_om[3]\n"
                 "compute w2 second reduce sum c_om[1] c_om[2] c_om[3]\n"
                 "thermo_style custom step c_w1[1] c_w1[3] c_w2[1] c_w2[3]\n"
                 "thermo_modify format float %.16g\nthermo 1\nfix nve all nve/sphere\n"
                 f"run {steps - restart_at}\n")
    run_deck(deck, tmp_path, nprocs=nprocs, variables=dict(w, d0=2 * R, dt=dt))
    blocks = read_thermo(tmp_path / "log.lammps")
    col = 1 if axis == "x" else 2
    key1, key2 = f"c_w1[{1 if col == 1 else 3}]", f"c_w2[{1 if col == 1 else 3}]"
    step = np.concatenate([b["Step"] for b in blocks])
    w1 = np.concatenate([b[key1] for b in blocks])
    w2 = np.concatenate([b[key2] for b in blocks])
    return step, w1, w2


@pytest.mark.parametrize("kind, axis", [("twisting", "x"), ("rolling", "z")])
def test_an_elastic_moment_makes_a_rotational_oscillator(tmp_path, kind, axis):
    """Spins -w0 and +w0: the relative angle obeys theta'' = -2 K theta / I with
    K = beta Ks R^2, so each spin is w0 cos(Omega t), Omega = sqrt(2 K / I); the two spins
    stay opposite (the moments are a couple: no net torque)."""
    beta = 0.5
    law = f"{kind}_beta {beta} {kind}_eta 1000"
    omega = math.sqrt(2 * beta * KS * RM ** 2 / INERTIA)
    period = 2 * math.pi / omega
    dt = period / 2000
    step, w1, w2 = spin_run(tmp_path, law, axis, 2000, dt)
    t = step * dt
    np.testing.assert_allclose(w2, W0 * np.cos(omega * t), atol=2e-3 * W0)
    np.testing.assert_allclose(w1 + w2, 0.0, atol=1e-9 * W0)


@pytest.mark.parametrize("kind, axis", [("twisting", "x"), ("rolling", "z")])
def test_a_moment_at_its_cap_decelerates_the_spins_uniformly(tmp_path, kind, axis):
    """With eta small the moment reaches eta R F_cap at once (its elastic rise takes 0.2 % of
    the time the spins would need to stop); F_cap of an intact link without normal force is
    c S. The spins then fall at the constant rate eta R c S / I."""
    eta = 0.001
    law = f"{kind}_beta 1 {kind}_eta {eta}"
    m_cap = eta * RM * C * S
    stop = INERTIA * W0 / m_cap           # the spins would stop after this time
    dt = stop / 4000
    step, w1, w2 = spin_run(tmp_path, law, axis, 2000, dt)
    t = step * dt
    late = t > 0.05 * stop                 # past the short elastic rise
    slope = np.polyfit(t[late], w2[late], 1)[0]
    assert slope == pytest.approx(-m_cap / INERTIA, rel=1e-6)
    np.testing.assert_allclose(w1 + w2, 0.0, atol=1e-9 * W0)


@pytest.mark.parametrize("nprocs", [1, 2])
def test_moments_survive_a_restart_and_two_ranks(tmp_path, nprocs):
    """The stored moments are state: a run through a restart file gives the spins of the run
    without one, on 1 and 2 ranks (two elements on two ranks: one is a ghost atom)."""
    law = "twisting_beta 0.5 twisting_eta 1000 rolling_beta 0.5 rolling_eta 0.02"
    omega = math.sqrt(2 * 0.5 * KS * RM ** 2 / INERTIA)
    dt = 2 * math.pi / omega / 2000
    _, _, straight = spin_run(tmp_path / "straight", law, "x", 600, dt)
    step, _, through = spin_run(tmp_path / "restart", law, "x", 600, dt, nprocs=nprocs,
                                restart_at=250)
    # the restart repeats the row of step 250
    keep = np.concatenate([[True], np.diff(step) > 0])
    np.testing.assert_allclose(through[keep], straight, rtol=1e-12, atol=1e-12 * W0)


@pytest.mark.parametrize("style, law, message", [
    ("", "slip_zeta 5", "it needs 'shear_rupture yes'"),
    ("", "rolling_beta 1 rolling_eta 1", "they need 'rotation yes'"),
    ("rotation yes", "rolling_beta 1", "rolling_beta = 1 and rolling_eta = 0"),
    ("rotation yes", "twisting_eta 1", "twisting_beta = 0 and twisting_eta = 1"),
    ("", "slip_zeta -1", "slip_zeta = -1 must be >= 0"),
])
def test_inconsistent_options_are_named(tmp_path, style, law, message):
    deck = TWO_ELEMENTS + f"""pair_style concrete gamma 1.5 {style}
pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2 {law}
fix nve all nve/sphere
run 0
"""
    with pytest.raises(LammpsError) as err:
        run_deck(deck, tmp_path, variables={"d0": 2 * R})
    assert message in err.value.log
