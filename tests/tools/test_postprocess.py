"""The post-processing analysis on synthetic files with known answers: fix ave/time files,
curves from logs, damage profiles and cuts, broken links versus time."""

import numpy as np
import pytest

from concretedem.curves import link_history, peak, stress_strain
from concretedem.damage import damage_column, on_cut, slice_edges, slice_profile
from concretedem.errors import InputError
from concretedem.lammpsio import read_ave_time, read_series

AVE_TIME = """# Time-averaged data for fix curve
# TimeStep v_strain v_stress v_lateral c_links[3]
100 1e-06 30000 -2e-07 0
200 2e-06 60000.5 -4e-07 3
300 3.0000000000000001e-06 -1.25e+05 -6e-07 17
"""


def test_ave_time_file_reads_back_exact(tmp_path):
    (tmp_path / "u.curve").write_text(AVE_TIME)
    t = read_ave_time(tmp_path / "u.curve")
    assert list(t) == ["TimeStep", "v_strain", "v_stress", "v_lateral", "c_links[3]"]
    np.testing.assert_array_equal(t["TimeStep"], [100, 200, 300])
    np.testing.assert_array_equal(t["v_stress"], [30000, 60000.5, -1.25e5])
    np.testing.assert_array_equal(t["v_strain"], [1e-6, 2e-6, 3.0000000000000001e-06])
    np.testing.assert_array_equal(t["c_links[3]"], [0, 3, 17])


@pytest.mark.parametrize("text, message", [
    (AVE_TIME.replace("60000.5 ", ""), r"u.curve:4: 4 values under 5 columns"),
    (AVE_TIME.replace("-6e-07", "nan?"), r"u.curve:5: not a number"),
    (AVE_TIME.split("\n", 2)[2], r"u.curve:1: data before the '# TimeStep"),
    ("# Time-averaged data for fix c\n# TimeStep Number-of-rows\n# Row c_x\n10 2\n",
     r"u.curve:2: a vector-mode"),
    (AVE_TIME + "# TimeStep v_strain\n", r"u.curve:6: comment line after the data"),
])
def test_malformed_ave_time_files_name_the_line(tmp_path, text, message):
    (tmp_path / "u.curve").write_text(text)
    with pytest.raises(ValueError, match=message):
        read_ave_time(tmp_path / "u.curve")


LOG = """LAMMPS (4 Feb 2025)
   Step        v_strain       v_stress     c_links[1]     c_links[3]          Time
         0              0              0           100              0              0
        10          1e-05          3e+05           100              0          5e-07
        20          2e-05          6e+05           100             10          1e-06
Loop time of 0.1 on 1 procs for 20 steps with 8 atoms

   Step        v_strain       v_stress     c_links[1]     c_links[3]          Time
        20          2e-05          6e+05           100             10          1e-06
        30          3e-05          1e+05           100             40        1.5e-06
Loop time of 0.1 on 1 procs for 10 steps with 8 atoms
"""


def test_series_of_a_log_joins_runs_without_the_repeated_step(tmp_path):
    (tmp_path / "log").write_text(LOG)
    s = read_series(tmp_path / "log", ["Step", "v_stress"])
    np.testing.assert_array_equal(s["Step"], [0, 10, 20, 30])
    np.testing.assert_array_equal(s["v_stress"], [0, 3e5, 6e5, 1e5])


def test_series_names_the_missing_column_and_the_ones_present(tmp_path):
    (tmp_path / "log").write_text(LOG)
    (tmp_path / "u.curve").write_text(AVE_TIME)
    with pytest.raises(ValueError, match=r"'v_foo'.*columns: .*v_strain"):
        read_series(tmp_path / "log", ["v_foo"])
    with pytest.raises(ValueError, match=r"u.curve: no column 'v_foo'.*v_lateral"):
        read_series(tmp_path / "u.curve", ["v_foo"])


def test_stress_strain_in_mpa_and_per_mille(tmp_path):
    (tmp_path / "log").write_text(LOG)
    strain, stress = stress_strain(tmp_path / "log", strain_unit="per-mille", stress_unit="MPa")
    np.testing.assert_allclose(strain, [0, 0.01, 0.02, 0.03], rtol=1e-15)
    np.testing.assert_allclose(stress, [0, 0.3, 0.6, 0.1], rtol=1e-15)
    assert peak(strain, stress) == (2, pytest.approx(0.02), pytest.approx(0.6))
    # a factor first: compression positive from a tension-positive column, in kPa
    (tmp_path / "u.curve").write_text(AVE_TIME)
    strain, stress = stress_strain(tmp_path / "u.curve", stress_unit="kPa", stress_factor=-1)
    np.testing.assert_allclose(stress, [-30, -60.0005, 125], rtol=1e-15)


def test_broken_links_against_time_and_steps(tmp_path):
    (tmp_path / "log").write_text(LOG)
    h = link_history(tmp_path / "log", initial="c_links[1]")
    assert h["time_unit"] == "s"
    np.testing.assert_array_equal(h["time"], [0, 5e-7, 1e-6, 1.5e-6])
    np.testing.assert_array_equal(h["broken"], [0, 0, 10, 40])
    np.testing.assert_allclose(h["fraction"], [0, 0, 0.1, 0.4])
    h = link_history(tmp_path / "log", time="Step", timestep=2e-9)
    np.testing.assert_allclose(h["time"], [0, 2e-8, 4e-8, 6e-8], rtol=1e-15)
    h = link_history(tmp_path / "log", time="Step")
    assert h["time_unit"] == "step"


# a deck with a set-up run 0 (its own thermo columns, time step 1e-9 s) before the loaded runs
# (time step 5e-8 s, then 1e-7 s): log.lammps as LAMMPS writes it, the commands echoed
SETUP_LOG = """LAMMPS (4 Feb 2025)
units           si
thermo_style    custom step c_rmax c_links[1] c_links[6]
timestep        1.0e-9
run             0 post no
   Step          c_rmax       c_links[1]     c_links[6]
         0          0.001          100          2e-07
Loop time of 1e-05 on 1 procs for 0 steps with 8 atoms

variable        dt equal 0.25*c_links[6]
timestep        ${dt}
timestep        5e-08
thermo_style    custom step v_strain c_links[3]
run             20
   Step        v_strain       c_links[3]
         0              0              0
        10          1e-05              0
        20          2e-05             10
Loop time of 0.1 on 1 procs for 20 steps with 8 atoms

timestep        1e-07
run             10
   Step        v_strain       c_links[3]
        20          2e-05             10
        30          3e-05             40
Loop time of 0.1 on 1 procs for 10 steps with 8 atoms
"""


def test_links_of_one_block_and_created_links_of_a_set_up_block(tmp_path):
    """c_links[1] only in the set-up run's block, c_links[3] in the loaded runs': the broken
    fraction uses the created links of the set-up block, and the sources name the blocks; the
    times are each run's steps times its own time step."""
    (tmp_path / "log.lammps").write_text(SETUP_LOG)
    h = link_history(tmp_path / "log.lammps", initial="c_links[1]")
    np.testing.assert_array_equal(h["broken"], [0, 0, 10, 40])
    np.testing.assert_array_equal(h["created"], [100, 100, 100, 100])
    np.testing.assert_allclose(h["fraction"], [0, 0, 0.1, 0.4])
    assert h["sources"]["c_links[1]"] == "thermo block 1 (step 0)"
    assert h["sources"]["c_links[3]"] == ("thermo block 2 (steps 0 to 20), "
                                          "thermo block 3 (steps 20 to 30)")
    assert h["time_unit"] == "s"
    np.testing.assert_allclose(h["time"], [0, 5e-7, 1e-6, 2e-6], rtol=1e-12)
    assert "5e-08, 1e-07 s" in h["time_source"]


def test_a_column_in_no_block_with_the_others_names_the_blocks(tmp_path):
    (tmp_path / "log.lammps").write_text(SETUP_LOG)
    with pytest.raises(ValueError) as error:
        read_series(tmp_path / "log.lammps", ["c_links[3]", "c_links[6]"])
    text = str(error.value)
    assert "'c_links[3]' in thermo block 2 (steps 0 to 20), thermo block 3" in text
    assert "'c_links[6]' in thermo block 1 (step 0)" in text


def test_cdem_links_reads_a_log_with_a_set_up_run(tmp_path, capsys):
    from concretedem import cli
    (tmp_path / "log.lammps").write_text(SETUP_LOG)
    assert cli.main(["links", str(tmp_path / "log.lammps"), "--initial", "c_links[1]",
                     "-o", str(tmp_path / "links.png")]) == 0
    text = capsys.readouterr().out
    assert "c_links[1] from thermo block 1 (step 0)" in text
    assert "40 broken links at the end (40 % of the created links)" in text


def test_damage_linear_in_z_gives_that_profile():
    # a column of elements at the centres of 10 slices of height 1 (and two per slice, 0.25
    # either side), damage = z / 10: the slice mean is the damage at the slice centre
    centres = np.arange(10) + 0.5
    z = np.concatenate([centres - 0.25, centres + 0.25])
    damage = z / 10
    p = slice_profile(z, damage, np.arange(11.0), broken_at=0.5)
    np.testing.assert_array_equal(p["count"], np.full(10, 2))
    np.testing.assert_allclose(p["mean_damage"], centres / 10, rtol=1e-14)
    np.testing.assert_allclose(p["centre"], centres)
    # damage >= 0.5 from z = 5: the slices above the middle are broken
    np.testing.assert_array_equal(p["broken_fraction"], [0] * 5 + [1] * 5)


def test_profile_edges_empty_slices_and_the_upper_bound():
    z = np.array([0.0, 0.1, 1.0, 3.0])
    p = slice_profile(z, np.array([0.2, 0.4, 1.0, 0.5]), slice_edges(z, 3))
    # slices [0, 1), [1, 2), [2, 3]: 1.0 is in the second, 3.0 in the last one
    np.testing.assert_array_equal(p["count"], [2, 1, 1])
    np.testing.assert_allclose(p["mean_damage"], [0.3, 1.0, 0.5])
    # slices [0, 0.5), [0.5, 1), [1, 1.5]: the second is empty, 3.0 is outside
    p = slice_profile(z, np.ones(4), np.array([0.0, 0.5, 1.0, 1.5]))
    np.testing.assert_array_equal(p["count"], [2, 0, 1])
    assert np.isnan(p["mean_damage"][1]) and np.isnan(p["broken_fraction"][1])
    with pytest.raises(InputError, match="increasing"):
        slice_profile(z, z, [1.0, 0.0])


def test_damage_column_found_by_name_or_refused():
    assert damage_column({"id": 0, "x": 0, "c_elem_damage": 0}) == "c_elem_damage"
    assert damage_column({"c_dmg": 0, "x": 0}) == "c_dmg"
    with pytest.raises(InputError, match="no damage column"):
        damage_column({"id": 0, "x": 0})
    with pytest.raises(InputError, match="several"):
        damage_column({"c_dmg": 0, "c_damage2": 0})
    with pytest.raises(InputError, match="no column 'c_d'"):
        damage_column({"c_dmg": 0}, "c_d")


def test_elements_on_a_cut_and_their_circles():
    x = np.array([[0, 0.0, 0], [0, 0.3, 0], [0, 0.6, 0], [0, -0.45, 0]])
    r = np.full(4, 0.5)
    mask, rin = on_cut(x, r, normal=1, at=0.0)
    np.testing.assert_array_equal(mask, [True, True, False, True])
    np.testing.assert_allclose(rin, [0.5, 0.4, np.sqrt(0.25 - 0.45 ** 2)])
    mask, rin = on_cut(x, r, normal=1, at=0.0, half_width=0.35)
    np.testing.assert_array_equal(mask, [True, True, False, False])
    np.testing.assert_array_equal(rin, [0.5, 0.5])
