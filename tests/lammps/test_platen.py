"""fix platen and fix damping/local (SPEC Section 6).

Expected values are computed here: the platen's displacement as the exact integral of the
piecewise-linear table velocity (trapezoids on the rows and the step times), the force on a
platen of a two-element link as Kn u with Kn = E S (alpha + r)/(D0 (beta + chi r)), the force
on a platen of a block as the sum of the dumped forces of its elements, the motion of a damped
element under a constant force in closed form; with lateral free, the uniform motion of a
force-free element, x0 + v0 t + F t^2/(2m) under a constant force, the lateral oscillation of
a linked element at omega = sqrt(Ks/m), and the conservation of the lateral momentum of a
block between two free platens.
"""

import math
from pathlib import Path

import numpy as np
import pytest

from concretedem.lammpsio import read_dump, read_thermo, sorted_by_id
from concretedem.specimen import read_sphere_data
from closed_form import link_stiffness
from lmprun import PLUGIN, LammpsError, run_deck

ROOT = Path(__file__).resolve().parents[2]
POT = ROOT / "potentials" / "illustrative.concrete"


def write_table(path, rows, header="# time (s)  velocity (m/s)\n"):
    path = Path(path)
    path.write_text(header + "".join(" ".join(f"{x!r}" for x in row) + "\n" for row in rows))
    return path


def integral(times, velocities, a, b, outside="hold"):
    """Exact integral from a to b of the piecewise-linear velocity through the table rows."""
    times, velocities = np.asarray(times, float), np.asarray(velocities, float)
    if outside == "zero":
        a, b = np.clip([a, b], times[0], times[-1])
    inner = times[(times > a) & (times < b)]
    grid = np.concatenate([[a], inner, [b]])
    v = np.interp(grid, times, velocities)    # np.interp holds the end values outside
    return float(np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(grid)))


def interpolated(times, velocities, t, outside="hold"):
    v = np.interp(t, times, velocities)
    if outside == "zero":
        v = np.where((t < times[0]) | (t > times[-1]), 0.0, v)
    return v


# ---------------------------------------------------------------------------------------------
# kinematics: two elements of a platen, one element outside it, no interactions

KINEMATICS = """
units si
atom_style sphere
atom_modify map array
boundary f f f
region box block -1 1 -1 1 -1 1
create_box 1 box
create_atoms 1 single 0.1 0.2 0.3
create_atoms 1 single -0.1 0.0 0.3
create_atoms 1 single 0.5 0.5 -0.5
set atom * diameter 0.01
set atom * density 2500
group plate id 1 2
# lateral velocities and spins that the platen must remove
velocity plate set 1 2 3
set group plate omega 4 5 6
timestep 1e-3
fix p plate platen axis ${axis} velocity ${velocity}
variable x1 equal x[1]
variable y1 equal y[1]
variable z1 equal z[1]
variable x2 equal x[2]
variable y2 equal y[2]
variable z2 equal z[2]
variable x3 equal x[3]
variable vx1 equal vx[1]
variable vy1 equal vy[1]
variable vz1 equal vz[1]
variable vx2 equal vx[2]
compute w plate property/atom omegax omegay omegaz
compute spin plate reduce sumsq c_w[1] c_w[2] c_w[3]
thermo_style custom step f_p[1] f_p[2] f_p[3] f_p[4] v_x1 v_y1 v_z1 v_x2 v_y2 v_z2 v_x3 &
             v_vx1 v_vy1 v_vz1 v_vx2 c_spin[1] c_spin[2] c_spin[3]
thermo_modify format float %.17g
thermo 1
run ${nsteps}
"""

# rows off the step times (dt = 1 ms), a sign change, an end before the run ends
ROWS = [(0.0, 0.1), (0.0105, 0.3), (0.0301, -0.2), (0.05, 0.05)]
DT = 1e-3


def run_kinematics(workdir, axis, velocity, nsteps=70):
    run_deck(KINEMATICS, workdir, variables={"axis": axis, "velocity": velocity,
                                             "nsteps": nsteps})
    return read_thermo(Path(workdir) / "log.lammps")


def coordinates(run, atom):
    return np.column_stack([run[f"v_{c}{atom}"] for c in "xyz"])


@pytest.mark.parametrize("axis, outside", [("z", "hold"), ("x", "zero")])
def test_platen_moves_by_the_integral_of_the_table_velocity(tmp_path, axis, outside):
    table = write_table(tmp_path / "v.table", ROWS)
    shift = -0.0052    # the run starts before the table and ends after it
    (run,) = run_kinematics(tmp_path, axis, f"table {table} shift {shift} outside {outside}")
    times, velocities = np.array(ROWS).T
    t = shift + DT * run["Step"]
    np.testing.assert_allclose(run["f_p[4]"], t, rtol=0, atol=1e-15)
    expected_v = interpolated(times, velocities, t, outside)
    expected_d = np.array([integral(times, velocities, shift, tk, outside) for tk in t])
    assert np.abs(expected_d).max() > 2e-3
    np.testing.assert_allclose(run["f_p[2]"], expected_v, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(run["f_p[3]"], expected_d, rtol=1e-12, atol=1e-15)
    # no interactions: no force
    np.testing.assert_array_equal(run["f_p[1]"], 0.0)
    k = "xyz".index(axis)
    for atom in (1, 2):
        moved = coordinates(run, atom) - coordinates(run, atom)[0]
        np.testing.assert_allclose(moved[:, k], expected_d, rtol=1e-12, atol=1e-15)
        np.testing.assert_array_equal(np.delete(moved, k, axis=1), 0.0)
    # axial velocity as prescribed, lateral velocity and spin zero from the setup on
    v1 = np.column_stack([run["v_vx1"], run["v_vy1"], run["v_vz1"]])
    np.testing.assert_array_equal(v1[:, k], run["f_p[2]"])
    np.testing.assert_array_equal(np.delete(v1, k, axis=1), 0.0)
    for k in (1, 2, 3):
        np.testing.assert_array_equal(run[f"c_spin[{k}]"], 0.0)
    # the element outside the group stays where it is
    np.testing.assert_array_equal(run["v_x3"], 0.5)
    if outside == "zero":
        after = t > times[-1] + 1e-12
        assert after.sum() > 5
        np.testing.assert_array_equal(np.diff(run["f_p[3]"][after]), 0.0)


def test_free_platen_keeps_the_lateral_velocity_of_force_free_elements(tmp_path):
    """lateral free: no forces, so each element keeps the lateral velocity (1, 2) m/s it has at
    the start, x = x0 + v0 t, while the axial motion is the table's, as with lateral held."""
    table = write_table(tmp_path / "v.table", ROWS)
    (run,) = run_kinematics(tmp_path, "z", f"table {table} lateral free")
    times, velocities = np.array(ROWS).T
    t = DT * run["Step"]
    expected_d = np.array([integral(times, velocities, 0.0, tk) for tk in t])
    np.testing.assert_allclose(run["f_p[3]"], expected_d, rtol=1e-12, atol=1e-15)
    for atom, (x0, y0) in ((1, (0.1, 0.2)), (2, (-0.1, 0.0))):
        np.testing.assert_allclose(run[f"v_x{atom}"], x0 + 1.0 * t, rtol=1e-13)
        np.testing.assert_allclose(run[f"v_y{atom}"], y0 + 2.0 * t, rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(run[f"v_z{atom}"] - 0.3, expected_d, rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(run["v_vx1"], 1.0)
    np.testing.assert_array_equal(run["v_vy1"], 2.0)
    np.testing.assert_array_equal(run["v_vz1"], run["f_p[2]"])
    for k in (1, 2, 3):
        np.testing.assert_array_equal(run[f"c_spin[{k}]"], 0.0)
    np.testing.assert_array_equal(run["f_p[1]"], 0.0)
    np.testing.assert_array_equal(run["v_x3"], 0.5)


@pytest.mark.parametrize("lateral", ["held", "free"])
def test_constant_lateral_force_accelerates_a_free_platen_element_as_f_over_m(tmp_path, lateral):
    """fix addforce (defined after the platen: not in its force) pushes each element with
    F = (0.02, -0.01, 0.5) N. Free: x = x0 + F_x t^2 / (2 m) laterally (velocity Verlet is exact
    under a constant force); held: the element stays. The axial motion is the prescribed one
    and the platen force, of interactions only, is zero in both modes."""
    deck = KINEMATICS.replace("velocity plate set 1 2 3", "").replace(
        "fix p plate", "variable v equal 0.1\nfix p plate").replace(
        "variable x1 equal x[1]", "fix push plate addforce 0.02 -0.01 0.5\nvariable x1 equal x[1]")
    run_deck(deck, tmp_path, variables={"axis": "z", "velocity": f"v_v lateral {lateral}",
                                        "nsteps": 50})
    (run,) = read_thermo(tmp_path / "log.lammps")
    m = 2500 * 4 / 3 * math.pi * 0.005 ** 3
    t = DT * run["Step"]
    fx, fy = 0.02, -0.01
    moves = lateral == "free"
    for atom, (x0, y0) in ((1, (0.1, 0.2)), (2, (-0.1, 0.0))):
        np.testing.assert_allclose(run[f"v_x{atom}"], x0 + moves * 0.5 * fx / m * t ** 2,
                                   rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(run[f"v_y{atom}"], y0 + moves * 0.5 * fy / m * t ** 2,
                                   rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(run[f"v_z{atom}"], 0.3 + 0.1 * t, rtol=1e-12)
    np.testing.assert_allclose(run["v_vx1"], moves * fx / m * t, rtol=1e-12, atol=1e-15)
    if moves:
        assert run["v_x1"][-1] - 0.1 > 0.01, "the free element moved by centimetres"
    np.testing.assert_array_equal(run["v_vz1"], 0.1)
    np.testing.assert_array_equal(run["f_p[1]"], 0.0)


def test_column_and_scale_select_and_scale_a_velocity_column(tmp_path):
    table = write_table(tmp_path / "two.table",
                        [(t, 99.0, v, 7.0) for t, v in ROWS], header="# t v_in v_out other\n")
    (run,) = run_kinematics(tmp_path, "y", f"table {table} column 2 scale -2")
    times, velocities = np.array(ROWS).T
    t = DT * run["Step"]
    np.testing.assert_allclose(run["f_p[2]"], -2 * np.interp(t, times, velocities), rtol=1e-12)
    expected_d = [-2 * integral(times, velocities, 0.0, tk) for tk in t]
    np.testing.assert_allclose(run["f_p[3]"], expected_d, rtol=1e-12, atol=1e-15)


def test_equal_style_variable_gives_the_same_as_the_equivalent_table(tmp_path):
    rows = [(0.0, 0.1), (0.02, 0.5), (0.05, 0.2)]    # rows on step times
    write_table(tmp_path / "v.table", rows)
    runs = {}
    for name, velocity in [("table", f"table {tmp_path / 'v.table'}"), ("variable", "v_v")]:
        deck = KINEMATICS.replace(
            "fix p plate",
            'variable v equal "(time<0.02)*(0.1+20*time)+(time>=0.02)*(0.5-10*(time-0.02))"\n'
            "fix p plate")
        run_deck(deck, tmp_path / name, variables={"axis": "z", "velocity": velocity,
                                                   "nsteps": 50})
        (runs[name],) = read_thermo(tmp_path / name / "log.lammps")
    table, variable = runs["table"], runs["variable"]
    times, velocities = np.array(rows).T
    t = DT * table["Step"]
    np.testing.assert_allclose(table["f_p[2]"], np.interp(t, times, velocities), rtol=1e-12)
    for column in ["f_p[2]", "f_p[3]", "f_p[4]", "v_z1"]:
        np.testing.assert_allclose(variable[column], table[column], rtol=1e-12, atol=1e-15)


def test_time_step_change_between_runs_keeps_the_platen_clock(tmp_path):
    table = write_table(tmp_path / "v.table", ROWS)
    deck = KINEMATICS.replace("run ${nsteps}", "run 20\ntimestep 5e-4\nrun 40")
    run_deck(deck, tmp_path, variables={"axis": "z", "velocity": f"table {table}"})
    first, second = read_thermo(tmp_path / "log.lammps")
    t = 0.02 + 5e-4 * (second["Step"] - 20)
    np.testing.assert_allclose(second["f_p[4]"], t, rtol=1e-13)
    times, velocities = np.array(ROWS).T
    expected_d = [integral(times, velocities, 0.0, tk) for tk in t]
    np.testing.assert_allclose(second["f_p[3]"], expected_d, rtol=1e-12, atol=1e-15)
    assert first["f_p[3]"][-1] == second["f_p[3]"][0]


def test_outside_error_stops_the_run_past_the_table(tmp_path):
    table = write_table(tmp_path / "v.table", ROWS)
    with pytest.raises(LammpsError) as err:
        run_kinematics(tmp_path, "z", f"table {table} outside error")
    assert f"{table}: time 0.051" in err.value.log
    assert "is outside the table [0, 0.05]" in err.value.log


# ---------------------------------------------------------------------------------------------
# the force on two platens joined by one link: Kn u

RA, RB = 1.0e-3, 0.8e-3

TWO = """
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
pair_style concrete gamma 1.5
pair_coeff * * E 30e9 nu 0.2 alpha 3 beta 2 chi 1 T 2.8e6 c 10e6 phi_i 30 phi_c 20 zeta 2
neighbor 0.5e-3 bin
timestep 1e-7
variable zero equal 0
fix pa a platen axis x velocity table ${table} lateral ${lateral}
fix pb b platen axis x velocity v_zero
variable D equal x[2]-x[1]
variable fx1 equal fx[1]
variable fx2 equal fx[2]
thermo_style custom step v_D f_pa[1] f_pb[1] f_pa[3] f_pb[3] v_fx1 v_fx2
thermo_modify format float %.17g
thermo 1
run 300
"""


@pytest.mark.parametrize("lateral", ["held", "free"])
def test_force_of_a_link_on_two_platens_is_kn_u_with_the_documented_sign(tmp_path, lateral):
    # a moves towards b (+x) with 0.01 m/s, slows down, reverses and pulls: compression then
    # tension, below the link's tensile strength; the same force whether a is free across
    # the axis or not (the link is along the axis: no lateral force)
    table = write_table(tmp_path / "v.table", [(0.0, 0.01), (2e-5, -0.01)])
    d0 = RA + RB
    run_deck(TWO, tmp_path, variables={"d0": d0, "table": table, "lateral": lateral})
    (run,) = read_thermo(tmp_path / "log.lammps")
    S = math.pi * min(RA, RB) ** 2
    kn, _ = link_stiffness(RA, RB, d0)
    u = run["v_D"] - d0
    assert u.min() < -4e-8 and u.max() > 9e-8, "compression and tension"
    assert kn * u.max() < 2.8e6 * S, "stays below the tensile strength"
    # the link pushes a towards -x in compression (u < 0) and pulls it towards +x in tension:
    # the force of the specimen on platen a along +x is Kn u; on platen b it is -Kn u
    scale = kn * np.abs(u).max()
    np.testing.assert_allclose(run["f_pa[1]"], kn * u, rtol=1e-9, atol=1e-12 * scale)
    np.testing.assert_allclose(run["f_pb[1]"], -kn * u, rtol=1e-9, atol=1e-12 * scale)
    # the fix does not change the forces on its elements
    np.testing.assert_array_equal(run["v_fx1"], run["f_pa[1]"])
    np.testing.assert_array_equal(run["v_fx2"], run["f_pb[1]"])
    np.testing.assert_allclose(run["f_pa[3]"], -u, rtol=1e-9, atol=1e-20)
    np.testing.assert_array_equal(run["f_pb[3]"], 0.0)


def test_plugin_styles_give_the_same_platen_force(tmp_path):
    table = write_table(tmp_path / "v.table", [(0.0, 0.01), (2e-5, -0.01)])
    variables = {"d0": RA + RB, "table": table, "lateral": "held"}
    out = run_deck(f"plugin load {PLUGIN}\n" + TWO + "fix damp b damping/local 0.1\nrun 1\n",
                   tmp_path / "plugin", variables=variables)
    assert "Loading plugin" in out
    run_deck(TWO + "fix damp b damping/local 0.1\nrun 1\n", tmp_path / "builtin",
             variables=variables)
    plugin = read_thermo(tmp_path / "plugin" / "log.lammps")
    builtin = read_thermo(tmp_path / "builtin" / "log.lammps")
    for a, b in zip(plugin, builtin):
        np.testing.assert_array_equal(a["f_pa[1]"], b["f_pa[1]"])
        np.testing.assert_array_equal(a["v_fx2"], b["v_fx2"])


# a moves across the axis with 1 mm/s at the start; b is a held platen
OSCILLATOR = TWO.replace("fix pa a platen axis x velocity table ${table} lateral ${lateral}",
                         "velocity a set 0 1e-3 0\n"
                         "fix pa a platen axis x velocity v_zero lateral ${lateral}").replace(
    "timestep 1e-7", "timestep 1e-8").replace(
    "thermo_style custom step v_D", "variable y1 equal y[1]\nthermo_style custom step v_y1 v_D").replace(
    "run 300", "run 1200")


@pytest.mark.parametrize("lateral", ["held", "free"])
def test_free_platen_element_on_a_link_oscillates_across_the_axis_at_sqrt_ks_over_m(tmp_path,
                                                                                    lateral):
    """A free platen element linked to a held one, started across the link at v0 = 1 mm/s,
    oscillates on the link's shear spring: y = (v0 / omega) sin(omega t), omega = sqrt(Ks / m)
    (the nanometre amplitude leaves the link's length unchanged to 1e-13). Held: y = 0."""
    d0 = RA + RB
    run_deck(OSCILLATOR, tmp_path, variables={"d0": d0, "lateral": lateral})
    (run,) = read_thermo(tmp_path / "log.lammps")
    _, ks = link_stiffness(RA, RB, d0)
    m = 2500 * 4 / 3 * math.pi * RA ** 3
    omega = math.sqrt(ks / m)
    t = 1e-8 * run["Step"]
    if lateral == "held":
        np.testing.assert_array_equal(run["v_y1"], 0.0)
        return
    amplitude = 1e-3 / omega
    assert omega * t[-1] > 4 * math.pi, "two periods at least"
    # velocity Verlet's phase error (omega dt)^2 / 24 per radian is below 1e-5 here
    np.testing.assert_allclose(run["v_y1"], amplitude * np.sin(omega * t), rtol=0,
                               atol=2e-4 * amplitude)
    # the link hardly turns (amplitude / D0 = 5e-7): its axial force is second order
    assert np.abs(run["f_pa[1]"]).max() < 5e-6 * ks * amplitude


MINIMIZE = """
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
# pair_style concrete refuses minimize: a soft repulsion of range d0 stands in for it,
# E = A (1 + cos(pi r / d0)), F = (pi A / d0) sin(pi r / d0)
pair_style soft ${d0}
pair_coeff * * ${A}
neighbor 0.5e-3 bin
variable zero equal 0
fix pa a platen axis x velocity v_zero
variable x1 equal x[1]
variable D equal x[2]-x[1]
thermo_style custom step v_x1 v_D f_pa[1]
thermo_modify format float %.17g
run 0
displace_atoms a move 3e-8 0 0 units box
min_modify dmax 1e-8
minimize 0 1e-12 1000 10000
"""


def test_platen_stands_still_during_minimization_and_reports_its_force(tmp_path):
    d0 = RA + RB
    amp = 1e-3    # J
    run_deck(MINIMIZE, tmp_path, variables={"d0": d0, "A": amp})
    _, minimization = read_thermo(tmp_path / "log.lammps")
    # the pair 30 nm inside the range of the repulsion pushes the platen towards -x
    D = d0 - 3e-8
    force = math.pi * amp / d0 * math.sin(math.pi * D / d0)
    assert minimization["v_D"][0] == pytest.approx(D, rel=1e-12)
    assert minimization["f_pa[1]"][0] == pytest.approx(-force, rel=1e-6)
    # the platen stays, the free element moves out of range
    np.testing.assert_array_equal(minimization["v_x1"], 3e-8)
    assert minimization["v_D"][-1] == pytest.approx(d0, rel=1e-7)
    assert abs(minimization["f_pa[1]"][-1]) < 1e-3 * force


# ---------------------------------------------------------------------------------------------
# a block compressed between two platens: 1 and 2 ranks, restart

PREP = """
units           si
atom_style      sphere
boundary        f f f
lattice         fcc 2.8284271247461903e-3
region          box block -1 5 -1 5 -1 10
create_box      1 box
region          specimen block 0 4 0 4 0 8
create_atoms    1 region specimen
set             type 1 diameter 2.0e-3
set             type 1 density 3378
write_data      block.data nocoeff
"""

SETTINGS = """
comm_modify     vel yes
neighbor        0.2e-3 bin
neigh_modify    every 10 delay 0 check yes
fix             integrate inner nve
# both faces move inwards, speeding up from 0 to 0.5 m/s over the whole test (1000 steps)
fix             bot bot platen axis z velocity table ${table} lateral ${lateral}
fix             top top platen axis z velocity table ${table} scale -1 lateral ${lateral}
variable        px equal vcm(all,x)*mass(all)
variable        py equal vcm(all,y)*mass(all)
thermo_style    custom step f_bot[1] f_bot[2] f_bot[3] f_top[1] f_top[2] f_top[3] v_px v_py
thermo_modify   format float %.17g
thermo          50
"""

BLOCK = """
units           si
atom_style      sphere
atom_modify     map array
boundary        f f f
processors      ${grid}
read_data       ${datafile}
lattice         fcc 2.8284271247461903e-3
region          bot block INF INF INF INF INF 0.1
region          top block INF INF INF INF 7.9 INF
group           bot region bot
group           top region top
group           inner subtract all bot top
pair_style      concrete gamma 1.5
pair_coeff      * * ${potfile}
timestep        5.0e-8
""" + SETTINGS + """
dump            top top custom 50 top.dump id x y z fz
dump_modify     top format float %.17g
dump            bot bot custom 50 bot.dump id fz
dump_modify     bot format float %.17g
run             ${nsteps}
"""

NSTEPS = 1000


@pytest.fixture(scope="module")
def block_files(tmp_path_factory):
    work = tmp_path_factory.mktemp("blockdata")
    run_deck(PREP, work)
    table = write_table(work / "ramp.table", [(0.0, 0.0), (NSTEPS * 5e-8, 0.5)])
    return {"datafile": work / "block.data", "table": table, "potfile": POT}


def run_block(workdir, files, nprocs=1, grid="* * *", nsteps=NSTEPS, deck=BLOCK, lateral="held"):
    run_deck(deck, workdir, nprocs=nprocs,
             variables=dict(files, grid=grid, nsteps=nsteps, lateral=lateral))
    return read_thermo(Path(workdir) / "log.lammps")


@pytest.fixture(scope="module")
def serial_blocks(tmp_path_factory, block_files):
    """The block between held and between free platens, one rank: {lateral: (workdir, run)}."""
    blocks = {}
    for lateral in ("held", "free"):
        work = tmp_path_factory.mktemp(f"block1-{lateral}")
        (run,) = run_block(work, block_files, lateral=lateral)
        blocks[lateral] = (work, run)
    return blocks


@pytest.fixture(scope="module")
def serial_block(serial_blocks):
    return serial_blocks["held"]


@pytest.mark.parametrize("lateral", ["held", "free"])
def test_block_platen_force_is_the_sum_of_the_forces_on_its_elements(serial_blocks, lateral):
    work, run = serial_blocks[lateral]
    steps = list(run["Step"].astype(int))
    for name in ("top", "bot"):
        frames = read_dump(work / f"{name}.dump")
        assert [f["timestep"] for f in frames] == steps
        dumped = np.array([f["columns"]["fz"].sum() for f in frames])
        force = run[f"f_{name}[1]"]
        np.testing.assert_allclose(force, dumped, rtol=0, atol=1e-12 * np.abs(dumped).max())
    # compression: the specimen pushes the top platen up (+z) and the bottom one down (-z)
    assert run["f_top[1]"][-1] > 0 > run["f_bot[1]"][-1]
    assert run["f_top[1]"][-1] > 100.0


def test_block_platen_moves_as_a_rigid_body(serial_block, block_files):
    work, run = serial_block
    first, last = (sorted_by_id(f) for f in (read_dump(work / "top.dump")[i] for i in (0, -1)))
    expected = -integral([0.0, NSTEPS * 5e-8], [0.0, 0.5], 0.0, NSTEPS * 5e-8)
    assert run["f_top[3]"][-1] == pytest.approx(expected, rel=1e-12)
    assert run["f_bot[3]"][-1] == pytest.approx(-expected, rel=1e-12)
    np.testing.assert_allclose(last["z"] - first["z"], expected, rtol=1e-9)
    np.testing.assert_array_equal(last["x"], first["x"])
    np.testing.assert_array_equal(last["y"], first["y"])


def test_block_between_free_platens_expands_at_its_faces_and_is_less_stiff(serial_blocks):
    """lateral free: the platens move axially as prescribed, like held ones, but their elements
    move outwards across the axis (the Poisson expansion that held faces prevent), and the
    unconfined block carries less axial force for the same shortening."""
    work, run = serial_blocks["free"]
    _, held = serial_blocks["held"]
    np.testing.assert_array_equal(run["f_top[3]"], held["f_top[3]"])
    np.testing.assert_array_equal(run["f_bot[3]"], held["f_bot[3]"])
    first, last = (sorted_by_id(f) for f in (read_dump(work / "top.dump")[i] for i in (0, -1)))
    np.testing.assert_allclose(last["z"] - first["z"], run["f_top[3]"][-1], rtol=1e-9)
    centre = np.array([2.0, 2.0]) * 2.8284271247461903e-3
    r0 = np.column_stack([first["x"], first["y"]]) - centre
    r1 = np.column_stack([last["x"], last["y"]]) - centre
    radial = np.sum((r1 - r0) * r0, axis=1) / np.maximum(np.sum(r0 * r0, axis=1), 1e-30)
    assert radial.mean() > 0, "the face expands"
    assert np.abs(r1 - r0).max() > 1e-3 * np.abs(run["f_top[3]"][-1])
    assert 0 < run["f_top[1]"][-1] < held["f_top[1]"][-1]
    assert 0 < -run["f_bot[1]"][-1] < -held["f_bot[1]"][-1]


DRIFT = BLOCK.replace("fix             integrate inner nve",
                      "velocity        all set 0.02 -0.01 0\nfix             integrate inner nve")


def test_block_between_free_platens_conserves_its_lateral_momentum(tmp_path, block_files):
    """Every element starts with (0.02, -0.01) m/s across the axis. Between free platens no
    lateral force acts from outside: the lateral momentum stays M v0 (the pair forces are
    equal and opposite, the platens integrate theirs like fix nve does) while the block is
    compressed; held platens stop their elements and the momentum changes."""
    free = run_block(tmp_path / "free", block_files, deck=DRIFT, lateral="free")[0]
    held = run_block(tmp_path / "held", block_files, deck=DRIFT, lateral="held")[0]
    p0x, p0y = free["v_px"][0], free["v_py"][0]
    assert free["f_top[1]"][-1] > 100.0, "the block is loaded"
    np.testing.assert_allclose(free["v_px"], p0x, rtol=1e-10)
    np.testing.assert_allclose(free["v_py"], p0y, rtol=1e-10)
    assert p0x == pytest.approx(-2 * p0y, rel=1e-12) and p0x > 0
    # held platens stop their elements at the setup: what is left is the inner elements'
    # momentum (all elements have the same mass)
    z = read_sphere_data(block_files["datafile"])["x"][:, 2] / 2.8284271247461903e-3
    inner = np.sum((z > 0.1) & (z < 7.9)) / len(z)
    assert 0.8 < inner < 0.95
    assert held["v_px"][0] == pytest.approx(inner * p0x, rel=1e-12)


@pytest.mark.parametrize("grid, lateral", [("1 1 2", "held"), ("2 1 1", "held"),
                                           ("1 1 2", "free"), ("2 1 1", "free")])
def test_block_platen_forces_on_two_ranks_match_one_rank(tmp_path, serial_blocks, block_files,
                                                         grid, lateral):
    _, ref = serial_blocks[lateral]
    (run,) = run_block(tmp_path, block_files, nprocs=2, grid=grid, lateral=lateral)
    for name in ("top", "bot"):
        scale = np.abs(ref[f"f_{name}[1]"]).max()
        np.testing.assert_allclose(run[f"f_{name}[1]"], ref[f"f_{name}[1]"], rtol=0,
                                   atol=1e-9 * scale)
        np.testing.assert_array_equal(run[f"f_{name}[3]"], ref[f"f_{name}[3]"])


RESTART = """
read_restart    half.restart
""" + SETTINGS + """
run             ${half}
"""


@pytest.mark.parametrize("nprocs, lateral", [(1, "held"), (2, "held"), (1, "free"), (2, "free")])
def test_block_restart_continues_time_origin_displacement_and_force(tmp_path, serial_blocks,
                                                                    block_files, nprocs, lateral):
    _, ref = serial_blocks[lateral]
    first = BLOCK.replace("run             ${nsteps}",
                          "run             ${nsteps}\nwrite_restart   half.restart")
    run_block(tmp_path, block_files, nprocs=nprocs, nsteps=NSTEPS // 2, deck=first,
              lateral=lateral)
    out = run_deck(RESTART, tmp_path, nprocs=nprocs,
                   variables={"table": block_files["table"], "half": NSTEPS // 2,
                              "lateral": lateral})
    assert "the restart file was written with lateral" not in out
    (run,) = read_thermo(tmp_path / "log.lammps")
    assert run["Step"][-1] == NSTEPS
    for name in ("top", "bot"):
        for k in (1, 2, 3):
            column = f"f_{name}[{k}]"
            np.testing.assert_allclose(run[column][-1], ref[column][-1], rtol=1e-10)


def test_restart_with_another_lateral_mode_is_warned_about(tmp_path, block_files):
    first = BLOCK.replace("run             ${nsteps}",
                          "run             ${nsteps}\nwrite_restart   half.restart")
    run_block(tmp_path, block_files, nsteps=10, deck=first, lateral="free")
    out = run_deck(RESTART, tmp_path, variables={"table": block_files["table"], "half": 10,
                                                 "lateral": "held"})
    assert ("Fix platen bot: the restart file was written with lateral free, the fix is now "
            "defined with lateral held: lateral held applies") in out


def test_compression_example_runs_with_opposite_forces_on_the_two_platens(tmp_path):
    example = ROOT / "examples" / "compression"
    (tmp_path / "ramp.table").write_text((example / "ramp.table").read_text())
    run_deck((example / "in.compression").read_text(), tmp_path,
             variables={"nsteps": 2000, "potfile": POT})
    (run,) = read_thermo(tmp_path / "log.lammps")
    top, bot = run["f_top[1]"][1:], run["f_bot[1]"][1:]
    assert np.all(np.diff(run["v_stress"]) > 0) and top[-1] > 1000.0
    # the block and its loading are symmetric about its mid-plane: opposite platen forces
    np.testing.assert_allclose(-bot, top, rtol=1e-6)
    assert (tmp_path / "stress_strain.txt").exists()


# ---------------------------------------------------------------------------------------------
# damping/local

ONE = """
units si
atom_style sphere
atom_modify map array
boundary f f f
region box block -1 1 -1 1 -1 1
create_box 1 box
create_atoms 1 single 0 0 0
set atom 1 diameter 0.01
set atom 1 density 2500
velocity all set ${vx} ${vy} 0
fix nve all nve
fix push all addforce ${fx} ${fy} 0
fix damp all damping/local ${lambda}
timestep 1e-3
variable x1 equal x[1]
variable y1 equal y[1]
variable vx1 equal vx[1]
variable vy1 equal vy[1]
thermo_style custom step v_x1 v_y1 v_vx1 v_vy1
thermo_modify format float %.17g
thermo 1
run 100
"""


def test_damped_element_under_constant_force_accelerates_at_one_minus_lambda_f_over_m(tmp_path):
    lam, vx, vy, fx, fy = 0.4, 0.1, 0.5, 0.02, -0.002
    run_deck(ONE, tmp_path, variables={"lambda": lam, "vx": vx, "vy": vy, "fx": fx, "fy": fy})
    (run,) = read_thermo(tmp_path / "log.lammps")
    m = 2500 * 4 / 3 * math.pi * 0.005 ** 3
    t = DT * run["Step"]
    # x: force along the motion, acceleration (1 - lambda) F/m
    ax = (1 - lam) * fx / m
    np.testing.assert_allclose(run["v_vx1"], vx + ax * t, rtol=1e-12)
    np.testing.assert_allclose(run["v_x1"], vx * t + 0.5 * ax * t ** 2, rtol=1e-12, atol=1e-16)
    # y: force against the motion (the element still moves in +y), deceleration (1 + lambda) F/m
    ay = (1 + lam) * fy / m
    assert np.all(run["v_vy1"] > 0)
    np.testing.assert_allclose(run["v_vy1"], vy + ay * t, rtol=1e-12)
    np.testing.assert_allclose(run["v_y1"], vy * t + 0.5 * ay * t ** 2, rtol=1e-12, atol=1e-16)


PAIR = """
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -0.01 0.02 -0.01 0.01 -0.01 0.01
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single 2.0e-3 0 0
set atom * diameter 2.0e-3
set atom * density 2500
pair_style concrete gamma 1.5
pair_coeff * * ${potfile}
neighbor 0.5e-3 bin
timestep 1e-8
velocity all set 0.01 0.003 -0.002
set atom 2 vx -0.01
fix nve all nve
${damping}
variable x1 equal x[1]
variable x2 equal x[2]
variable y2 equal y[2]
thermo_style custom step pe ke etotal v_x1 v_x2 v_y2
thermo_modify format float %.17g
thermo 10
run 3000
"""


def run_pair(workdir, damping):
    run_deck(PAIR, workdir, variables={"potfile": POT, "damping": damping})
    (run,) = read_thermo(Path(workdir) / "log.lammps")
    return run


def test_damped_oscillating_pair_loses_energy_undamped_one_conserves_it(tmp_path):
    free = run_pair(tmp_path / "free", "")
    damped = run_pair(tmp_path / "damped", "fix damp all damping/local 0.2")
    # relative to the vibration energy: the pair also drifts as a whole (0.003, -0.002 m/s)
    drift = 2 * 0.5 * (2500 * 4 / 3 * math.pi * 1e-9) * (0.003 ** 2 + 0.002 ** 2)
    vibration = free["TotEng"][0] - drift
    assert free["PotEng"].max() > 0.4 * vibration, "the pair must oscillate"
    np.testing.assert_allclose(free["TotEng"], free["TotEng"][0], rtol=0, atol=1e-3 * vibration)
    # damping drains the vibration; the uniform drift, on which no force acts, is not damped
    assert damped["TotEng"][-1] - drift < 0.05 * vibration
    assert np.all(np.diff(damped["TotEng"]) <= 1e-9 * vibration)


def test_damping_local_agrees_with_lammps_damping_cundall(tmp_path):
    # the same law (except at v = 0 exactly, which does not occur here), coded independently
    # in LAMMPS's GRANULAR package
    ours = run_pair(tmp_path / "local", "fix damp all damping/local 0.3")
    lammps = run_pair(tmp_path / "cundall", "fix damp all damping/cundall 0.3 0.0")
    for column in ["v_x1", "v_x2", "v_y2", "TotEng"]:
        np.testing.assert_allclose(ours[column], lammps[column], rtol=1e-12, atol=1e-18)


# ---------------------------------------------------------------------------------------------
# bad input

BAD_BASE = """
units si
atom_style sphere
atom_modify map array
boundary f f f
region box block -1 1 -1 1 -1 1
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single 0.5 0 0
set atom * diameter 0.01
set atom * density 2500
group plate id 1
variable zero equal 0
variable peratom atom 0.1*x
{extra}
fix p plate platen {args}
run 10
"""


@pytest.fixture
def good_table(tmp_path):
    return write_table(tmp_path / "good.table", ROWS)


@pytest.mark.parametrize("args, extra, message", [
    ("axis w velocity v_zero", "", "Fix platen: axis 'w' must be x, y or z"),
    ("velocity v_zero", "", "missing keyword 'axis x|y|z'"),
    ("axis z", "", "missing keyword 'velocity table FILE' or 'velocity v_name'"),
    ("axis z velocity", "", "fix platen velocity"),
    ("axis z velocity table", "", "fix platen velocity table"),
    ("axis z velocity fast", "", "velocity 'fast' must be 'table FILE' or 'v_name'"),
    ("axis z velocity v_nothing", "", "variable 'nothing' of 'velocity v_nothing' does not exist"),
    ("axis z velocity v_peratom", "", "'velocity v_peratom' must be equal-style"),
    ("axis z velocity v_zero shift 1", "", "keyword 'shift' applies to 'velocity table' only"),
    ("axis z velocity v_zero speed 1", "", "unknown keyword 'speed'"),
    ("axis z velocity v_zero lateral slip", "", "lateral 'slip' must be 'held' or 'free'"),
    ("axis z velocity v_zero lateral", "", "fix platen lateral"),
    ("axis z velocity table /nonexistent/v.table", "",
     "cannot open velocity table '/nonexistent/v.table'"),
    ("axis z velocity table {table} outside wrap", "",
     "outside 'wrap' must be 'hold', 'zero' or 'error'"),
    ("axis z velocity table {table} column 0", "", "column 0 must be >= 1"),
    ("axis z velocity v_zero", "fix integrate all nve",
     "Fix platen p: 1 of its elements are also integrated by fix integrate (nve)"),
])
def test_bad_platen_input_is_named(tmp_path, good_table, args, extra, message):
    deck = BAD_BASE.format(args=args.format(table=good_table), extra=extra)
    with pytest.raises(LammpsError) as err:
        run_deck(deck, tmp_path)
    assert message in err.value.log


@pytest.mark.parametrize("text, column, message", [
    ("0 1\n", 1, "{path}: a velocity table needs at least two rows, it has 1"),
    ("# only a comment\n\n", 1, "a velocity table needs at least two rows, it has 0"),
    ("0 1\n# comment\n0.2 1\n0.1 1\n", 1, "{path}:4: time 0.1 does not increase (previous row: 0.2)"),
    ("0 1\n0.1 fast\n", 1, "{path}:2: 'fast' is not a number"),
    ("0 1\n0.1 2\n", 2, "{path}:1: no velocity column 2"),
])
def test_bad_table_names_file_and_line(tmp_path, text, column, message):
    path = tmp_path / "bad.table"
    path.write_text(text)
    deck = BAD_BASE.format(args=f"axis z velocity table {path} column {column}", extra="")
    with pytest.raises(LammpsError) as err:
        run_deck(deck, tmp_path)
    assert message.format(path=path) in err.value.log


@pytest.mark.parametrize("args, message", [
    ("0.2 torque maybe", "Expected boolean parameter instead of 'maybe'"),
    ("0.2 spin yes", "Fix damping/local: unknown keyword 'spin' (expected 'torque')"),
    ("1.0", "Fix damping/local: lambda = 1 must lie in [0, 1)"),
    ("-0.1", "Fix damping/local: lambda = -0.1 must lie in [0, 1)"),
    ("", "Fix damping/local expects the damping coefficient"),
    ("0.2 0.3", "Fix damping/local expects the damping coefficient"),
    ("strong", "strong"),
])
def test_bad_damping_input_is_named(tmp_path, args, message):
    deck = BAD_BASE.format(args="axis z velocity v_zero", extra=f"fix d all damping/local {args}")
    with pytest.raises(LammpsError) as err:
        run_deck(deck, tmp_path)
    assert message in err.value.log


def test_force_fix_before_the_platen_is_warned_about(tmp_path):
    deck = BAD_BASE.format(args="axis z velocity v_zero", extra="fix d all damping/local 0.4")
    out = run_deck(deck, tmp_path)
    assert "fix d (damping/local) is defined before it and changes the forces on 1" in out
    after = BAD_BASE.format(args="axis z velocity v_zero", extra="") + \
        "fix d all damping/local 0.4\nrun 1\n"
    assert "is defined before it" not in run_deck(after, tmp_path / "after")
