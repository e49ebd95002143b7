"""The pure functions of the homogeneous dynamic test and the confined compression
(concretedem.rate_laws, .dynamic, .triaxial) against closed forms and SPEC.md's oracle values,
and their command lines' refusals of impossible input."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from concretedem import rate_laws
from concretedem.dynamic import analyse as analyse_dynamic
from concretedem.errors import InputError
from concretedem.triaxial import analyse as analyse_triaxial, confinement_slopes

TOOLS = Path(__file__).resolve().parents[2] / "tools"


def test_rate_laws_give_the_spec_oracle_values():
    # SPEC.md section 5, sigma_cs = 60 MPa at 1, 10, 100 1/s
    e = np.array([1.0, 10.0, 100.0])
    assert rate_laws.ceb_tension(e, 60e6) == pytest.approx([1.3243, 1.3934, 2.1488], abs=1e-4)
    assert rate_laws.malvar_tension(e, 60e6) == pytest.approx([1.3257, 2.8562, 6.1534], abs=1e-4)
    assert rate_laws.ceb_compression(e, 60e6) == pytest.approx([1.1985, 1.2475, 1.8995], abs=1e-4)
    # section 7: CEB in compression at the SHPB rates for 60 MPa, Malvar at the spalling rates
    assert rate_laws.ceb_compression([350, 500, 700], 60e6) == pytest.approx([2.88, 3.25, 3.63],
                                                                            abs=0.006)
    assert rate_laws.malvar_tension([35.9, 70.4], 42e6) == pytest.approx([4.92, 6.15], abs=0.011)
    # static below the laws' static rates
    for law in (rate_laws.ceb_tension, rate_laws.malvar_tension, rate_laws.ceb_compression):
        assert float(law(1e-7, 42e6)) == 1.0


def test_model_code_2010_branches_meet_at_their_change_of_slope():
    # (edot/1e-6)^0.018 and 0.0062 (edot/1e-6)^(1/3) at 10 1/s; 0.014 and 0.012 at 30 1/s
    assert float(rate_laws.mc2010_tension(10.0)) == pytest.approx(1e7 ** 0.018)
    assert float(rate_laws.mc2010_tension(10.0 * (1 + 1e-9))) == pytest.approx(1e7 ** 0.018,
                                                                               rel=2e-3)
    assert float(rate_laws.mc2010_compression(300.0)) == pytest.approx(0.012 * 1e7 ** (1 / 3))
    assert float(rate_laws.mc2010_compression(1.0)) == pytest.approx((1 / 30e-6) ** 0.014)


def triangle_curve(peak=10e6, strain_peak=2e-4, strain_end=1e-3, n=161, edot=10.0):
    """A curve whose stress rises linearly to the peak and falls linearly to zero."""
    strain = np.linspace(0.0, strain_end, n)
    stress = np.where(strain <= strain_peak, peak * strain / strain_peak,
                      peak * (strain_end - strain) / (strain_end - strain_peak))
    t = strain / edot
    return {"v_t": t, "v_strain": strain, "v_stress": stress,
            "v_power": np.full(n, 5.0), "c_links[3]": np.linspace(0, 100, n),
            "c_links[4]": np.full(n, 50.0), "c_links[1]": np.full(n, 1000.0),
            "v_kinetic": np.zeros(n), "c_links[7]": np.linspace(0, 2.0, n),
            "c_links[8]": np.zeros(n)}


def test_dynamic_analysis_of_a_triangle_curve():
    L, A = 0.12, 1e-3
    data = triangle_curve()
    r = analyse_dynamic(data, "tension", 10.0, L, A)
    assert r.peak == pytest.approx(10e6)
    assert r.strain_at_peak == pytest.approx(2e-4)
    assert r.time_at_peak == pytest.approx(2e-5)
    # 10 % of the peak on the falling branch: 1e-3 - 0.1 x 8e-4 = 9.2e-4, the first sample
    # below it (samples every 6.25e-6): 9.25e-4
    assert r.separated and r.strain_separated == pytest.approx(9.25e-4)
    # length x the area under the curve to that sample: the triangle less the tail beyond it
    tail = 0.5 * (1e-3 - 9.25e-4) * (10e6 * 0.075 / 0.8)
    assert r.work_of_stress == pytest.approx(L * (0.5 * 10e6 * 1e-3 - tail), rel=1e-9)
    # the power's integral: 5 W/m^2 over the time to separation
    assert r.work == pytest.approx(5.0 * 9.25e-4 / 10.0)
    # the dissipated energy per unit cross-section and per broken link at separation
    k = int(round(9.25e-4 / 6.25e-6))
    assert r.dissipated == pytest.approx(2.0 * k / 160 / A)
    assert r.dissipated_per_broken_link() == pytest.approx((2.0 * k / 160) / (100.0 * k / 160))
    assert r.dif(4e6) == pytest.approx(2.5)


def test_dynamic_analysis_of_a_curve_that_never_falls():
    data = triangle_curve(strain_end=1e-3)
    for key in data:
        data[key] = data[key][:60]    # stops on the falling branch above 10 % of the peak
    r = analyse_dynamic(data, "compression", 10.0, 0.1, 1e-3)
    assert not r.separated and r.strain_separated is None
    with pytest.raises(InputError, match="mode 'shear'"):
        analyse_dynamic(data, "shear", 10.0, 0.1, 1e-3)


def triaxial_curve(sigma3, peak_dev, peak_at, n=100, fall=True):
    strain = np.linspace(0.0, 2 * peak_at, n)
    dev = peak_dev * np.sin(0.5 * math.pi * strain / peak_at)
    if not fall:
        dev = peak_dev * strain / strain[-1]
    stage = np.ones(n)
    stage[:10] = 0.0
    dev[:10] = 0.0
    return {"v_t": strain, "v_stage": stage, "v_strain_gauge": strain,
            "v_strain_platens": strain, "v_sigma1": dev + sigma3, "v_p": np.full(n, sigma3),
            "v_lateral_strain": -0.2 * strain, "v_membrane_check": np.ones(n),
            "c_links[3]": np.zeros(n), "c_links[4]": np.zeros(n), "c_links[1]": np.full(n, 1e3)}


def test_confinement_slope_against_the_unconfined_test():
    fc = 40e6
    results = [analyse_triaxial(triaxial_curve(s3, fc + 3.0 * s3, 3e-3))
               for s3 in (0.0, 2e6, 4e6, 8e6)]
    assert [r.peak_reached for r in results] == [True] * 4
    assert results[0].sigma1 == pytest.approx(fc, rel=1e-3)
    # sigma1 = sigma3 + fc + 3 sigma3: k = 4 at each pressure
    for s3, k in confinement_slopes(results):
        assert k == pytest.approx(4.0, rel=2e-3)
    still = analyse_triaxial(triaxial_curve(4e6, 50e6, 3e-3, fall=False))
    assert not still.peak_reached
    with pytest.raises(InputError, match="unconfined"):
        confinement_slopes(results[1:])


def cdem(*args, cwd):
    return subprocess.run([sys.executable, "-m", "concretedem", *args], cwd=cwd,
                          capture_output=True, text=True,
                          env={"PYTHONPATH": str(TOOLS), "PATH": "/usr/bin:/bin"})


@pytest.mark.parametrize("args, message", [
    (["triaxial", "--fractions", "0,-0.1"], "-0.1 must lie in [0, 1) (sigma3 / fc; a negative "
                                           "value would be a tensile pressure)"),
    (["triaxial", "--fractions", "0.1,0.2"], "--fractions must include 0"),
    (["dynamic", "--rates", "10,5000"], "strain rate 5000 1/s lies outside the range of the "
                                        "test, 0.01 to 1000 1/s"),
    (["dynamic", "--rates", "ten"], "--rates 'ten': not a comma-separated list of numbers"),
])
def test_impossible_input_stops_with_a_message_before_any_run(tmp_path, args, message):
    common = ["--data", "x.data", "--length", "0.1", "--radius", "0.02", "--potential",
              "x.concrete"]
    r = cdem(args[0], *common, *args[1:], cwd=tmp_path)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert message in r.stderr


def test_eq11_form_gives_the_papers_oracle_values_and_meets_at_its_slope_change():
    from concretedem.rate_calibration import PAPER, eq11_dif
    # SPEC.md section 5: hentz (defaults) at 1, 10, 100 1/s
    assert eq11_dif([1.0, 10.0, 100.0], *PAPER) == pytest.approx([1.3788, 2.9705, 6.3998],
                                                                  abs=1e-4)
    d, s, t = 0.04, 3e-6, 0.3
    below, above = eq11_dif([t * (1 - 1e-12), t * (1 + 1e-12)], d, s, t)
    assert below == pytest.approx(above, rel=1e-9)


def test_fit_constants_recovers_a_law_from_its_own_values():
    from concretedem.rate_calibration import eq11_dif, fit_constants
    rates = np.array([1.0, 10.0, 35.9, 70.4, 150.0])
    truth = (0.03, 2e-6, 0.4)
    fit = fit_constants(rates, eq11_dif(rates, *truth), (1 / 38, 5e-6, 1.0))
    assert eq11_dif(rates, *fit) == pytest.approx(eq11_dif(rates, *truth), rel=1e-4)


def test_next_targets_scale_the_local_law_by_the_shortfall():
    from concretedem.rate_calibration import PAPER, eq11_dif, next_targets
    rates = np.array([10.0, 100.0])
    t = next_targets(rates, PAPER, assembly=[2.0, 4.0], material=[3.0, 6.0])
    assert t == pytest.approx(1.5 * eq11_dif(rates, *PAPER))


def test_written_file_holds_the_constants_the_law_and_one_rate_line(tmp_path):
    from concretedem.concrete_file import read_parameter_file
    from concretedem.rate_calibration import write_file
    src = tmp_path / "a.concrete"
    src.write_text("# concrete: x\n# units: SI\ngamma 1.5\nlinks_per_element 13\n"
                   "# options of the link law\nsoftening bilinear\nE 1e9\nnu 0.2\nalpha 3\n"
                   "beta 4\nchi 6\nT 1e6\nc 2e6\nphi_i 30\nphi_c 20\nzeta 3\n")
    out = tmp_path / "b.concrete"
    write_file(src, out, (0.03, 2e-6, 0.4), "fracture_exponent 0", "# rate:      first")
    write_file(out, out, (0.031, 2e-6, 0.5), "fracture_exponent 1", "# rate:      second")
    values = read_parameter_file(out)
    assert values["rate_delta"] == 0.031 and values["rate_edot_t"] == 0.5
    assert values["fracture_exponent"] == 1.0 and values["softening"] == "bilinear"
    text = out.read_text()
    assert text.count("# rate:") == 1 and "# rate:      second" in text
    assert text.index("# rate:") < text.index("# units:")


def test_a_variant_changes_only_the_keywords_it_names():
    from concretedem.confinement_study import variant_law
    base = {"E": 3e10, "nu": 0.2, "alpha": 4, "beta": 4, "chi": 6, "T": 2e6, "c": 6e6,
            "phi_i": 30.0, "phi_c": 20.0, "zeta": 30.0, "softening": "bilinear",
            "reclose": "yes", "rotation": "yes"}
    after, coeffs, law = variant_law("sat-c-phi_i-20", base)
    assert after == f"sigma_sat {6e6!r} phi_i 20"
    assert coeffs["phi_i"] == 20.0 and coeffs["c"] == 6e6 and coeffs["T"] == 2e6
    assert law == f"softening bilinear reclose yes sigma_sat {6e6!r}"
    after, coeffs, law = variant_law("reclose-no", base)
    assert law == "softening bilinear reclose no" and coeffs["phi_i"] == 30.0
    with pytest.raises(InputError, match="not keyword value pairs"):
        variant_law("file", base, law="phi_i")


def test_the_study_table_replaces_the_marked_table_of_a_page(tmp_path):
    from concretedem.tables import replace_table
    page = tmp_path / "p.md"
    page.write_text("intro\n<!-- t: begin -->\nold\n<!-- t: end -->\nafter\n")
    replace_table(page, "t", "| new |\n")
    assert page.read_text() == "intro\n<!-- t: begin -->\n| new |\n<!-- t: end -->\nafter\n"
    with pytest.raises(InputError, match="markers"):
        replace_table(page, "other", "x")
