"""A quick calibration on a small assembly (tools/calibrate.py) writes a parameter file whose
values reproduce, in a new uniaxial test, the Young's modulus the file's header reports."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from concretedem.concrete_file import read_parameter_file
from concretedem.uniaxial import Specimen, elastic_moduli, run_uniaxial, strength_window
from lmprun import run_deck

ROOT = Path(__file__).resolve().parents[2]

# a small FCC block: links in few directions, so only a small Poisson ratio is within reach
PREP = """
units si
atom_style sphere
atom_modify map array
lattice fcc 2.8284271247461903e-3
region box block -1 5 -1 5 -1 9
create_box 1 box
region s block 0 4 0 4 0 8
create_atoms 1 region s
set type 1 diameter 2e-3
set type 1 density 3378
write_data block.data nocoeff
"""
A = 2.8284271247461903e-3


@pytest.fixture(scope="module")
def calibrated(tmp_path_factory):
    work = tmp_path_factory.mktemp("calibration")
    run_deck(PREP, work)
    out = work / "quick.concrete"
    cmd = [sys.executable, str(ROOT / "tools" / "calibrate.py"), "--data", "block.data",
           "--length", str(8 * A), "--area", str(16 * A * A), "--E", "30e9", "--nu", "0.03",
           "--ft", "5e6", "--fc", "60e6", "--name", "quick test", "--recipe", "FCC block",
           "--strain-rate", "5", "--iterations", "2", "--workdir", "work", "--out", str(out)]
    proc = subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return work, out, proc.stdout


def test_calibration_reports_progress_and_writes_a_complete_file(calibrated):
    _, out, stdout = calibrated
    assert "step 1: elastic tests" in stdout and "test 1:" in stdout
    values = read_parameter_file(out)
    assert set(values) == {"E", "nu", "alpha", "beta", "chi", "T", "c", "phi_i", "phi_c", "zeta"}
    header = out.read_text()
    assert "FCC block" in header and "measured:" in header and "quick test" in header


def test_written_values_reproduce_the_measured_modulus(calibrated):
    work, out, _ = calibrated
    values = read_parameter_file(out)
    measured = float(re.search(r"measured:\s+E = ([0-9.e+-]+)", out.read_text()).group(1))
    spec = Specimen(work / "block.data", 8 * A, 16 * A * A)
    curve = run_uniaxial(spec, dict(values, T=1e15, c=1e15), work / "check", strain_rate=5,
                         max_strain=1e-4)
    E, _ = elastic_moduli(curve)
    assert E == pytest.approx(measured, rel=0.05)
    # and within 5 % of the target: the stiffness correction converged
    assert E == pytest.approx(30e9, rel=0.05)


def test_the_tensile_strength_search_reached_its_target(calibrated):
    _, out, _ = calibrated
    ft = float(re.search(r"measured:.*ft = ([0-9.e+-]+)", out.read_text()).group(1))
    assert ft == pytest.approx(5e6, rel=0.05)


def test_a_strength_test_stops_once_past_its_peak(calibrated):
    """stop_fraction ends a tension test after the stress has fallen below 80 % of its peak;
    the same test without it runs to max_strain through the same curve and the same peak."""
    work, out, _ = calibrated
    values = read_parameter_file(out)
    spec = Specimen(work / "block.data", 8 * A, 16 * A * A)
    window = strength_window("tension", 5e6, 30e9)
    stopped = run_uniaxial(spec, values, work / "stop", mode="tension", strain_rate=5,
                           **window)
    full = run_uniaxial(spec, values, work / "full", mode="tension", strain_rate=5,
                        **dict(window, stop_fraction=0.0))
    peak, at = stopped.peak()
    assert stopped.past_peak() and stopped.stress[-1] < 0.8 * peak
    # it stopped at the first output past the drop: before the end of the full test
    assert stopped.strain[-1] < 0.9 * full.strain[-1]
    # (the platens' displacement lags the nominal strain by half the ramp)
    end = window["max_strain"] - 0.5 * window["ramp_strain"]
    assert full.strain[-1] == pytest.approx(end, rel=0.01)
    n = len(stopped.strain)
    assert full.strain[:n] == pytest.approx(stopped.strain, rel=1e-9, abs=1e-15)
    assert full.stress[:n] == pytest.approx(stopped.stress, rel=1e-9, abs=1e-3)
    assert full.peak() == pytest.approx((peak, at), rel=1e-9)
    # the first output below 80 % of the peak is the last one
    assert np.all(stopped.stress[:-1][stopped.strain[:-1] > at] >= 0.8 * peak)


def test_uniaxial_test_reproduces_the_header(calibrated):
    """tools/uniaxial_test.py re-measures the written file (gamma and rate from its header)."""
    work, out, _ = calibrated
    text = out.read_text()
    measured = {k: float(v) for k, v in
                re.findall(r"\b(E|ft|fc) = ([0-9.e+-]+) Pa", text.split("measured:")[1])}
    cmd = [sys.executable, str(ROOT / "tools" / "uniaxial_test.py"), "--data", "block.data",
           "--length", str(8 * A), "--area", str(16 * A * A), "--potential", str(out),
           "--workdir", "check-tool"]
    proc = subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "gamma 1.5, strain rate 5 1/s" in proc.stdout
    E = float(re.search(r"E  = ([0-9.e+-]+) Pa", proc.stdout).group(1))
    ft, fc = map(float, re.search(r"ft = ([0-9.e+-]+) Pa.*fc = ([0-9.e+-]+) Pa",
                                  proc.stdout).groups())
    # the same deck, coefficients and windows: the same numbers up to the header's 4 digits
    assert E == pytest.approx(measured["E"], rel=2e-3)
    assert ft == pytest.approx(measured["ft"], rel=2e-3)
    assert fc == pytest.approx(measured["fc"], rel=2e-3)


def test_start_from_a_file_skips_the_elastic_steps(calibrated):
    """--start takes alpha, beta, chi from a file, checks its E and nu (same rate: unchanged)
    and searches only the strengths."""
    work, out, _ = calibrated
    again = work / "again.concrete"
    cmd = [sys.executable, str(ROOT / "tools" / "calibrate.py"), "--data", "block.data",
           "--length", str(8 * A), "--area", str(16 * A * A), "--E", "30e9", "--nu", "0.03",
           "--ft", "4e6", "--fc", "60e6", "--name", "quick test", "--recipe", "FCC block",
           "--strain-rate", "5", "--iterations", "2", "--workdir", "work-again",
           "--start", str(out), "--out", str(again)]
    proc = subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "step 1 skipped" in proc.stdout and "elastic r =" not in proc.stdout
    assert "elastic check" in proc.stdout
    first, second = read_parameter_file(out), read_parameter_file(again)
    for key in ("alpha", "beta", "chi"):
        assert second[key] == pytest.approx(first[key], rel=1e-5)
    # the first calibration left E within 1 % at this rate: the check keeps E and nu
    for key in ("E", "nu"):
        assert second[key] == pytest.approx(first[key], rel=1e-5)
    ft = float(re.search(r"measured:.*ft = ([0-9.e+-]+)", again.read_text()).group(1))
    assert ft == pytest.approx(4e6, rel=0.05)
    assert "taken from" in again.read_text()
