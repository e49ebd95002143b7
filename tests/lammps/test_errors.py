"""Bad input stops LAMMPS with an error that names the bad keyword or value."""

import re

import pytest

from lmprun import LammpsError, run_deck

BASE = """
units si
atom_style sphere
{map}
boundary f f f
{comm}
region box block 0 0.01 0 0.01 0 0.01
create_box 1 box
create_atoms 1 single 0.004 0.005 0.005
create_atoms 1 single 0.006 0.005 0.005
set atom * diameter 2e-3
set atom * density 2500
pair_style {style}
pair_coeff * * {coeff}
fix integrate all nve/sphere
run 0
"""
GOOD_COEFF = "E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2"


def deck(style="concrete gamma 1.5", coeff=GOOD_COEFF, comm="comm_modify vel yes",
         amap="atom_modify map array"):
    return BASE.format(style=style, coeff=coeff, comm=comm, map=amap)


def test_good_deck_runs(tmp_path):
    assert "created 1 links" in run_deck(deck(), tmp_path)


@pytest.mark.parametrize("text, message", [
    (deck(style="concrete gamma 0.5"), "gamma = 0.5 must be >= 1"),
    (deck(style="concrete gamma 1.5 speed 3"), "unknown keyword 'speed'"),
    (deck(style="concrete gamma 1.5 rate fast"), "unknown rate law 'fast'"),
    (deck(style="concrete gamma 1.5 rotation maybe"), "rotation 'maybe' must be 'no' or 'yes'"),
    (deck(style="concrete gamma 1.5 links later"), "links 'later' must be 'setup' or 'off'"),
    (deck(coeff=GOOD_COEFF.replace("nu 0.2", "nu 0.4")), "nu = 0.4 must lie in"),
    (deck(coeff=GOOD_COEFF.replace("zeta 2", "zeta -1")), "zeta = -1 must be >= 0"),
    (deck(coeff=GOOD_COEFF.replace("phi_c 20", "phi_c 90")), "phi_c = 90 must lie in [0, 90)"),
    (deck(coeff=GOOD_COEFF.replace("T 2.8e6", "T -1")), "T = -1 must be >= 0"),
    (deck(coeff=GOOD_COEFF.replace("alpha 3", "alpha 0")), "alpha = 0 must be > 0"),
    (deck(coeff=GOOD_COEFF.replace("beta 2", "beta -2")), "beta = -2 must be > 0"),
    (deck(coeff=GOOD_COEFF.replace("chi 1", "chi -1")), "chi = -1 must be >= 0"),
    (deck(style="hybrid/overlay concrete gamma 1.5 soft 1e-3",
          coeff="concrete " + GOOD_COEFF + "\npair_coeff * * soft 0.0"),
     "cannot be a sub-style of pair_style hybrid/overlay"),
    (deck(style="concrete gamma 1.5 rotation yes").replace("fix integrate all nve/sphere", "fix i all nve")
     .replace("run 0", "run 10"),
     "'rotation yes' but no fix integrates the spins of the elements: a run of 10 steps would "
     "leave them frozen"),
    (deck(coeff=GOOD_COEFF.replace(" c 10e6", "")), "missing coefficient(s): c"),
    (deck(coeff="/nonexistent/file.concrete"), "cannot open parameter file '/nonexistent"),
    (deck(comm=""), "requires 'comm_modify vel yes'"),
    (deck(amap=""), "add 'atom_modify map array'"),
    (deck(style="concrete gamma 1.5 rate hentz tau -1"), "rate hentz tau = -1 must be >= 0"),
    (deck(style="concrete gamma 1.5 rate ceb sigma_cs 60e6 cohesion some"),
     "rate ceb cohesion 'some' must be 'no' or 'yes'"),
    (deck(style="concrete gamma 1.5 shear_rupture often"),
     "shear_rupture 'often' must be 'no' or 'yes'"),
    (deck().replace("units si", "units metal"), "requires 'units si' (units are 'metal')"),
    (deck().replace("run 0", "minimize 1e-8 1e-8 100 1000"), "cannot be used with minimize"),
])
def test_bad_input_is_named(tmp_path, text, message):
    with pytest.raises(LammpsError) as err:
        run_deck(text, tmp_path)
    assert message in err.value.log


def test_malformed_parameter_file_names_file_and_line(tmp_path):
    bad = tmp_path / "bad.concrete"
    bad.write_text("# header\nE 30e9\nnu 0.2 0.3\n")
    with pytest.raises(LammpsError) as err:
        run_deck(deck(coeff=str(bad)), tmp_path)
    assert f"{bad}:3: expected 'keyword value'" in err.value.log


@pytest.mark.parametrize("potfile", sorted((__import__("pathlib").Path(__file__).resolve()
                                            .parents[2] / "potentials").glob("*.concrete")),
                         ids=lambda p: p.name)
def test_every_shipped_parameter_file_is_accepted_by_lammps(tmp_path, potfile):
    # at the gamma the file states (a file without it: 1.5)
    import re
    stated = re.search(r"^gamma\s+(\S+)", potfile.read_text(), re.M)
    style = f"concrete gamma {stated.group(1) if stated else 1.5}"
    assert "created 1 links" in run_deck(deck(style=style, coeff=str(potfile)), tmp_path)


def test_a_file_calibrated_at_another_gamma_stops_the_run(tmp_path):
    # a shipped file with its gamma condition changed to 1.1
    text = (ROOT / "potentials" / "spalling-42.concrete").read_text()
    potfile = tmp_path / "gamma1.1.concrete"
    potfile.write_text(re.sub(r"^gamma\s+1\.5$", "gamma 1.1", text, flags=re.M))
    with pytest.raises(LammpsError) as err:
        run_deck(deck(coeff=str(potfile)), tmp_path)
    assert "was calibrated with gamma 1.1, but the pair style has gamma 1.5" in err.value.log


def test_rate_law_options_in_any_order(tmp_path):
    out = run_deck(deck(style="concrete gamma 1.5 rate hentz tau 2e-6 delta 0.03 cohesion yes "
                              "edot_t 2 shear_rupture yes"), tmp_path)
    assert "tau = 2e-06 s" in out


ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


def test_elements_that_leave_a_fixed_box_are_named_as_lost(tmp_path):
    """The top layer of examples/block pulled at 20 m/s leaves the 'f' box: the run ends with
    a message that says so (ours, or LAMMPS's own "Lost atoms" at the next thermo output when
    only broken links lose their partners), not with one that blames the cutoff."""
    text = (ROOT / "examples" / "block" / "in.block").read_text()
    with pytest.raises(LammpsError) as err:
        run_deck(text, tmp_path, variables={"vtop": 20, "nsteps": 8000,
                                            "potfile": ROOT / "potentials" / "illustrative.concrete"})
    log = err.value.log
    assert ("were lost" in log and "non-periodic 'f' boundary" in log) or "Lost atoms" in log, \
        log[-2000:]
    assert "communication cutoff is too short" not in log


def test_the_same_run_in_a_growing_box_completes(tmp_path):
    text = (ROOT / "examples" / "block" / "in.block").read_text().replace(
        "boundary        f f f", "boundary        f f m")
    run_deck(text, tmp_path, variables={"vtop": 20, "nsteps": 8000,
                                        "potfile": ROOT / "potentials" / "illustrative.concrete"})


def test_an_unstable_run_is_named_unstable(tmp_path):
    """Three times the critical time step: the block blows up; links too strong to break lose
    their partners, and the message names the time step."""
    strong = tmp_path / "strong.concrete"
    strong.write_text((ROOT / "potentials" / "illustrative.concrete").read_text()
                      .replace("T      2.8e6", "T      1e15").replace("c      10e6", "c      1e15"))
    text = (ROOT / "examples" / "block" / "in.block").read_text().replace(
        "timestep        5.0e-8", "timestep        ${dt}")
    probe = run_deck(text, tmp_path / "probe", variables={
        "nsteps": 0, "dt": 1e-9, "potfile": strong})
    import re
    dt_crit = float(re.search(r"critical time step estimate ([0-9.eE+-]+)", probe).group(1))
    with pytest.raises(LammpsError) as err:
        run_deck(text, tmp_path, variables={
            "nsteps": 20000, "dt": 3.0 * dt_crit, "potfile": strong})
    log = err.value.log
    assert "the run is unstable" in log, log[-2000:]
    assert "reduce the time step" in log


POT = ROOT / "potentials" / "illustrative.concrete"


def test_a_parameter_file_with_overrides(tmp_path):
    """pair_coeff * * FILE key value ...: the keywords replace the file's values."""
    probe = deck(coeff=f"{POT} T 1e3").replace("run 0", """
compute links all pair concrete
thermo_style custom step c_links[2] c_links[3]
timestep 1e-8
fix i all nve
velocity all set 0 0 0
group two id 2
velocity two set 0.01 0 0
run 200""")
    out = run_deck(probe, tmp_path)
    # pulled by 20 nm: with T = 1 kPa the link breaks, with the file's 2.8 MPa it would not
    assert "created 1 links" in out
    from concretedem.lammpsio import read_thermo
    assert read_thermo(tmp_path / "log.lammps")[-1]["c_links[3]"][-1] == 1
    with pytest.raises(LammpsError) as err:
        run_deck(deck(coeff=f"{POT} E 40e9 E 50e9"), tmp_path / "twice")
    assert "keyword 'E' given twice" in err.value.log
    with pytest.raises(LammpsError) as err:
        run_deck(deck(coeff=f"{POT} speed 3"), tmp_path / "unknown")
    assert f"pair_coeff after {POT}: unknown keyword 'speed'" in err.value.log


def test_gamma_given_again_after_restart_is_named_and_the_links_kept(tmp_path):
    run_deck(deck().replace("run 0", "run 0\nwrite_restart links.restart"), tmp_path)
    again = f"""
read_restart links.restart
comm_modify vel yes
pair_style concrete gamma 1.2
pair_coeff * * {GOOD_COEFF}
compute links all pair concrete
thermo_style custom step c_links[1]
run 0
"""
    out = run_deck(again, tmp_path, extra_args=())
    assert "gamma 1.2 ignored: the links were created with gamma 1.5" in out


def test_a_set_up_run_without_a_spin_integrator_only_warns(tmp_path):
    """run 0 (set-up and computes) with rotation yes and fix nve: a warning, as LAMMPS warns of
    a run 0 without an integrator; the run with steps after it stops (above)."""
    text = deck(style="concrete gamma 1.5 rotation yes").replace("fix integrate all nve/sphere",
                                                                 "fix i all nve")
    out = run_deck(text, tmp_path)
    assert "WARNING: Pair style concrete: 'rotation yes' but no fix integrates the spins" in out
    assert "fine for this set-up run 0" in out


@pytest.mark.parametrize("coeff, warning", [
    (GOOD_COEFF.replace("T 2.8e6", "T 2.53"), "T = 2.53 Pa lies below a concrete's local "
     "strengths (0.1 to 50 MPa): typed in MPa? (then T 2.53e+06)"),
    (GOOD_COEFF.replace("c 10e6", "c 2e8"), "c = 2e+08 Pa lies above a concrete's local strengths"),
    (GOOD_COEFF.replace("E 30e9", "E 35"), "E = 35 Pa lies below a concrete's (1 to 200 GPa): "
     "typed in GPa? (then E 3.5e+10)"),
])
def test_implausible_coefficients_are_warned_about_with_what_was_meant(tmp_path, coeff, warning):
    out = run_deck(deck(coeff=coeff), tmp_path)
    assert warning in " ".join(out.split())


def test_plausible_and_unbreakable_coefficients_pass_silently(tmp_path):
    out = run_deck(deck(coeff=GOOD_COEFF.replace("T 2.8e6", "T 1e15")), tmp_path)
    assert "WARNING" not in out


def test_a_packing_in_mm_under_units_si_is_warned_about(tmp_path):
    text = deck().replace("region box block 0 0.01 0 0.01 0 0.01", "region box block 0 10 0 10 0 10")
    text = text.replace("create_atoms 1 single 0.004 0.005 0.005", "create_atoms 1 single 4 5 5")
    text = text.replace("create_atoms 1 single 0.006 0.005 0.005", "create_atoms 1 single 6 5 5")
    text = text.replace("set atom * diameter 2e-3", "set atom * diameter 2")
    out = run_deck(text, tmp_path)
    assert "the largest element radius is 1 m (units si): a packing written in mm? (then 0.001 m)" \
        in " ".join(out.split())
