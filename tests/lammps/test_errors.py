"""Bad input stops LAMMPS with an error that names the bad keyword or value."""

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
    (deck(coeff=GOOD_COEFF.replace(" c 10e6", "")), "missing coefficient(s): c"),
    (deck(coeff="/nonexistent/file.concrete"), "cannot open parameter file '/nonexistent"),
    (deck(comm=""), "requires 'comm_modify vel yes'"),
    (deck(amap=""), "add 'atom_modify map array'"),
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
    assert "created 1 links" in run_deck(deck(coeff=str(potfile)), tmp_path)
