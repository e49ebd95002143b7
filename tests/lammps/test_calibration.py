"""A quick calibration on a small assembly (tools/calibrate.py) writes a parameter file whose
values reproduce, in a new uniaxial test, the Young's modulus the file's header reports."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

from concretedem.concrete_file import read_parameter_file
from concretedem.uniaxial import Specimen, elastic_moduli, run_uniaxial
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
