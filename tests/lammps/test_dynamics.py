"""Dynamics: the critical time step estimate, energy conservation of an elastic block and the
local rate law seen by a pair pulled at two speeds (SPEC Sections 3 and 5)."""

import math

import numpy as np
import pytest

from concretedem.lammpsio import read_thermo
from closed_form import TWO_ELEMENTS, link_stiffness
from lmprun import run_deck

R = 1.0e-3
RHO = 2500.0


def kn(d0):
    return link_stiffness(R, R, d0)[0]


PAIR = TWO_ELEMENTS + """pair_style concrete gamma 1.5
pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T ${T} c 10e6 phi_i 30 phi_c 20 zeta 2
neighbor 0.5e-3 bin
compute links all pair concrete
variable dx equal x[2]-x[1]
thermo_style custom step v_dx c_links[6]
thermo_modify format float %.17g
"""


def pair_dt_critical():
    """A free pair of equal masses m and one spring Kn: w^2 = 2 Kn / m, and velocity
    Verlet is stable for w dt < 2, i.e. dt < sqrt(2 m / Kn)."""
    m = RHO * 4.0 / 3.0 * math.pi * R**3
    return math.sqrt(2.0 * m / kn(2.0 * R))


def test_critical_time_step_of_a_pair_is_the_closed_form(tmp_path):
    out = run_deck(PAIR + "timestep 1e-8\nrun 0\n", tmp_path, variables={"d0": 2 * R, "T": 2.8e6})
    (run,) = read_thermo(tmp_path / "log.lammps")
    assert run["c_links[6]"][0] == pytest.approx(pair_dt_critical(), rel=1e-12)
    assert "critical time step estimate" in out
    assert "WARNING: Pair style concrete" not in out


def test_time_step_above_half_the_estimate_warns(tmp_path):
    dt = 0.6 * pair_dt_critical()
    out = run_deck(PAIR + f"timestep {dt}\nrun 0\n", tmp_path, variables={"d0": 2 * R, "T": 2.8e6})
    assert "WARNING: Pair style concrete: time step" in out
    assert "critical time step" in out


@pytest.mark.parametrize("fraction, stable", [(0.97, True), (1.03, False)])
def test_the_estimate_is_the_stability_limit_of_a_pair(tmp_path, fraction, stable):
    # a pair at its reference distance, set oscillating: bounded below dt_critical, growing
    # (by |lambda| = 1.6 per step at 1.03 dt_critical) above it; a very high strength keeps
    # the link elastic
    dt = fraction * pair_dt_critical()
    v0 = 1e-3
    # timestep_check warn: above the estimate the run is meant to go on and diverge
    deck = PAIR.replace("gamma 1.5\n", "gamma 1.5 timestep_check warn\n") + f"""
timestep {dt}
group two id 2
velocity two set {v0} 0 0 units box
fix nve all nve
thermo 1
run 30
"""
    run_deck(deck, tmp_path, variables={"d0": 2 * R, "T": 1e15})
    (run,) = read_thermo(tmp_path / "log.lammps")
    m = RHO * 4.0 / 3.0 * math.pi * R**3
    omega = math.sqrt(2.0 * kn(2 * R) / m)
    amplitude = np.abs(run["v_dx"] - 2 * R).max() / (v0 / omega)
    if stable:
        assert 0.5 < amplitude < 20
    else:
        assert amplitude > 1e4


BLOCK = """
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
lattice fcc 2.8284271247461903e-3
region box block -1 5 -1 5 -1 5
create_box 1 box
region specimen block 0 3 0 3 0 3
create_atoms 1 region specimen
set type 1 diameter 2.0e-3
set type 1 density 3378
pair_style concrete gamma 1.5
pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2
neighbor 0.2e-3 bin
compute links all pair concrete
velocity all create 1.0e12 4711 loop geom
variable etot equal pe+ke
thermo_style custom step pe ke v_etot c_links[1] c_links[3] c_links[4] c_links[6]
thermo_modify format float %.17g
fix nve all nve
timestep ${dt}
thermo 50
run 10000
"""


def test_elastic_block_conserves_energy(tmp_path):
    # a run 0 first to read the critical time step estimate
    deck0 = BLOCK.replace("run 10000", "run 0")
    run_deck(deck0, tmp_path / "probe", variables={"dt": 1e-9})
    dt_crit = read_thermo(tmp_path / "probe" / "log.lammps")[0]["c_links[6]"][0]
    dt = 0.05 * dt_crit
    run_deck(BLOCK, tmp_path, variables={"dt": dt})
    (run,) = read_thermo(tmp_path / "log.lammps")
    assert run["Step"][-1] == 10000
    assert np.all(run["c_links[4]"] == 0) and np.all(run["c_links[3]"] == 0)    # elastic
    e = run["v_etot"]
    assert run["PotEng"].max() > 0.1 * e[0]    # energy really goes back and forth
    window = len(e) // 10
    drift = abs(e[-window:].mean() - e[:window].mean()) / e.mean()
    assert drift < 1e-4, f"relative energy drift {drift:.3g} over 10^4 steps"
    assert np.abs(e - e.mean()).max() / e.mean() < 1e-3


def strength_at_onset(v, d0, k, ts_static, law):
    """T S DIF(edot) with edot = V / D at the onset distance D = D0 + u_e (fixed point)."""
    ts = ts_static
    for _ in range(50):
        ts = ts_static * law(v / (d0 + ts / k))
    return ts


def hentz_dif(edot, delta=1.0 / 38.0, edot_s=5e-6, edot_t=1.0):
    if edot <= edot_s:
        return 1.0
    if edot <= edot_t:
        return (edot / edot_s) ** delta
    theta = (edot_t / edot_s) ** (delta - 1.0 / 3.0)
    return theta * (edot / edot_s) ** (1.0 / 3.0)


# the paper's instantaneous rate (tau 0): the strength follows V / D step by step; the filtered
# rate is tested in test_rate_filter.py
# both elements are driven (fix move), so a time step above the estimate is harmless there
PULL = PAIR.replace("pair_style concrete gamma 1.5",
                    "pair_style concrete gamma 1.5 rate hentz tau 0 timestep_check warn") + """
timestep ${dt}
group two id 2
fix mv two move linear ${v} 0 0
variable fx1 equal fx[1]
thermo_style custom step v_dx v_fx1 c_links[3] c_links[4]
thermo 1
run ${n}
"""


@pytest.mark.parametrize("edot", [1e-2, 10.0])
def test_pair_pulled_at_two_speeds_breaks_at_the_rate_law_strength(tmp_path, edot):
    d0 = 2 * R
    k = kn(d0)
    ts_static = 2.8e6 * math.pi * R**2
    v = edot * d0
    ts = strength_at_onset(v, d0, k, ts_static, hentz_dif)
    u_e = ts / k
    steps_to_peak = 400
    dt = u_e / v / steps_to_peak
    n = int(3.2 * steps_to_peak)    # past u_r = 3 u_e
    run_deck(PULL, tmp_path, variables={"d0": d0, "T": 2.8e6, "dt": dt, "v": v, "n": n})
    (run,) = read_thermo(tmp_path / "log.lammps")
    peak = run["v_fx1"].max()
    # the peak is sampled within one step of the onset: k v dt = ts / steps_to_peak
    assert ts * (1 - 1.5 / steps_to_peak) <= peak <= ts * (1 + 1e-9)
    assert peak > 1.2 * ts_static    # well above the static strength at both rates
    assert run["c_links[3]"][-1] == 1
    # linear softening from the frozen strength: zero at u_r = 3 u_e of the dynamic strength
    # (the strength is set at the first step past u_e, where V / D is lower by one step's
    # extension: 1e-6 relative)
    u = run["v_dx"] - d0
    broken = run["c_links[3]"] == 1
    assert u[broken].min() >= 3 * u_e * (1 - 1e-6)
    assert u[~broken].max() < 3 * u_e * (1 + 1e-6)
