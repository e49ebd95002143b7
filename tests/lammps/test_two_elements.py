"""Two elements pulled apart, then pushed back together (SPEC Sections 3 and 4).

The expected normal force is computed here from the closed form of the law, independently of
the C++ code: N = Kn u up to T S at u_e = T S / Kn, linear softening to zero at
u_r = (1 + zeta) u_e, then the link is broken; pushed back, compression only about
D_ref = min(D0, Ra + Rb).
"""

import math

import numpy as np
import pytest

from concretedem.lammpsio import read_thermo
from closed_form import link_stiffness
from lmprun import PLUGIN, run_deck

T = 2.8e6
R = 1e-3
D0 = 2.0 * R
DT = 1e-7
V = 0.01    # m/s, du = 1e-9 m per step


def kn():
    return link_stiffness(R, R, D0)[0]


DECK = """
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
fix mv two move linear ${v} 0 0
compute links all pair concrete
variable fx1 equal fx[1]
variable dx equal x[2]-x[1]
thermo_style custom step v_dx v_fx1 c_links[1] c_links[2] c_links[3] c_links[4]
thermo_modify format float %.16g
thermo 1
run ${nout}
unfix mv
fix mv two move linear -${v} 0 0
run ${nback}
"""


def law(u, ts, k, zeta):
    """Closed-form N(u) along a monotonic extension path."""
    u_e = ts / k
    u_r = (1 + zeta) * u_e
    if u < u_e:
        return k * u
    if u >= u_r:
        return 0.0
    return ts * (u_r - u) / (u_r - u_e) if zeta > 0 else ts


def run_pair(tmp_path, zeta, plugin=False):
    nout, nback = 500, 700
    out = run_deck(DECK.replace("{plugin}", f"plugin load {PLUGIN}" if plugin else ""), tmp_path,
                   variables={"d0": D0, "d": 2 * R, "zeta": zeta, "v": V, "nout": nout,
                              "nback": nback})
    pull, push = read_thermo(tmp_path / "log.lammps")
    return out, pull, push


@pytest.mark.parametrize("zeta", [2.0, 0.0])
def test_pull_follows_elastic_line_peak_softening_rupture(tmp_path, zeta):
    _, pull, _ = run_pair(tmp_path, zeta)
    k = kn()
    S = math.pi * R**2
    ts = T * S
    u = pull["v_dx"] - D0
    expected = np.array([law(x, ts, k, zeta) for x in u])
    # rows right at the onset step depend on the sampling: the law is checked on every row
    np.testing.assert_allclose(pull["v_fx1"], expected, rtol=1e-9, atol=1e-9 * ts)
    # the peak is T S, reached within one step of u_e
    u_e = ts / k
    assert pull["v_fx1"].max() <= ts * (1 + 1e-12)
    assert pull["v_fx1"].max() >= ts * (1 - V * DT / u_e)
    # broken once u >= u_r, never before
    broken = pull["c_links[3]"]
    u_r = (1 + zeta) * u_e
    assert np.all(broken[u >= u_r + 1e-15] == 1)
    assert np.all(broken[u < u_r - 1e-15] == 0)
    assert pull["c_links[1]"][-1] == 1
    if zeta > 0:
        soft = pull["c_links[4]"]
        assert np.all(soft[(u > u_e + 1e-15) & (u < u_r - 1e-15)] == 1)


def test_push_back_is_contact_in_compression_only(tmp_path):
    _, _, push = run_pair(tmp_path, 2.0)
    k = kn()
    D = push["v_dx"]
    expected = np.where(D < D0, k * (D - D0), 0.0)
    np.testing.assert_allclose(push["v_fx1"], expected, rtol=1e-9, atol=1e-12)
    assert (D < D0 - 1e-7).any(), "the push-back never reached compression"
    assert np.all(push["v_fx1"] <= 1e-12)
    assert np.all(push["c_links[3]"] == 1)


def test_plugin_load_gives_the_same_forces(tmp_path):
    out, pull, _ = run_pair(tmp_path, 2.0, plugin=True)
    assert "Loading plugin: concrete-dem" in out or "Loading plugin" in out
    _, ref, _ = run_pair(tmp_path / "builtin", 2.0)
    np.testing.assert_array_equal(pull["v_fx1"], ref["v_fx1"])


def test_unloading_in_softening_follows_the_secant_and_strength_is_not_recovered(tmp_path):
    # pull into softening (u = 1.5 u_e), unload to 0.5 u_e, reload to 2 u_e
    k = kn()
    ts = T * math.pi * R**2
    u_e = ts / k
    zeta = 2.0
    steps = lambda du: int(round(du / (V * DT)))
    deck = DECK.replace("{plugin}", "").replace("run ${nout}\nunfix mv\nfix mv two move linear -${v} 0 0\nrun ${nback}\n",
                        f"""run {steps(1.5 * u_e)}
unfix mv
fix mv two move linear -${{v}} 0 0
run {steps(1.0 * u_e)}
unfix mv
fix mv two move linear ${{v}} 0 0
run {steps(1.5 * u_e)}
""")
    run_deck(deck, tmp_path, variables={"d0": D0, "d": 2 * R, "zeta": zeta, "v": V, "nout": 0,
                                        "nback": 0})
    load, unload, reload = read_thermo(tmp_path / "log.lammps")
    u_max = load["v_dx"][-1] - D0
    n_max = law(u_max, ts, k, zeta)
    secant = n_max / u_max
    u = unload["v_dx"] - D0
    np.testing.assert_allclose(unload["v_fx1"], secant * u, rtol=1e-9, atol=1e-9 * ts)
    # reloading climbs the secant back to the envelope, then follows the softening line
    u = reload["v_dx"] - D0
    expected = np.where(u <= u_max, secant * u, [law(x, ts, k, zeta) for x in u])
    np.testing.assert_allclose(reload["v_fx1"], expected, rtol=1e-9, atol=1e-9 * ts)
    assert reload["v_fx1"].max() <= n_max * (1 + 1e-9) < ts
