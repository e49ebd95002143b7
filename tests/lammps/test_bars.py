"""Virtual Hopkinson bars of fix platen (SPEC Section 6, doc/fix_platen.md), against 1D wave
theory worked out here:

- a free end (F = 0): v = 2 sigma_i / (rho_b c_b), eps_r = -eps_i; a striker of the bar's
  material gives the free end the striker's speed V0 for 2 L_p / c_b; the gauge sees the
  incident wave L_g / c_b early and the reflected one L_g / c_b late;
- a face on one link to a fixed element (stiffness k): Z x' = 2 sigma_i A - k x,
  x = (2 sigma_i A / k)(1 - exp(-k t / Z)) for a step wave, eps_r -> eps_i; the estimate of
  k dt / Z that the fix prints, and its warning above 2;
- a 1D chain of elements (impedance Z_s = sqrt(Kn m), wave speed D0 sqrt(Kn / m)) between an
  input and an output bar: reflected eps_r / eps_i = (Z_s - Z_b) / (Z_s + Z_b), transmitted
  eps_t / eps_i = 4 Z_s Z_b / (Z_s + Z_b)^2, the transmitted front after L / c_s;
- restart mid-pulse, 1 vs 2 ranks;
- the bars' own gauge records through tools/concretedem/shpb.py (no dispersion) give back the
  face forces and velocities the fixes report.
"""

import math
import re
from pathlib import Path

import numpy as np
import pytest

from concretedem import dispersion, shpb
from concretedem.lammpsio import read_thermo
import closed_form
from closed_form import link_stiffness
from lmprun import LammpsError, run_deck

E_B, RHO_B = 200e9, 7800.0           # the fix's default bar: steel
C_B = math.sqrt(E_B / RHO_B)
D_B = 0.04
A_B = math.pi * D_B ** 2 / 4
Z_B = RHO_B * C_B * A_B


def trapezoid(t, amplitude, rise, plateau, fall):
    """The trapezoid pulse from its corners (np.interp; zero outside)."""
    corners = [0.0, rise, rise + plateau, rise + plateau + fall]
    return np.interp(t, corners, [0.0, amplitude, amplitude, 0.0], left=0.0, right=0.0)


def striker_pulse(t, V0, Lp, rise):
    """A striker of the bar's material: rho c V0 / 2 for 2 Lp / c, half-cosine ramps of width
    rise at both ends (the rise starts at t = 0, the fall at 2 Lp / c)."""
    t = np.asarray(t, float)
    s0, T = 0.5 * RHO_B * C_B * V0, 2 * Lp / C_B
    up = np.clip(t / rise, 0.0, 1.0)
    down = np.clip((t - T) / rise, 0.0, 1.0)
    return s0 * (0.5 * (1 - np.cos(np.pi * up)) - 0.5 * (1 - np.cos(np.pi * down)))


# ---------------------------------------------------------------------------------------------
# (a) a free end: one element, no interactions

FREE = """
units si
atom_style sphere
atom_modify map array
boundary f f f
region box block -1 1 -1 1 -1 1
create_box 1 box
create_atoms 1 single 0 0 0
set atom * diameter 0.01
set atom * density 2500
group plate id 1
timestep ${dt}
fix p plate platen axis z bar input ${pulse} gauge ${gauge} delay ${delay} direction ${dir}
thermo_style custom step f_p[1] f_p[2] f_p[3] f_p[4] f_p[5] f_p[6] f_p[7] f_p[8] f_p[9] f_p[10]
thermo_modify format float %.17g
thermo 1
run ${nsteps}
"""


@pytest.mark.parametrize("direction", ["+", "-"])
def test_free_end_moves_at_twice_the_particle_velocity_and_reflects_minus_eps_i(tmp_path,
                                                                              direction):
    dt, tau_steps = 1e-6, 20
    gauge = C_B * tau_steps * dt            # L_g / c_b = 20 steps
    shape = (1e8, 20e-6, 50e-6, 30e-6)
    delay = 30e-6
    out = run_deck(FREE, tmp_path, variables={
        "dt": dt, "pulse": "trapezoid " + " ".join(map(repr, shape)), "gauge": gauge,
        "delay": delay, "dir": direction, "nsteps": 200})
    assert "bar input, trapezoid pulse: 1e+08 Pa" in out
    (run,) = read_thermo(tmp_path / "log.lammps")
    s = 1.0 if direction == "+" else -1.0
    t = dt * run["Step"]
    np.testing.assert_allclose(run["f_p[4]"], t, rtol=0, atol=1e-18)
    sigma = trapezoid(t - delay, *shape)
    assert sigma.max() == 1e8
    np.testing.assert_array_equal(run["f_p[1]"], 0.0)
    np.testing.assert_array_equal(run["f_p[9]"], 0.0)
    np.testing.assert_allclose(run["f_p[8]"], sigma, rtol=1e-12, atol=1e-6)
    # v = 2 sigma_i / (rho c) along the loading direction, +axis or -axis
    v = 2 * sigma / (RHO_B * C_B)
    np.testing.assert_allclose(run["f_p[10]"], v, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(run["f_p[2]"], s * v, rtol=1e-12, atol=1e-14)
    # the displacement: the exact integral of v (trapezoids are exact on the linear pulse, and
    # the ramps begin and end on step times)
    x = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * dt)])
    np.testing.assert_allclose(run["f_p[3]"], s * x, rtol=1e-10, atol=1e-15)
    # gauge: eps_i advanced by tau, eps_r = -eps_i at the face, delayed by tau
    tau = tau_steps * dt
    eps_i_gauge = trapezoid(t + tau - delay, *shape) / E_B
    eps_r_gauge = -trapezoid(t - tau - delay, *shape) / E_B
    np.testing.assert_allclose(run["f_p[5]"], eps_i_gauge, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(run["f_p[6]"], eps_r_gauge, rtol=1e-9, atol=1e-15)
    np.testing.assert_array_equal(run["f_p[7]"], 0.0)
    small = 1e-6 * eps_i_gauge.max()
    assert np.argmax(run["f_p[5]"] > small) + 2 * tau_steps == np.argmax(run["f_p[6]"] < -small)


def test_striker_gives_a_free_end_its_speed_for_twice_its_transit_time(tmp_path):
    """1D theory: a striker of the bar's material hitting the bar at V0 sends rho c V0 / 2 for
    2 L_p / c; at a free end that doubles to the particle velocity V0."""
    dt, V0, Lp, rise = 1e-6, 8.0, 0.25, 10e-6
    run_deck(FREE, tmp_path, variables={
        "dt": dt, "pulse": f"striker {V0} {Lp} rise {rise}", "gauge": 0, "delay": 0,
        "dir": "+", "nsteps": 150})
    (run,) = read_thermo(tmp_path / "log.lammps")
    t = dt * run["Step"]
    np.testing.assert_allclose(run["f_p[8]"], striker_pulse(t, V0, Lp, rise), rtol=1e-9,
                               atol=1e-3)
    T = 2 * Lp / C_B
    plateau = (t > rise) & (t < T)
    assert plateau.sum() > 50
    np.testing.assert_allclose(run["f_p[2]"][plateau], V0, rtol=1e-12)
    # after the pulse the end has moved by V0 T (the half-cosine ramps conserve the impulse);
    # the displacement integrates the pulse exactly, so the remaining error is round-off
    assert run["f_p[3]"][-1] == pytest.approx(V0 * T, rel=1e-9)
    assert run["f_p[2]"][-1] == 0.0


def test_default_striker_rise_is_a_tenth_of_the_pulse(tmp_path):
    out = run_deck(FREE, tmp_path, variables={
        "dt": 1e-6, "pulse": "striker 10 0.5", "gauge": 0, "delay": 0, "dir": "+",
        "nsteps": 1})
    rise = re.search(r"striker pulse: ([0-9.e+-]+) Pa, rise ([0-9.e+-]+) s", out)
    assert float(rise.group(1)) == pytest.approx(0.5 * RHO_B * C_B * 10, rel=1e-5)
    assert float(rise.group(2)) == pytest.approx(0.1 * 2 * 0.5 / C_B, rel=1e-5)


# ---------------------------------------------------------------------------------------------
# (b) a face held against a fixed element by one link

RA, RB = 1.0e-3, 0.8e-3

SPRING = """
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -0.01 0.02 -0.01 0.01 -0.01 0.01
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single ${d0} 0 0
set atom 1 diameter 2.0e-3
set atom 2 diameter 1.6e-3
set atom * density 2500
group a id 1
group b id 2
# element b is held: the pair is no oscillator, the bar coupling is what is tested
pair_style concrete gamma 1.5 timestep_check warn
pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2
neighbor 0.5e-3 bin
timestep ${dt}
variable zero equal 0
fix pa a platen axis x bar input trapezoid ${sigma} 0 1 0 bar_diameter ${db}
fix pb b platen axis x velocity v_zero
variable D equal x[2]-x[1]
thermo_style custom step v_D f_pa[1] f_pa[2] f_pa[3] f_pa[4] f_pa[5] f_pa[6] f_pa[9] f_pa[10]
thermo_modify format float %.17g
thermo 1
run ${nsteps}
"""


def spring_run(workdir, a, nsteps, sigma=1e7, db=0.004):
    d0 = RA + RB
    kn, _ = link_stiffness(RA, RB, d0)
    area = math.pi * db ** 2 / 4
    Z = RHO_B * C_B * area
    dt = a * Z / kn
    out = run_deck(SPRING, workdir, variables={"d0": d0, "dt": dt, "sigma": sigma, "db": db,
                                               "nsteps": nsteps})
    (run,) = read_thermo(Path(workdir) / "log.lammps")
    return out, run, dict(kn=kn, Z=Z, dt=dt, area=area, sigma=sigma)


def test_face_on_a_spring_relaxes_as_z_x_dot_equals_2_sigma_a_minus_k_x(tmp_path):
    a = 0.01
    out, run, p = spring_run(tmp_path, a, nsteps=1000)
    kn, Z, dt, area, sigma = p["kn"], p["Z"], p["dt"], p["area"], p["sigma"]
    # the stiffness the fix estimates from the links is the link's Kn (the link is axial)
    m = re.search(r"Fix platen pa: bar coupling: links from group a to the other elements "
                  r"k = ([0-9.e+-]+) N/m, k dt / Z = ([0-9.e+-]+)", out)
    assert float(m.group(1)) == pytest.approx(kn, rel=1e-5)
    assert float(m.group(2)) == pytest.approx(a, rel=1e-5)
    t = dt * run["Step"]
    x = run["f_pa[3]"]
    x_inf = 2 * sigma * area / kn
    assert x_inf < 1e-2 * (RA + RB), "a small strain of the link: linear"
    np.testing.assert_allclose(run["v_D"], RA + RB - x, rtol=0, atol=1e-15)
    # the documented explicit step: x_n = x_inf (1 - (1 - a)^n)
    n = run["Step"]
    np.testing.assert_allclose(x, x_inf * (1 - (1 - a) ** n), rtol=1e-9, atol=1e-9 * x_inf)
    # the closed form of the ODE, to the scheme's first-order error (a / (2e) of x_inf at most)
    closed = x_inf * (1 - np.exp(-kn * t / Z))
    error = np.abs(x - closed).max() / x_inf
    print(f"spring: largest distance from the closed form {error:.3g} of x_inf")
    assert error < a, f"{error:.3g} of x_inf"
    # the force is k x (of the previous step's position: explicit) and tends to 2 sigma A;
    # the face stops and reflects the whole wave: eps_r -> eps_i
    np.testing.assert_allclose(run["f_pa[9]"], -run["f_pa[1]"], rtol=0, atol=0)
    np.testing.assert_allclose(run["f_pa[9]"], kn * x, rtol=1e-6, atol=1e-9 * kn * x_inf)
    assert run["f_pa[9]"][-1] == pytest.approx(2 * sigma * area, rel=1e-4)
    assert run["f_pa[6]"][-1] == pytest.approx(run["f_pa[5]"][-1], rel=1e-4)
    assert run["f_pa[5]"][-1] == pytest.approx(sigma / E_B, rel=1e-12)
    # after the first step the face is nearly free: F = k x_1 = a 2 sigma A, so
    # eps_r = eps_i - v / c = -(1 - 2 a) eps_i (a free end: -eps_i)
    assert run["f_pa[6]"][1] == pytest.approx(-(1 - 2 * a) * run["f_pa[5]"][1], rel=1e-9)


def test_unstable_coupling_is_warned_about(tmp_path):
    # (that the scheme is unstable there is shown by tests/unit/test_hopkinson.cpp)
    out, _, _ = spring_run(tmp_path, 2.5, nsteps=2)
    assert "the bar coupling is unstable: k dt / Z = 2.5" in out
    stable, _, _ = spring_run(tmp_path / "stable", 1.5, nsteps=2)
    assert "bar coupling is unstable" not in stable


def test_a_bar_narrower_than_the_face_it_loads_is_warned_about(tmp_path):
    # the face: element a alone, 2 mm across (its diameter)
    out, _, _ = spring_run(tmp_path, 0.01, nsteps=2, db=0.001)
    assert "bar input diameter 0.001 m is smaller than the face it loads, 0.002 m across" in \
        " ".join(out.split())
    wide, _, _ = spring_run(tmp_path / "wide", 0.01, nsteps=2, db=0.0021)
    assert "smaller than the face it loads" not in wide


# ---------------------------------------------------------------------------------------------
# (c)-(f) a 1D chain of elements between an input and an output bar

R = 1.0e-3
D0 = 2 * R
RHO_E = 2500.0
N_CHAIN = 120


def chain_constants():
    kn, _ = link_stiffness(R, R, D0)
    m = RHO_E * 4 / 3 * math.pi * R ** 3
    Zs = math.sqrt(kn * m)
    cs = D0 * math.sqrt(kn / m)
    return kn, m, Zs, cs


def write_chain(path, n=N_CHAIN):
    """The chain of closed_form.write_chain with this file's elements."""
    return closed_form.write_chain(path, n, R, RHO_E)


CHAIN = """
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
processors ${grid}
read_data ${datafile}
group input id 1
group output id ${n}
group inner subtract all input output
pair_style concrete gamma 1.5
pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2
neighbor 0.5e-3 bin
timestep ${dt}
fix integrate inner nve
${bars}
"""

BARS = """
fix in input platen axis z bar input trapezoid ${sigma} ${rise} ${plateau} ${rise} &
    bar_diameter ${db} gauge ${gauge} delay ${delay}
fix out output platen axis z bar output bar_diameter ${db} gauge ${gauge}
thermo_style custom step f_in[1] f_in[2] f_in[3] f_in[4] f_in[5] f_in[6] f_in[8] f_in[9] &
             f_in[10] f_out[1] f_out[2] f_out[3] f_out[7] f_out[9] f_out[10]
thermo_modify format float %.17g
thermo ${every}
"""

RUN = """
fix rec all ave/time 1 1 ${every} f_in[4] f_in[5] f_in[6] f_out[7] file gauges.txt &
    format " %.17g"
run ${nsteps}
"""

DT = 4e-8


def chain_variables(workdir, **changes):
    kn, m, Zs, cs = chain_constants()
    Zb = 2 * Zs                                   # bars twice as stiff as the chain
    db = math.sqrt(4 * Zb / (RHO_B * C_B) / math.pi)
    v = dict(grid="* * *", datafile=write_chain(Path(workdir) / "chain.data"), n=N_CHAIN,
             dt=DT, sigma=1e7, rise=8e-6, plateau=2e-4, db=db, gauge=0, delay=0, every=1,
             nsteps=5000)
    v.update(changes)
    return v, dict(kn=kn, m=m, Zs=Zs, cs=cs, Zb=Zb, db=db)


def run_chain(workdir, nprocs=1, deck=CHAIN, **changes):
    variables, c = chain_variables(workdir, **changes)
    out = run_deck(deck.replace("${bars}", BARS + RUN), workdir, nprocs=nprocs,
                   variables=variables)
    runs = read_thermo(Path(workdir) / "log.lammps")
    return out, runs, variables, c


def test_chain_between_bars_reflects_and_transmits_as_1d_wave_theory(tmp_path):
    out, (run,), v, c = run_chain(tmp_path)
    Zs, Zb, cs = c["Zs"], c["Zb"], c["cs"]
    assert "k dt / Z = 0.0" in out        # well inside the stable range
    t = run["f_in[4]"]
    eps_i = run["f_in[5]"]
    L = (N_CHAIN - 1) * D0
    transit = L / cs
    rise = v["rise"]
    # the reflected wave at the input face before the wave comes back from the output end
    window_r = (t > rise + 0.15 * transit) & (t < 1.9 * transit)
    assert window_r.sum() > 500
    reflection = run["f_in[6]"][window_r] / eps_i[window_r]
    expected_r = (Zs - Zb) / (Zs + Zb)               # -1/3
    print(f"reflection {expected_r:.6f}: off by {np.abs(reflection / expected_r - 1).max():.2e}")
    assert np.abs(reflection - expected_r).max() < 0.01 * abs(expected_r), reflection
    # the force on the input face: the chain carries F = Z_s v
    F_in = 2 * Zs * v["sigma"] * math.pi * c["db"] ** 2 / 4 / (Zs + Zb)
    assert np.abs(run["f_in[9]"][window_r] / F_in - 1).max() < 0.01
    np.testing.assert_allclose(run["f_in[9]"], -run["f_in[1]"], rtol=0, atol=0)
    # the transmitted wave at the output face, before the second reflection arrives
    eps_t = run["f_out[7]"]
    window_t = (t > transit + rise + 0.15 * transit) & (t < 2.9 * transit)
    assert window_t.sum() > 500
    transmission = eps_t[window_t] / eps_i[window_t]
    expected_t = 4 * Zs * Zb / (Zs + Zb) ** 2        # 8/9
    print(f"transmission {expected_t:.6f}: off by "
          f"{np.abs(transmission / expected_t - 1).max():.2e}")
    assert np.abs(transmission - expected_t).max() < 0.01 * expected_t, transmission
    # output bar: v = F / Z, eps_t = F / (A E); its face moves along +z, pushed by the chain
    area = math.pi * c["db"] ** 2 / 4
    np.testing.assert_allclose(run["f_out[7]"], run["f_out[9]"] / (area * E_B), rtol=1e-12,
                               atol=1e-20)
    np.testing.assert_allclose(run["f_out[2]"], run["f_out[9]"] * C_B / (area * E_B),
                               rtol=1e-12, atol=1e-20)
    np.testing.assert_allclose(run["f_out[1]"], run["f_out[9]"], rtol=0, atol=0)
    assert run["f_out[2]"][window_t].min() > 0
    # the transmitted front (half its plateau) arrives L / c_s after the incident one
    half_i = t[np.argmax(eps_i > 0.5 * eps_i.max())]
    half_t = t[np.argmax(eps_t > 0.5 * expected_t * eps_i.max())]
    print(f"transit {half_t - half_i:.6e} s, L / c_s = {transit:.6e} s")
    assert half_t - half_i == pytest.approx(transit, rel=0.03)


def test_quasi_static_limit_a_short_chain_carries_the_same_force_on_both_faces(tmp_path):
    """Five elements, a slow ramp (300 transits): the specimen is in equilibrium, F_in = F_out,
    and the gauges give eps_i + eps_r = eps_t."""
    out, (run,), v, c = run_chain(tmp_path, n=5, datafile=write_chain(tmp_path / "c5.data", 5),
                                  rise=1e-4, plateau=1e-4, nsteps=4000, every=10)
    F_in, F_out = run["f_in[9]"], run["f_out[9]"]
    loaded = F_in > 0.2 * F_in.max()
    assert loaded.sum() > 100
    print(f"quasi-static: |F_out - F_in| <= {np.abs(F_out[loaded] - F_in[loaded]).max() / F_in.max():.2e} of F_in")
    assert np.abs(F_out[loaded] - F_in[loaded]).max() < 0.02 * F_in.max()
    eps_sum = run["f_in[5]"] + run["f_in[6]"]
    assert np.abs(eps_sum[loaded] - run["f_out[7]"][loaded]).max() < 0.02 * eps_sum.max()


def test_restart_mid_pulse_continues_identically(tmp_path):
    gauge = C_B * 500 * DT
    _, (ref,), _, _ = run_chain(tmp_path / "ref", gauge=gauge, nsteps=4000, every=10)
    first = CHAIN.replace("${bars}", "${bars}\nwrite_restart half.restart")
    run_chain(tmp_path / "restart", deck=first, gauge=gauge, nsteps=2000, every=10)
    again = """
units si
atom_style sphere
atom_modify map array
comm_modify vel yes
read_restart half.restart
neighbor 0.5e-3 bin
fix integrate inner nve
${bars}
"""
    variables, _ = chain_variables(tmp_path / "restart", gauge=gauge, nsteps=2000, every=10)
    run_deck(again.replace("${bars}", BARS + RUN), tmp_path / "restart", variables=variables)
    (second,) = read_thermo(tmp_path / "restart" / "log.lammps")
    assert second["Step"][0] == 2000 and second["Step"][-1] == 4000
    at = np.searchsorted(ref["Step"], second["Step"])
    # mid-pulse: the input face moves and both delay lines hold the last 500 steps
    assert ref["f_in[2]"][at[0]] > 0 and ref["f_out[7]"][at[0]] > 0
    assert np.abs(second["f_in[6]"]).max() > 0 and np.abs(second["f_out[7]"]).max() > 0
    # identical to round-off: after a restart the clock is LAMMPS's atime + k dt instead of
    # n dt (one ulp apart), and the link force Kn (D - D0) loses four digits to the
    # cancellation in D - D0; the differences stay near 1e-9 of each column's range
    for column in ref:
        scale = np.abs(ref[column]).max()
        np.testing.assert_allclose(second[column], ref[column][at], rtol=0,
                                   atol=1e-8 * scale, err_msg=column)


def test_two_ranks_give_the_one_rank_result(tmp_path):
    gauge = C_B * 300 * DT
    _, (one,), _, _ = run_chain(tmp_path / "one", gauge=gauge, nsteps=3000, every=10)
    _, (two,), _, _ = run_chain(tmp_path / "two", nprocs=2, grid="1 1 2", gauge=gauge,
                                nsteps=3000, every=10)
    for column in one:
        scale = np.abs(one[column]).max()
        np.testing.assert_allclose(two[column], one[column], rtol=0, atol=1e-10 * scale,
                                   err_msg=column)
    assert np.abs(one["f_out[7]"]).max() > 0


def test_gauge_records_through_the_signals_tool_give_back_the_face_quantities(tmp_path):
    """The records of fix ave/time (TimeStep, time, eps_i, eps_r, eps_t at gauges L_g from the
    faces) through shpb.analyse without dispersion correction: F_in, F_out, V_in, V_out
    within 2 % of what the fixes reported, over the loading. The incident pulse reaches the
    face L_g / c_b + 4 us into the run, and the run goes on L_g / c_b past the pulse."""
    tau_steps = 1500
    gauge = C_B * tau_steps * DT
    tau = tau_steps * DT
    rise, plateau = 8e-6, 8e-5
    delay = tau + 4e-6
    pulse_end = delay + 2 * rise + plateau
    nsteps = int(round((pulse_end + tau + 4e-6) / DT))
    _, (run,), v, c = run_chain(tmp_path, gauge=gauge, delay=delay, rise=rise,
                                plateau=plateau, nsteps=nsteps)
    record = shpb.read_gauge_record(tmp_path / "gauges.txt", columns=(2, 3, 4, 5))
    assert record.time.size == nsteps + 1
    bar = dispersion.Bar(E=E_B, rho=RHO_B, nu=None, radius=c["db"] / 2)
    faces, q = shpb.analyse(record, bar, gauge_in=gauge, gauge_out=gauge,
                            specimen_length=(N_CHAIN - 1) * D0, specimen_diameter=2 * R,
                            dispersion_correction=False)
    t = run["f_in[4]"]
    np.testing.assert_allclose(record.time, t, rtol=0, atol=1e-12 * t[-1])
    loading = (t >= delay) & (t <= pulse_end)
    reported = {"F_in": run["f_in[9]"], "V_in": run["f_in[10]"], "F_out": run["f_out[9]"],
                "V_out": run["f_out[10]"]}
    # the tool's signs are the fixes': F_in = -f_in[1], V_in = f_in[2] (loading along +z)
    np.testing.assert_array_equal(reported["F_in"], -run["f_in[1]"])
    np.testing.assert_array_equal(reported["V_in"], run["f_in[2]"])
    errors = {}
    for key, value in reported.items():
        scale = np.abs(value[loading]).max()
        assert scale > 0
        errors[key] = np.abs(q[key][loading] - value[loading]).max() / scale
    assert max(errors.values()) < 0.02, errors
    # the output face is loaded within the window (the transmitted wave arrived)
    assert np.abs(reported["F_out"][loading]).max() > 0.5 * np.abs(reported["F_in"]).max()
    print("relative errors over the loading:", errors)


# ---------------------------------------------------------------------------------------------
# bad input

BAD = """
units si
atom_style sphere
atom_modify map array
boundary f f f
region box block -1 1 -1 1 -1 1
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single 0 0 0.5
set atom * diameter 0.01
set atom * density 2500
group plate id 1
variable zero equal 0
fix p plate platen axis z {args}
run 2
"""


@pytest.fixture
def stress_tables(tmp_path):
    good = tmp_path / "good.table"
    good.write_text("# t sigma\n0 0\n1e-5 1e7\n")
    bad = tmp_path / "bad.table"
    bad.write_text("# t sigma\n0 0\n1e-5 hard\n")
    return good, bad


@pytest.mark.parametrize("args, message", [
    ("bar sideways", "Fix platen: bar 'sideways' must be 'input PULSE' or 'output'"),
    ("bar input hammer 1", "bar input 'hammer' must be 'striker V0 LP', 'trapezoid S0 TR TP TF'"),
    ("bar input striker 10", "fix platen bar input striker"),
    ("bar input", "fix platen bar input"),
    ("bar input striker -1 0.5", "Fix platen: bar input striker: speed V0 -1 must be > 0"),
    ("bar input striker 10 0", "bar input striker: length L_p 0 must be > 0"),
    ("bar input striker 10 0.5 rise 1", "bar input striker: rise 1 must lie in [0, 2 L_p / c_b"),
    ("bar input trapezoid 1e6 -1 1 1", "bar input trapezoid: rise -1 must be >= 0"),
    ("bar input trapezoid 1e6 0 1 0 rise 1", "keyword 'rise' applies to 'bar input striker' only"),
    ("bar output bar_E -5", "Fix platen: bar_E -5 must be a positive number"),
    ("bar output bar_diameter 0", "Fix platen: bar_diameter 0 must be a positive number"),
    ("bar output gauge -1", "Fix platen: gauge -1 must be a distance >= 0"),
    ("bar output delay 1e-5", "keyword 'delay' applies to 'bar input' only"),
    ("bar output direction up", "Fix platen: direction 'up' must be + or -"),
    ("bar output column 2", "keyword 'column' applies to 'velocity table' and 'bar input table'"),
    ("bar output bar output", "keyword 'bar' given twice"),
    ("bar output velocity v_zero", "keywords 'velocity' and 'bar' exclude each other"),
    ("velocity v_zero gauge 1", "keyword 'gauge' applies to 'bar' only"),
    ("velocity v_zero bar_rho 1", "keyword 'bar_rho' applies to 'bar' only"),
    ("bar input table {good} shift 1", "keyword 'shift' applies to 'velocity table' only"),
    ("bar input table /nonexistent/s.table",
     "cannot open incident stress table '/nonexistent/s.table'"),
    ("bar input table {bad}", "{bad}:3: 'hard' is not a number"),
    ("bar input table {good} column 2", "{good}:2: no incident stress column 2"),
    ("bar input striker 10 fast", "fast"),
])
def test_bad_bar_input_is_named(tmp_path, stress_tables, args, message):
    good, bad = stress_tables
    with pytest.raises(LammpsError) as err:
        run_deck(BAD.format(args=args.format(good=good, bad=bad)), tmp_path)
    assert message.format(good=good, bad=bad) in err.value.log


def test_table_pulse_and_wrong_side_warning(tmp_path, stress_tables):
    good, _ = stress_tables
    # the input platen (z = 0) lies below the other element: loading along +z is right,
    # along -z it is warned about
    out = run_deck(BAD.format(args=f"bar input table {good}"), tmp_path / "right")
    assert "incident stress table" in out and "should lie on" not in out
    out = run_deck(BAD.format(args=f"bar input table {good} direction -"), tmp_path / "wrong")
    assert ("Fix platen p: bar input with the loading along -z: the platen should lie on the "
            "+z side of the other elements") in out
    assert "use direction +" in out
