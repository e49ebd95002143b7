"""The strain rate that the rate law sees (SPEC Section 5): a two-element link pulled at a
constant strain rate, the same with a random velocity noise, and a ramp followed by a hold, for
each rate law, with the paper's instantaneous rate (tau = 0) and the filtered one (tau auto).

Expectations are closed forms computed here: the onset strength T S DIF(edot) of a steady pull,
and for the hold the exponential relaxation of the filtered rate, edot_f(t) = edot_h
exp(-(t - t_h) / tau), so that onset comes when T S DIF(edot_f) falls to the force held.
"""

import math

import numpy as np
import pytest

from concretedem.lammpsio import read_thermo
from closed_form import RATE_LAWS, TWO_ELEMENTS, link_stiffness
from lmprun import run_deck

R = 1.0e-3
D0 = 2.0 * R
RHO = 2500.0
E = 30e9
T = 2.8e6
TS = T * math.pi * R**2
KN = link_stiffness(R, R, D0)[0]
EDOT = 10.0                       # 1/s, nominal strain rate of the pull
V0 = EDOT * D0
TAU_AUTO = 3.0 * D0 * math.sqrt(RHO / E)    # the documented auto value for one link
NOISE = 0.5                       # uniform noise of +-50 % of the mean velocity, each step

DECK = TWO_ELEMENTS + """pair_style concrete gamma 1.5 rate {law} tau {tau}
pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2
neighbor 0.5e-3 bin
timestep ${dt}
group two id 2
variable vx equal "v_v0 * (1 + v_noise * random(-1, 1, 4711)) * (step <= v_nhold)"
fix mv two move variable NULL NULL NULL v_vx NULL NULL
compute links all pair concrete
compute strength all link/local strength
compute onset all reduce max c_strength inputs local
compute rate all link/local edot
compute seen all reduce max c_rate inputs local
variable dx equal x[2]-x[1]
thermo_style custom step time v_dx c_links[3] c_links[4] c_onset c_seen
thermo_modify format float %.16g
thermo 1
run ${n}
"""


def onset_strength_steady(dif):
    """T S DIF(V0 / D) at the onset distance D = D0 + u_e of a steady pull (fixed point)."""
    ts = TS
    for _ in range(60):
        ts = TS * dif(V0 / (D0 + ts / KN))
    return ts


def pull(tmp_path, law, tau, n, dt, noise=0.0, nhold=None):
    args, _ = RATE_LAWS[law]
    deck = DECK.replace("{law}", args).replace("{tau}", str(tau))
    out = run_deck(deck, tmp_path, variables={"d0": D0, "dt": dt, "v0": V0, "noise": noise,
                                              "nhold": nhold if nhold else n + 10, "n": n})
    (run,) = read_thermo(tmp_path / "log.lammps")
    damaged = (run["c_links[3]"] + run["c_links[4]"]) > 0
    assert damaged.any(), "the link never reached its strength"
    k = int(np.argmax(damaged))
    return out, run, run["c_onset"][-1], run["Time"][k]


def steady_dt(law):
    # about 2000 steps to onset
    ts = onset_strength_steady(RATE_LAWS[law][1])
    return ts / KN / V0 / 2000.0


@pytest.mark.parametrize("law", sorted(RATE_LAWS))
@pytest.mark.parametrize("tau", ["0", "auto"])
def test_steady_pull_reaches_onset_at_the_dynamic_strength(tmp_path, law, tau):
    ts = onset_strength_steady(RATE_LAWS[law][1])
    dt = steady_dt(law)
    out, run, strength, t_on = pull(tmp_path, law, tau, 2400, dt)
    if tau == "auto":
        assert f"tau = {TAU_AUTO:.6g} s" in out
        assert t_on > 5 * TAU_AUTO    # the filter has converged before onset (to 0.7 %)
    print(f"{law} tau {tau}: onset strength {strength / TS:.5f} T S, closed form {ts / TS:.5f}")
    # the rate the law sees (compute link/local edot) before onset: Eq. 12, V0 / D, at once with
    # tau 0, and after 5 tau to within exp(-5) with the filter
    before = (run["Time"] > 5 * TAU_AUTO) & (run["c_links[4]"] + run["c_links[3]"] == 0)
    eq12 = V0 / run["v_dx"][before]
    np.testing.assert_allclose(run["c_seen"][before], eq12,
                               rtol=1e-9 if tau == "0" else math.exp(-5.0))
    assert strength == pytest.approx(ts, rel=0.01)
    assert strength > 1.3 * TS


NOISE_RESULTS = {}


@pytest.mark.parametrize("law", sorted(RATE_LAWS))
def test_noisy_pull_with_the_filter_stays_within_5_percent(tmp_path, law):
    ts = onset_strength_steady(RATE_LAWS[law][1])
    dt = steady_dt(law)
    results = {}
    for tau in ("0", "auto"):
        _, _, strength, _ = pull(tmp_path / tau, law, tau, 2600, dt, noise=NOISE)
        results[tau] = strength / ts - 1.0
    print(f"{law}: noise +-{NOISE:.0%} of the velocity each step: onset strength off the "
          f"noise-free closed form by {results['auto']:+.2%} (tau auto), "
          f"{results['0']:+.2%} (tau 0)")
    assert abs(results["auto"]) < 0.05
    # the instantaneous rate lets noise drive onset: a larger error than the filtered rate
    assert abs(results["0"]) > abs(results["auto"])


def relaxed_rate(dif, level):
    """The strain rate at which DIF falls to `level`, by bisection (DIF increases)."""
    lo, hi = 1e-7, EDOT
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        if dif(mid) > level:
            hi = mid
        else:
            lo = mid
    return math.sqrt(lo * hi)


@pytest.mark.parametrize("law", sorted(RATE_LAWS))
@pytest.mark.parametrize("tau", ["0", "auto"])
def test_hold_at_80_percent_relaxes_the_strength_over_tau(tmp_path, law, tau):
    dif = RATE_LAWS[law][1]
    ts_dyn = onset_strength_steady(dif)
    dt = steady_dt(law)
    # extension reached at 80 % of the dynamic strength, then the element stops
    u_hold = 0.8 * ts_dyn / KN
    nhold = int(round(u_hold / V0 / dt))
    u_hold = nhold * V0 * dt
    n_held_force = KN * u_hold
    d_hold = D0 + u_hold
    edot_h = V0 / d_hold    # the last step's Eq. 12 rate before the hold
    if tau == "auto":
        # the filter started from 0: at the hold it has reached 1 - exp(-t_h / tau) of it
        edot_h *= -math.expm1(-nhold * dt / TAU_AUTO)
    level = n_held_force / TS
    assert level > 1.05    # the force held is above the static strength
    if tau == "0":
        t_expected = (nhold + 1) * dt    # DIF falls to 1 at the first step of the hold
        n = nhold + 20
    else:
        t_expected = nhold * dt + TAU_AUTO * math.log(edot_h / relaxed_rate(dif, level))
        n = int(t_expected / dt * 1.1) + 50
    _, run, strength, t_on = pull(tmp_path, law, tau, n, dt, nhold=nhold)
    print(f"{law} tau {tau}: held force {level:.4f} T S; onset at {t_on * 1e6:.4f} us after "
          f"{nhold * dt * 1e6:.4f} us of pull, closed form {t_expected * 1e6:.4f} us; "
          f"strength at onset {strength / TS:.4f} T S")
    assert abs(t_on - t_expected) <= 2.0 * dt
    if tau == "0":
        assert strength == pytest.approx(TS, rel=1e-9)
    else:
        # onset where T S DIF(edot_f) first falls below the held force
        assert strength == pytest.approx(n_held_force, rel=2e-3)
        assert strength <= n_held_force


FRACTURE_DECK = TWO_ELEMENTS + """pair_style concrete gamma 1.5 rate malvar sigma_cs 60e6 tau 0
pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2 &
           fracture_exponent ${m}
neighbor 0.5e-3 bin
timestep ${dt}
group two id 2
fix mv two move linear ${v0} 0 0
compute links all pair concrete
compute strength all link/local strength
compute onset all reduce max c_strength inputs local
variable dx equal x[2]-x[1]
thermo_style custom step time v_dx c_links[3] c_links[4] c_onset c_links[7]
thermo_modify format float %.16g
thermo 1
run ${n}
"""


@pytest.mark.parametrize("m", [2.0, 1.0, 0.0])
def test_a_rated_link_opens_as_its_fracture_exponent_says(tmp_path, m):
    """fracture_exponent M (doc/pair_concrete.md): a link whose onset strength a rate law
    raised to DIF T S breaks at u_e + zeta u_e,s DIF^(M - 1), with u_e = DIF T S / Kn and
    u_e,s = T S / Kn, and has then dissipated 0.5 DIF T S (u_e + zeta u_e,s DIF^(M - 1)), the
    energy of its linear law (compute pair concrete's damage energy)."""
    v0 = 10.0 * D0    # 10 1/s: Malvar's DIF of 60 MPa about 2.9
    dt = 2e-9
    n = int(1.2 * (3.0 * 3.0 * TS / KN) / (v0 * dt))
    run_deck(FRACTURE_DECK, tmp_path, variables={"d0": D0, "dt": dt, "v0": v0, "m": m, "n": n})
    (run,) = read_thermo(tmp_path / "log.lammps")
    broken = run["c_links[3]"] > 0
    assert broken.any(), "the link never broke"
    k = int(np.argmax(broken))
    softening = run["c_links[4]"]
    ts = run["c_onset"][k - 1]
    dif = ts / TS
    assert dif > 2.5
    u_e, u_es = ts / KN, TS / KN
    u_r = u_e + 2.0 * u_es * dif ** (m - 1.0)
    # the extension of the step of rupture and of the step before bracket u_r
    assert run["v_dx"][k - 1] - D0 < u_r <= run["v_dx"][k] - D0 + 1e-15
    assert run["c_links[7]"][k] == pytest.approx(0.5 * ts * u_r, rel=1e-9)
    assert softening[:k].max() == 1    # the link softened before it broke


def test_rate_file_takes_the_constants_the_parameter_file_states(tmp_path):
    """`rate file` is Eq. 11's form with the file's rate_delta, rate_edot_s, rate_edot_t: the
    same run as `rate hentz` with those constants given on the pair_style line, bit for bit,
    with the onset strength of those constants' closed form."""
    import functools

    from closed_form import dif_hentz
    law = functools.partial(dif_hentz, delta=0.05, edot_s=2e-6, edot_t=1.0)
    ts = onset_strength_steady(law)
    dt = ts / KN / V0 / 2000.0
    coeffs = "E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2"
    words = coeffs.split()
    (tmp_path / "file").mkdir()
    (tmp_path / "file" / "m.concrete").write_text(
        "".join(f"{k} {v}\n" for k, v in zip(words[::2], words[1::2]))
        + "rate_delta 0.05\nrate_edot_s 2e-6\nrate_edot_t 1\n")
    runs = {}
    for name, style, coeff_line in (
            ("file", "rate file tau 0", "pair_coeff * * m.concrete"),
            ("hentz", "rate hentz delta 0.05 edot_s 2e-6 edot_t 1 tau 0",
             f"pair_coeff * * {coeffs}")):
        deck = DECK.replace("rate {law} tau {tau}", style)
        deck = deck.replace(f"pair_coeff * * {coeffs}", coeff_line)
        run_deck(deck, tmp_path / name, variables={"d0": D0, "dt": dt, "v0": V0, "noise": 0.0,
                                                  "nhold": 2410, "n": 2400})
        (runs[name],) = read_thermo(tmp_path / name / "log.lammps")
    assert runs["file"]["c_links[4]"].max() == 1    # the link reached its rated strength
    np.testing.assert_array_equal(runs["file"]["c_onset"], runs["hentz"]["c_onset"])
    np.testing.assert_array_equal(runs["file"]["c_seen"], runs["hentz"]["c_seen"])
    assert runs["file"]["c_onset"][-1] == pytest.approx(ts, rel=0.01)
    # not the paper's constants
    assert abs(ts / onset_strength_steady(RATE_LAWS["hentz"][1]) - 1.0) > 0.05


@pytest.mark.parametrize("lines, message", [
    ("", "'rate file' but m.concrete states no rate law"),
    ("rate_delta 0.05\n", "a rate law needs all three (or none)"),
    ("rate_delta 0.5\nrate_edot_s 1e-6\nrate_edot_t 1\n", "rate_delta = 0.5 must lie in (0, 1/3)"),
])
def test_rate_file_refuses_a_file_without_a_complete_law(tmp_path, lines, message):
    from lmprun import LammpsError
    (tmp_path / "m.concrete").write_text(
        "E 30e9\nnu 0.2\nalpha 3\nbeta 2\nchi 1\nT 2.8e6\nc 10e6\nphi_i 30\nphi_c 20\nzeta 2\n"
        + lines)
    deck = TWO_ELEMENTS + "pair_style concrete gamma 1.5 rate file\npair_coeff * * m.concrete\n" \
        "timestep 1e-9\nrun 0\n"
    with pytest.raises(LammpsError) as err:
        run_deck(deck, tmp_path, variables={"d0": D0})
    assert message in err.value.log
