"""SHPB signals (concretedem.shpb, the `signals` subcommand) on synthetic records of a
linear-elastic specimen in equilibrium: the gauge strains are built here from an assumed stress
history, through the 1D face relations written out below and a dispersive propagation to the
gauges done here, and the tool must give back the specimen's modulus, forces and velocities.
"""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from concretedem import dispersion, shpb, shpb_signals

TOOL = Path(__file__).resolve().parents[2] / "tools" / "shpb_signals.py"

# steel bars of 40 mm, gauges 1.5 m and 0.5 m from the faces; the paper's specimen
E_B, RHO_B, NU_B, D_B = 200e9, 7850.0, 0.29, 0.040
A_B = np.pi * D_B**2 / 4
C_B = np.sqrt(E_B / RHO_B)
L_IN, L_OUT = 1.5, 0.5
L_S, D_S = 0.036, 0.036
A_S = np.pi * D_S**2 / 4
E_S = 30e9                       # the specimen's modulus to recover
DT = 2e-7
T = np.arange(15000) * DT        # 3 ms
START = 1000e-6                  # the incident pulse reaches the input face


def stress_history(t, peak=40e6, rise=30e-6, hold=150e-6):
    """sigma(t) of the specimen (Pa): cos^2 rise from START, plateau, cos^2 fall."""
    def ramp(u):
        return np.where(u <= 0, 0.0, np.where(u >= 1, 1.0, np.sin(0.5 * np.pi * u) ** 2))
    return peak * (ramp((t - START) / rise) - ramp((t - START - rise - hold) / rise))


def face_waves_of_elastic_specimen(t):
    """eps_i, eps_r, eps_t at the faces for a specimen in equilibrium with sigma = E_S eps:
    F_in = F_out = sigma A_S = A_B E_B eps_t, V_out = C_B eps_t, V_in = V_out + L_S deps/dt,
    and from F_in = A_B E_B (eps_i + eps_r), V_in = C_B (eps_i - eps_r)."""
    sigma = stress_history(t)
    strain_rate = np.gradient(sigma, t) / E_S
    eps_t = sigma * A_S / (A_B * E_B)
    V_in = C_B * eps_t + L_S * strain_rate
    return (eps_t + V_in / C_B) / 2, (eps_t - V_in / C_B) / 2, eps_t, sigma, strain_rate


def propagate(x, dt, distance, c_of_f):
    """The test's own propagation along a bar with phase velocity c(|f|): full complex FFT,
    zero padding to 4 lengths, each component delayed by distance / c(|f|)."""
    n = x.size
    X = np.fft.fft(x, 4 * n)
    f = np.fft.fftfreq(4 * n, dt)
    return np.fft.ifft(X * np.exp(-2j * np.pi * f * distance / c_of_f(np.abs(f)))).real[:n]


def gauge_record(path, c_of_f, header="# time eps_i eps_r eps_t\n"):
    """Writes the gauge record of the elastic specimen; the incident wave reached the input
    gauge L_IN before the face, the reflected and transmitted ones reach their gauges after."""
    eps_i, eps_r, eps_t, _, _ = face_waves_of_elastic_specimen(T)
    g_i = propagate(eps_i, DT, -L_IN, c_of_f)
    g_r = propagate(eps_r, DT, +L_IN, c_of_f)
    g_t = propagate(eps_t, DT, +L_OUT, c_of_f)
    with open(path, "w") as fh:
        fh.write(header)
        np.savetxt(fh, np.column_stack([T, g_i, g_r, g_t]), fmt="%.12e")
    return path


BAR = dispersion.Bar(E_B, RHO_B, NU_B, D_B / 2)


def args_for(path, *extra):
    return shpb_signals.build_parser().parse_args(
        [str(path), "--bar-E", str(E_B), "--bar-rho", str(RHO_B), "--bar-nu", str(NU_B),
         "--bar-diameter", str(D_B), "--gauge-in", str(L_IN), "--gauge-out", str(L_OUT),
         "--specimen-length", str(L_S), "--specimen-diameter", str(D_S), *extra])


def loading_modulus(signals, k):
    """Slope of sigma_k (MPa) against strain_k over the rise, 10 % to 90 % of the peak (Pa)."""
    s = signals[f"sigma_{k}"]
    rising = np.arange(s.size) < np.argmax(s)
    use = rising & (s > 0.1 * s.max()) & (s < 0.9 * s.max())
    return np.polyfit(signals[f"strain_{k}"][use], s[use], 1)[0] * 1e6


def read_table_like_loading_h(path, column=1):
    """read_velocity_table of src/loading.h, rule by rule: '#' to the end of the line is a
    comment, blank lines are skipped, each other line is numbers (strtod: the whole word, no
    nan, no overflow or underflow to a subnormal), at least column + 1 of them; at least two
    rows, all finite, times strictly increasing."""
    time, velocity = [], []
    for number, line in enumerate(Path(path).read_text().splitlines(), start=1):
        words = line.split("#", 1)[0].split()
        if not words:
            continue
        values = [float(w) for w in words]
        for v in values:
            assert v == v, f"{path}:{number}: nan"
            assert v == 0.0 or abs(v) >= np.finfo(float).tiny, f"{path}:{number}: ERANGE"
        assert len(values) >= column + 1, f"{path}:{number}: no velocity column {column}"
        time.append(values[0])
        velocity.append(values[column])
    assert len(time) >= 2
    assert np.all(np.isfinite(time)) and np.all(np.isfinite(velocity))
    assert np.all(np.diff(time) > 0), f"{path}: times do not increase"
    return np.array(time), np.array(velocity)


# ---------------------------------------------------------------------------------------
# the face relations and the three analyses, on waves given at the faces


def test_face_quantities_of_an_elastic_specimen_give_its_modulus():
    eps_i, eps_r, eps_t, sigma, rate = face_waves_of_elastic_specimen(T)
    faces = shpb.FaceWaves(T, eps_i, eps_r, eps_t)
    q = shpb.wave_analyses(faces, BAR, L_S, A_S)
    # compression positive: the incident pushes, the reflection is tensile
    assert eps_i.max() > 0 and eps_t.max() > 0 and eps_r.min() < 0
    np.testing.assert_allclose(q["F_in"], sigma * A_S, atol=1e-9 * sigma.max() * A_S)
    np.testing.assert_allclose(q["F_out"], sigma * A_S, atol=1e-9 * sigma.max() * A_S)
    np.testing.assert_allclose(q["V_in"] - q["V_out"], L_S * rate, atol=1e-9)
    for k in "123":
        np.testing.assert_allclose(q[f"sigma_{k}"], sigma, atol=1e-6 * sigma.max())
        np.testing.assert_allclose(q[f"edot_{k}"], rate, atol=1e-6 * rate.max())
        # the strain integrates the rate from the start of the pulse: sigma / E_S
        np.testing.assert_allclose(q[f"strain_{k}"], sigma / E_S, atol=2e-3 * sigma.max() / E_S)
    on = sigma > 0.2 * sigma.max()
    np.testing.assert_allclose(q["R"][on], 1.0, atol=1e-9)
    assert np.all(np.isnan(q["R"][T < START]))


def test_out_of_equilibrium_the_analyses_differ_and_R_shows_it():
    # an output force 20 % low: the one-wave stress sees it, the two-wave does not
    eps_i, eps_r, eps_t, sigma, _ = face_waves_of_elastic_specimen(T)
    q = shpb.wave_analyses(shpb.FaceWaves(T, eps_i, eps_r, 0.8 * eps_t), BAR, L_S, A_S)
    peak = np.argmax(sigma)
    assert q["sigma_1"][peak] == pytest.approx(0.8 * sigma[peak], rel=1e-9)
    assert q["sigma_2"][peak] == pytest.approx(sigma[peak], rel=1e-9)
    assert q["sigma_3"][peak] == pytest.approx(0.9 * sigma[peak], rel=1e-9)
    assert q["R"][peak] == pytest.approx(0.8, rel=1e-9)
    # three-wave rate: c_b (eps_i - eps_r - eps_t) / l_s, larger than the one-wave rate now
    assert q["edot_3"][peak] == pytest.approx(C_B * (eps_i - eps_r - 0.8 * eps_t)[peak] / L_S)


# ---------------------------------------------------------------------------------------
# the whole chain from gauge records


def test_dispersed_gauge_records_give_back_the_specimen_modulus(tmp_path):
    record = gauge_record(tmp_path / "rec.txt", BAR.phase_velocity)
    assert shpb_signals.main(args_for(record, "--out", str(tmp_path / "run"))) == 0
    s = shpb.read_signals(tmp_path / "run.signals.txt")
    for k in "123":
        # measured: 30.0033 GPa for each of the three analyses (0.011 %)
        assert loading_modulus(s, k) == pytest.approx(E_S, rel=0.01)
    _, _, _, sigma, _ = face_waves_of_elastic_specimen(T)
    F = sigma * A_S
    assert np.max(np.abs(s["F_in"] - F)) < 0.01 * F.max()
    assert np.max(np.abs(s["F_out"] - F)) < 0.01 * F.max()


def test_without_the_correction_the_dispersed_records_give_oscillating_forces(tmp_path):
    record = gauge_record(tmp_path / "rec.txt", BAR.phase_velocity)
    assert shpb_signals.main(args_for(record, "--no-dispersion",
                                      "--out", str(tmp_path / "nd"))) == 0
    assert shpb_signals.main(args_for(record, "--out", str(tmp_path / "d"))) == 0
    _, _, _, sigma, _ = face_waves_of_elastic_specimen(T)
    F = sigma * A_S

    def force_error(prefix):
        s = shpb.read_signals(tmp_path / f"{prefix}.signals.txt")
        return max(np.max(np.abs(s["F_in"] - F)), np.max(np.abs(s["F_out"] - F))) / F.max()

    corrected, uncorrected = force_error("d"), force_error("nd")
    assert corrected < 0.01                       # measured: 1.4e-7
    assert uncorrected > 10 * corrected           # measured: 0.72
    assert uncorrected > 0.02


def test_velocity_tables_read_back_with_the_rules_of_fix_platen(tmp_path):
    record = gauge_record(tmp_path / "rec.txt", BAR.phase_velocity)
    assert shpb_signals.main(args_for(record, "--out", str(tmp_path / "run"))) == 0
    s = shpb.read_signals(tmp_path / "run.signals.txt")
    t_in, v_in = read_table_like_loading_h(tmp_path / "run.input.table")
    t_out, v_out = read_table_like_loading_h(tmp_path / "run.output.table")
    # time 0 is the start (foot) of the incident pulse at the input face
    assert t_in[0] == 0.0 and np.array_equal(t_in, t_out)
    origin = T[np.searchsorted(T, START)] - DT   # the sample before the pulse rises
    assert abs((s["time"][-1] - t_in[-1]) - origin) <= 1.01 * DT
    rows = s["time"] >= s["time"][-1] - t_in[-1] - 1e-12
    np.testing.assert_allclose(v_in, s["V_in"][rows], rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(v_out, s["V_out"][rows], rtol=1e-8, atol=1e-12)
    assert abs(v_in[0]) < 0.01 * v_in.max() and v_in.max() > 1.0   # starts at rest, m/s
    # direction '-': the input bar pushes towards -axis, the tables change sign
    assert shpb_signals.main(args_for(record, "--direction", "-",
                                      "--out", str(tmp_path / "neg"))) == 0
    _, w_in = read_table_like_loading_h(tmp_path / "neg.input.table")
    np.testing.assert_array_equal(w_in, -v_in)


def test_the_virtual_bars_own_signals_through_the_tool(tmp_path):
    """SPEC Section 6: gauges at L_g on 1D bars, eps_i advanced by L_g/c_b, eps_r and eps_t
    delayed by it, written as by fix ave/time (TimeStep first, time in the second column)."""
    L_g = 1.0
    eps_i, eps_r, eps_t, sigma, _ = face_waves_of_elastic_specimen(T)
    tau = L_g / C_B

    def delayed(x, d):
        return np.interp(T - d, T, x, left=0.0, right=0.0)

    rows = np.column_stack([np.arange(T.size) * 10, T, delayed(eps_i, -tau),
                            delayed(eps_r, tau), delayed(eps_t, tau)])
    path = tmp_path / "gauges.txt"
    with open(path, "w") as fh:
        fh.write("# Time-averaged data for fix bars\n# TimeStep v_t v_ei v_er v_et\n")
        np.savetxt(fh, rows, fmt="%d %.10g %.10g %.10g %.10g")
    args = shpb_signals.build_parser().parse_args(
        [str(path), "--bar-E", str(E_B), "--bar-rho", str(RHO_B), "--bar-diameter", str(D_B),
         "--gauge-in", str(L_g), "--gauge-out", str(L_g), "--specimen-length", str(L_S),
         "--specimen-diameter", str(D_S), "--no-dispersion", "--columns", "2,3,4,5",
         "--out", str(tmp_path / "virtual")])
    assert shpb_signals.main(args) == 0
    s = shpb.read_signals(tmp_path / "virtual.signals.txt")
    F = sigma * A_S
    assert np.max(np.abs(s["F_in"] - F)) < 1e-3 * F.max()
    assert np.max(np.abs(s["F_out"] - F)) < 1e-3 * F.max()
    for k in "123":
        assert loading_modulus(s, k) == pytest.approx(E_S, rel=0.01)
    # the TimeStep column with the time step as the time scale gives the same result
    args.columns, args.time_scale, args.out = "1,3,4,5", DT / 10, str(tmp_path / "steps")
    assert shpb_signals.main(args) == 0
    s2 = shpb.read_signals(tmp_path / "steps.signals.txt")
    np.testing.assert_allclose(s2["F_in"], s["F_in"], atol=1e-6 * F.max())


def test_fronts_alignment_moves_reflected_and_transmitted_fronts(tmp_path):
    def pulse(t0):
        return stress_history(T - t0 + START) / 40e6

    # reflected 7 us late, transmitted 3 us late: aligned onto the incident front, the
    # transmitted one a transit time of 2 us after it
    faces = shpb.FaceWaves(T, pulse(0.0), -0.5 * pulse(7e-6), 0.3 * pulse(3e-6))
    aligned = shpb.align_fronts(faces, transit_time=2e-6)
    np.testing.assert_array_equal(aligned.eps_i, faces.eps_i)
    np.testing.assert_allclose(aligned.eps_r, -0.5 * pulse(0.0), atol=1e-3)
    np.testing.assert_allclose(aligned.eps_t, 0.3 * pulse(2e-6), atol=1e-3)
    assert np.max(np.abs(faces.eps_r + 0.5 * pulse(0.0))) > 0.1   # it was off
    # and through the command line
    record = gauge_record(tmp_path / "rec.txt", lambda f: np.full(f.shape, C_B))
    assert shpb_signals.main(args_for(record, "--no-dispersion", "--align", "fronts",
                                      "--transit-time", "1e-6",
                                      "--out", str(tmp_path / "al"))) == 0


def test_window_keeps_each_pulse_and_drops_what_comes_later():
    t = np.arange(5000) * 1e-6
    pulse = stress_history(t - 200e-6 + START) / 40e6         # from 200 us, 210 us long
    echo = 0.5 * stress_history(t - 3000e-6 + START) / 40e6   # a later reflection
    record = shpb.GaugeRecord(t, pulse + echo, -(pulse + echo), 0.5 * (pulse + echo))
    w = shpb.window_pulses(record)
    for got, scale in ((w.eps_i, 1.0), (w.eps_r, -1.0), (w.eps_t, 0.5)):
        np.testing.assert_allclose(got, scale * pulse, atol=1e-12)
    # the window itself: 1 inside, cos^2 tapers, 0 outside
    x = shpb.window(t, np.ones_like(t), 1e-3, 1e-3, 1e-4)
    assert x[t.searchsorted(0.9e-3 - 1e-7)] == 0.0 and x[t.searchsorted(1.5e-3)] == 1.0
    assert x[t.searchsorted(0.95e-3)] == pytest.approx(0.5, abs=0.02)
    assert x[t.searchsorted(2.2e-3)] == 0.0


def test_plot_writes_a_png(tmp_path):
    record = gauge_record(tmp_path / "rec.txt", lambda f: np.full(f.shape, C_B))
    assert shpb_signals.main(args_for(record, "--no-dispersion", "--plot",
                                      "--out", str(tmp_path / "fig"))) == 0
    assert (tmp_path / "fig.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# ---------------------------------------------------------------------------------------
# the reader and the command line


def write(tmp_path, text, name="r.txt"):
    p = tmp_path / name
    p.write_text(text)
    return p


GOOD = "# t ei er et\n0 0 0 0\n1e-6 1 2 3\n\n2e-6 1 2 3   # ok\n3e-6 0 0 0\n"


def test_reader_reads_comments_blank_lines_and_columns(tmp_path):
    r = shpb.read_gauge_record(write(tmp_path, GOOD))
    np.testing.assert_allclose(r.time, [0, 1e-6, 2e-6, 3e-6])
    np.testing.assert_array_equal(r.eps_t, [0, 3, 3, 0])
    assert r.dt == pytest.approx(1e-6)
    r = shpb.read_gauge_record(write(tmp_path, GOOD), columns=(1, 4, 3, 2), strain_scale=1e-6)
    np.testing.assert_allclose(r.eps_i, [0, 3e-6, 3e-6, 0])


@pytest.mark.parametrize("text, message", [
    (GOOD.replace("1e-6 1 2 3", "1e-6 1 x 3"), r"r\.txt:3: 'x' is not a number"),
    (GOOD.replace("1e-6 1 2 3", "1e-6 1 2"), r"r\.txt:3: 3 value\(s\), the first data line has 4"),
    ("0 0 0\n1 1 1\n", r"r\.txt:1: 3 value\(s\), but column 4 is needed"),
    (GOOD.replace("2e-6 1 2 3", "1e-6 1 2 3"), r"r\.txt:5: time 1e-06 does not increase"),
    (GOOD.replace("3e-6 0 0 0", "3.5e-6 0 0 0"),
     r"r\.txt:6: time step 1.5e-06 differs .*uniform sampling"),
    (GOOD.replace("1e-6 1 2 3", "1e-6 1 nan 3"), r"r\.txt:3: 'nan' is not a finite number"),
    ("# nothing\n0 0 0 0\n", r"r\.txt: 1 data line\(s\), at least 4"),
])
def test_reader_names_file_and_line_of_a_bad_row(tmp_path, text, message):
    with pytest.raises(ValueError, match=message):
        shpb.read_gauge_record(write(tmp_path, text))


def run_tool(*argv):
    return subprocess.run([sys.executable, str(TOOL), *argv], capture_output=True, text=True)


BAR_ARGS = ["--bar-E", "200e9", "--bar-rho", "7850", "--bar-nu", "0.29", "--bar-diameter",
            "0.04", "--gauge-in", "1", "--gauge-out", "1", "--specimen-length", "0.036",
            "--specimen-diameter", "0.036"]


def test_missing_or_malformed_input_exits_2_with_one_line(tmp_path):
    missing = run_tool(str(tmp_path / "nope.txt"), *BAR_ARGS)
    assert missing.returncode == 2
    assert "nope.txt" in missing.stderr and "Traceback" not in missing.stderr
    assert len(missing.stderr.strip().splitlines()) == 1
    bad = run_tool(str(write(tmp_path, GOOD.replace("1e-6 1 2 3", "1e-6 1 x 3"))), *BAR_ARGS)
    assert bad.returncode == 2 and "Traceback" not in bad.stderr
    assert bad.stderr.strip().endswith("r.txt:3: 'x' is not a number")
    no_nu = run_tool(str(write(tmp_path, GOOD)), *[a for a in BAR_ARGS if a not in
                                                   ("--bar-nu", "0.29")])
    assert no_nu.returncode == 2 and "--bar-nu" in no_nu.stderr


def test_help_lists_every_option_with_its_default():
    result = run_tool("--help")
    assert result.returncode == 0
    parser = shpb_signals.build_parser()
    for action in parser._actions:
        for option in action.option_strings:
            assert option in result.stdout
        if action.option_strings and not action.required and action.dest != "help" \
                and not isinstance(action.const, bool) and action.default is not None:
            default = (f"{action.default:g}" if isinstance(action.default, float)
                       else action.default)
            # the option's own entry of the printed help (cdem's formatter adds the default):
            # its line in the options list and the indented lines after it
            lines = result.stdout.splitlines()
            start = next(k for k, ln in enumerate(lines)
                         if ln.lstrip().startswith(action.option_strings[-1] + " ")
                         or ln.strip() == action.option_strings[-1])
            end = start + 1
            while end < len(lines) and lines[end].startswith(" " * 10):
                end += 1
            entry = " ".join(" ".join(lines[start:end]).split())
            assert f"(default: {default}" in entry, entry


def test_register_adds_the_signals_subcommand():
    import argparse
    top = argparse.ArgumentParser(prog="concretedem")
    sub = top.add_subparsers(dest="command")
    shpb_signals.register(sub)
    args = top.parse_args(["signals", "x.txt", *BAR_ARGS])
    assert args.command == "signals" and args.func is shpb_signals.main
    assert args.bar_E == 200e9 and not args.no_dispersion


# ---------------------------------------------------------------------------------------------
# the record's length and the dispersion correction

def slowest_group_velocity_ratio(nu):
    """min c_g / c0 of the first mode, c_g = c + k dc/dk, from the direct root solver at
    wavelengths around the minimum (no table), by central differences in K = k a."""
    K = np.linspace(0.6, 4.0, 341)
    xi = dispersion.first_mode_ratio_at_wavelength(K / (2 * np.pi), nu)
    return float(np.min(xi + K * np.gradient(xi, K)))


def test_slowest_group_velocity_of_the_first_mode():
    g = slowest_group_velocity_ratio(NU_B)
    assert dispersion.minimum_group_velocity_ratio(NU_B) == pytest.approx(g, rel=2e-3)
    assert 0.35 < g < 0.42          # about 0.38 c0 for steel: 2.6 L_g / c0 of shift
    assert dispersion.minimum_group_velocity(dispersion.Bar(E_B, RHO_B, None, D_B / 2)) == C_B


def _loading_end_at_the_face(threshold=0.05):
    eps_i = face_waves_of_elastic_specimen(T)[0]
    k = int(np.argmax(eps_i))
    below = np.nonzero(eps_i[k:] < threshold * eps_i[k])[0][0]
    return T[k + below - 1]


def test_a_record_that_ends_within_the_dispersion_window_is_warned_about(tmp_path, capsys):
    record = gauge_record(tmp_path / "rec.txt", BAR.phase_velocity)
    window = max(L_IN, L_OUT) / (C_B * slowest_group_velocity_ratio(NU_B))
    required = _loading_end_at_the_face() + window
    # the whole record (3 ms) covers the loading (ends 1.21 ms) and the window (0.78 ms)
    assert required < T[-1]
    assert shpb_signals.main(args_for(record, "--out", str(tmp_path / "full"))) == 0
    assert "warning" not in capsys.readouterr().err
    # cut 0.3 ms after the loading at the faces: within the window
    rows = np.loadtxt(record)
    cut = rows[rows[:, 0] <= _loading_end_at_the_face() + 0.3e-3]
    short = tmp_path / "short.txt"
    np.savetxt(short, cut, fmt="%.12e")
    assert shpb_signals.main(args_for(short, "--out", str(tmp_path / "short"))) == 0
    err = capsys.readouterr().err
    assert "shpb signals: warning: the record ends at" in err
    until = float(err.split("Record until ")[1].split(" s")[0])
    assert until == pytest.approx(required, abs=2 * DT)
    longer = float(err.split(" s more")[0].split(", ")[-1])
    assert longer == pytest.approx(required - cut[-1, 0], abs=2 * DT)
    assert "WARNING: the record ends at" in (tmp_path / "short.signals.txt").read_text()
    # without the correction nothing is shifted at other speeds: no warning
    assert shpb_signals.main(args_for(short, "--out", str(tmp_path / "plain"),
                                      "--no-dispersion")) == 0
    assert "warning" not in capsys.readouterr().err


def test_equilibrium_measure_is_twice_the_difference_over_the_sum():
    F_in = np.array([0.0, 1.0, 100.0, 100.0, 100.0])
    F_out = np.array([0.0, 0.0, 100.0, 90.0, 110.0])
    d = shpb.equilibrium(F_in, F_out)
    assert np.isnan(d[0]) and np.isnan(d[1])        # mean force below 5 % of its maximum
    np.testing.assert_allclose(d[2:], [0.0, 20.0 / 190.0, -20.0 / 210.0], rtol=1e-15)
