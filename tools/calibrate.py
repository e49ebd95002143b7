#!/usr/bin/env python3
"""Calibrates the local parameters of pair_style concrete on a specimen (SPEC Section 7, the
paper's Section 2.4) and writes a parameter file for potentials/.

    calibrate.py --data specimen.data --length 0.036 --radius 0.018 \\
        --E 30e9 --nu 0.2 --ft 5e6 --fc 60e6 --name compression-60 \\
        --recipe "create_packing 1 cyl dmin 0.9e-3 dmax 4.7e-3 ... seed 1" \\
        --out potentials/compression-60.concrete

Procedure (each step is a quasi-static uniaxial test of examples/calibration/in.uniaxial run
through build/lmp; progress is printed as it goes):
  1. elastic compression tests at three ratios r = Ks/Kn with unbreakable links: E/K and nu
     of the assembly at each r give alpha, beta, chi of Eq. 3 (least squares);
  2. r for the target nu from the fitted alpha; an elastic test with the target E gives the
     measured E, and the E given to the pair style is scaled so that the measured E matches;
  3. T from tension tests (ft is nearly proportional to T: secant iterations on ft(T)), then
     c from compression tests (secant iterations on fc(c), c >= T/2); when fc stays above
     the target at c = T/2, phi_i is lowered instead (secant on fc(phi_i)); then T again if
     ft moved; phi_c and zeta are kept at the values given (defaults 20 degrees and 3);
  4. a final tension and compression test with the values found; the file's header records
     the targets, the recipe of the assembly and what the final tests measured.
"""

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from concretedem.calibration import (corrected_young_modulus, elastic_test_coefficients,  # noqa: E402
                                     fit_macro_micro, ratio_for_poisson)
from concretedem.concrete_file import read_header, read_parameter_file  # noqa: E402
from concretedem.uniaxial import (Specimen, elastic_moduli, run_uniaxial,  # noqa: E402
                                  strength_window)

UNBREAKABLE = 1e15    # T and c of the elastic tests (Pa)


class Progress:
    def __init__(self):
        self.start = time.time()
        self.count = 0

    def __call__(self, message):
        print(f"[{time.time() - self.start:7.1f} s] {message}", flush=True)

    def test(self, what, result):
        self.count += 1
        self(f"test {self.count}: {what}: {result}")


def secant_search(measure, target, x0, rel_tol, max_iter, progress, name, known=(),
                  bounds=(0.0, float("inf"))):
    """x with measure(x) = target for measure increasing in x, roughly proportional (strengths
    against T, c or tan(phi)): secant steps from the points in `known` ((x, f) already
    measured) or from x0, kept inside bounds. Returns (x, f(x), history): the best point."""
    history = list(known)
    if not history:
        history.append((x0, measure(x0)))
        progress(f"  {name} = {x0:.4g} -> {history[-1][1]:.4g} (target {target:.4g})")
    lo, hi = bounds
    for _ in range(max_iter):
        x, f = min(history, key=lambda h: abs(h[1] - target))
        if abs(f - target) <= rel_tol * target:
            break
        if len(history) >= 2:
            (x1, f1), (x2, f2) = sorted(history, key=lambda h: abs(h[1] - target))[:2]
            x_next = x1 + (target - f1) * (x2 - x1) / (f2 - f1) if f2 != f1 else x1
        else:
            x_next = x * target / f if f > 0 else 2 * x
        if not x_next > lo:
            x_next = 0.5 * (lo + x) if lo > 0 else 0.5 * x
        x_next = min(x_next, hi)
        if any(abs(x_next - h[0]) <= 1e-6 * abs(x_next) for h in history):
            break    # no new point to try: the target is out of reach within the bounds
        f_next = measure(x_next)
        history.append((x_next, f_next))
        progress(f"  {name} = {x_next:.4g} -> {f_next:.4g} (target {target:.4g})")
    best = min(history, key=lambda h: abs(h[1] - target))
    return best[0], best[1], history


def reachable_poisson(nu, alpha, say):
    """The target nu, or the closest the assembly can give (nu < 1/alpha), said when so."""
    if nu < 1.0 / alpha:
        return nu
    say(f"  nu = {nu} is out of reach (nu < 1/alpha = {1 / alpha:.4f}): using {0.98 / alpha:.4f}")
    return 0.98 / alpha


def match_modulus_and_poisson(a, spec, work, say, common, base, r_target, E_in, nu_target):
    """Step 2: elastic tests, the E given to the pair style scaled by target / measured and
    Ks/Kn moved by secant steps on the measured nu, until E is within 1 % and nu within 0.01
    (at most six tests). Returns base with E and nu (the pair style's input) set."""
    alpha = base["alpha"]
    # the pair style derives r from the nu it is given: nu_in = (1 - r) / (alpha + r)
    seen = []    # (r, measured nu)
    for k in range(6):
        nu_in = (1.0 - r_target) / (alpha + r_target)
        coeffs = dict(base, E=E_in, nu=nu_in, T=UNBREAKABLE, c=UNBREAKABLE)
        curve = run_uniaxial(spec, coeffs, work / f"elastic-check{k}", max_strain=1e-4, **common)
        E_meas, nu_meas = elastic_moduli(curve)
        say.test(f"elastic check, E given {E_in:.4g}, Ks/Kn = {r_target:.4f}",
                 f"E = {E_meas:.4g}, nu = {nu_meas:.4f}")
        if abs(E_meas - a.E) <= 0.01 * a.E and abs(nu_meas - nu_target) <= 0.01:
            break
        E_in = corrected_young_modulus(E_in, a.E, E_meas)
        # nu(r): a step with the slope of the fitted Eq. 3 first, then secant steps on the
        # measured values; kept inside (0, 1]
        seen.append((r_target, nu_meas))
        slope = -(alpha + 1.0) / (alpha + r_target) ** 2
        if len(seen) >= 2 and seen[-1][1] != seen[-2][1]:
            slope = (seen[-1][1] - seen[-2][1]) / (seen[-1][0] - seen[-2][0])
        r_target = min(1.0, max(1e-3, r_target + (nu_target - nu_meas) / slope))
    else:
        say(f"  E and nu did not both converge (1 %, 0.01) in 6 tests (last E = {E_meas:.4g}, "
            f"nu = {nu_meas:.4f}); the loading may be too fast for a quasi-static measurement")
    base = dict(base, nu=(1.0 - r_target) / (alpha + r_target), E=E_in)
    say(f"step 2: r = Ks/Kn = {r_target:.4f}, E given to the pair style {E_in:.4g}")
    return base


def elastic_calibration(a, spec, work, say, common, fixed):
    """Steps 1 and 2: alpha, beta, chi from elastic tests at the ratios of --ratios, then Ks/Kn
    (through nu) and the E given to the pair style until the measured E and nu match. Returns
    the coefficients (E, nu, alpha, beta, chi and the fixed ones) and the header's fit line."""
    # 1. macro-micro coefficients
    K = 1e10
    ratios = [float(r) for r in a.ratios.split(",")]
    ek, nus = [], []
    say(f"step 1: elastic tests at Ks/Kn = {ratios}")
    for r in ratios:
        coeffs = dict(elastic_test_coefficients(K, r), T=UNBREAKABLE, c=UNBREAKABLE, **fixed)
        curve = run_uniaxial(spec, coeffs, work / f"elastic-r{r}", max_strain=1e-4, **common)
        E, nu = elastic_moduli(curve)
        ek.append(E / K)
        nus.append(nu)
        say.test(f"elastic r = {r}", f"E/K = {E / K:.4f}, nu = {nu:.4f}")
    alpha, beta, chi, rms = fit_macro_micro(ratios, ek, nus)
    say(f"  alpha = {alpha:.4f}, beta = {beta:.4f}, chi = {chi:.4f} (misfit {rms:.2%})")

    # 2. Poisson ratio and stiffness scale
    nu_target = reachable_poisson(a.nu, alpha, say)
    r_target = ratio_for_poisson(nu_target, alpha)
    base = {"alpha": alpha, "beta": beta, "chi": chi, **fixed}
    base = match_modulus_and_poisson(a, spec, work, say, common, base, r_target, a.E,
                                     nu_target)
    fit = (f"alpha {alpha:.5g}, beta {beta:.5g}, chi {chi:.5g} (misfit {rms:.2%}) from "
       f"Ks/Kn = {a.ratios}")
    return base, fit


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", required=True, help="specimen data file (atom_style sphere)")
    p.add_argument("--length", type=float, required=True, help="specimen height along z (m)")
    p.add_argument("--radius", type=float, default=0.0,
                   help="cylinder radius about z (m); 0 for a block, then give --area")
    p.add_argument("--area", type=float, default=0.0, help="cross-section (m^2) of a block")
    for name, unit in [("E", "Pa"), ("nu", "-"), ("ft", "Pa"), ("fc", "Pa")]:
        p.add_argument(f"--{name}", type=float, required=True, help=f"target {name} ({unit})")
    p.add_argument("--rho", type=float, default=0.0, help="concrete density, for the header")
    p.add_argument("--gamma", type=float, default=1.5, help="interaction range (1.5)")
    p.add_argument("--phi-i", type=float, default=30.0)
    p.add_argument("--phi-c", type=float, default=20.0)
    p.add_argument("--zeta", type=float, default=3.0)
    p.add_argument("--ratios", default="0.2,0.5,0.8", help="Ks/Kn of the elastic tests")
    p.add_argument("--strain-rate", type=float, default=1.0, help="loading rate (1/s)")
    p.add_argument("--damping", type=float, default=0.7, help="local damping (0.7)")
    p.add_argument("--tol", type=float, default=0.03, help="relative tolerance on ft, fc")
    p.add_argument("--iterations", type=int, default=5, help="secant steps per strength")
    p.add_argument("--nprocs", type=int, default=1, help="MPI ranks per test")
    p.add_argument("--name", required=True, help="name of the concrete, for the header")
    p.add_argument("--recipe", default="", help="how the assembly was made (packing command)")
    p.add_argument("--start", help="a parameter file calibrated on the same assembly and gamma: "
                   "take its alpha, beta, chi (skip step 1), correct its E and nu by elastic "
                   "tests at this loading rate, and start the strength searches from its T, c "
                   "and phi_i")
    p.add_argument("--workdir", default="calibration-work")
    p.add_argument("--out", required=True, help="parameter file to write")
    a = p.parse_args(argv)

    import math
    area = math.pi * a.radius**2 if a.radius > 0 else a.area
    if area <= 0:
        p.error("give --radius for a cylinder or --area for a block")
    spec = Specimen(Path(a.data), a.length, area, a.radius, a.recipe)
    work = Path(a.workdir)
    say = Progress()
    common = dict(gamma=a.gamma, strain_rate=a.strain_rate, damping=a.damping, nprocs=a.nprocs)
    fixed = {"phi_i": a.phi_i, "phi_c": a.phi_c, "zeta": a.zeta}

    if a.start:
        start, header = read_parameter_file(a.start), read_header(a.start)
        if header["gamma"] is not None and header["gamma"] != a.gamma:
            p.error(f"--start {a.start} belongs to gamma {header['gamma']:g}, not --gamma "
                    f"{a.gamma}")
        fixed["phi_i"] = start["phi_i"]
        base = {k: start[k] for k in ("E", "nu", "alpha", "beta", "chi")}
        base.update(fixed)
        fit = (header["fit"] or "not recorded") + f" (taken from {a.start})"
        say(f"step 1 skipped: alpha, beta, chi from {a.start}; E, nu, T, c, phi_i start from "
            f"its values")
        r_start = ratio_for_poisson(start["nu"], start["alpha"])
        base = match_modulus_and_poisson(a, spec, work, say, common, base, r_start, start["E"],
                                         reachable_poisson(a.nu, start["alpha"], say))
    else:
        base, fit = elastic_calibration(a, spec, work, say, common, fixed)

    # 3. strengths: T for ft (with a generous c), then c for fc
    def beyond(curve):
        return "" if curve.past_peak() else " (no peak within the test)"

    def tension(T, c):
        curve = run_uniaxial(spec, dict(base, T=T, c=c), work / f"tension-T{T:.4g}-c{c:.4g}",
                             mode="tension", **strength_window("tension", a.ft, a.E), **common)
        peak, _ = curve.peak()
        say.test(f"tension T = {T:.4g}, c = {c:.4g}", f"ft = {peak:.4g}{beyond(curve)}")
        return peak

    def compression(T, c):
        phi = base["phi_i"]
        curve = run_uniaxial(spec, dict(base, T=T, c=c),
                             work / f"compression-T{T:.4g}-c{c:.4g}-phi{phi:.4g}",
                             mode="compression", **strength_window("compression", a.fc, a.E),
                             **common)
        peak, _ = curve.peak()
        say.test(f"compression T = {T:.4g}, c = {c:.4g}, phi_i = {phi:.4g}",
                 f"fc = {peak:.4g}{beyond(curve)}")
        return peak

    say("step 3: tensile strength")
    c = 4.0 * a.ft
    T0 = start["T"] if a.start else 0.7 * a.ft
    T, ft, _ = secant_search(lambda t: tension(t, c), a.ft, T0, a.tol, a.iterations, say, "T")
    say("step 3: compressive strength")
    # c first, kept at least T / 2; if fc stays above the target there, phi_i takes over
    # (with --start, from the file's c)
    c_low = 0.5 * T
    if a.start:
        c = max(start["c"], c_low)
    f_c = compression(T, c)
    known = [(c, f_c)]
    limit = ""
    if f_c > a.fc * (1 + a.tol):
        f_low = compression(T, c_low) if c > c_low * (1 + 1e-6) else f_c
        known.append((c_low, f_low))
        if f_low > a.fc * (1 + a.tol):
            c, fc = c_low, f_low
            say(f"  fc = {f_low:.4g} > target at c = T/2: lowering phi_i instead of c")

            def with_phi(phi):
                base["phi_i"] = phi
                return compression(T, c)

            phi0 = fixed["phi_i"]
            phi, fc, _ = secant_search(with_phi, a.fc, phi0, a.tol, a.iterations, say, "phi_i",
                                       known=[(phi0, f_low)], bounds=(0.0, 60.0))
            base["phi_i"] = phi
            limit = f"c at its lower bound T/2; phi_i lowered to {phi:.3g}"
    if not limit:
        c, fc, _ = secant_search(lambda cc: compression(T, cc), a.fc, c, a.tol, a.iterations,
                                 say, "c", known=known, bounds=(c_low, 100.0 * a.fc))
    # c also acts in tension: check and correct T once
    ft = tension(T, c)
    if abs(ft - a.ft) > a.tol * a.ft:
        T, ft, _ = secant_search(lambda t: tension(t, c), a.ft, T, a.tol, a.iterations, say, "T",
                                 known=[(T, ft)])
        fc = compression(T, c)

    # 4. final values, measured on the assembly
    final = dict(base, T=T, c=c)
    curve = run_uniaxial(spec, dict(final, T=UNBREAKABLE, c=UNBREAKABLE), work / "final-elastic",
                         max_strain=1e-4, **common)
    E_final, nu_final = elastic_moduli(curve)
    say(f"final: E = {E_final:.4g}, nu = {nu_final:.4f}, ft = {ft:.4g}, fc = {fc:.4g}")

    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    lines = [
        "# concrete-dem material parameter file (format: see doc/pair_concrete.md)",
        "#",
        f"# concrete:  {a.name}: E = {a.E:.4g} Pa, nu = {a.nu}, ft = {a.ft:.4g} Pa, "
        f"fc = {a.fc:.4g} Pa" + (f", rho = {a.rho:g} kg/m3" if a.rho else ""),
        f"# assembly:  {a.data} ({a.recipe or 'recipe not given'}), gamma = {a.gamma}",
        f"# specimen:  length {a.length} m, " +
        (f"cylinder radius {a.radius} m" if a.radius > 0 else f"block, area {area:.6g} m2"),
        f"# calibrated by tools/calibrate.py: strain rate {a.strain_rate} 1/s, local damping "
        f"{a.damping}, {say.count} tests in {time.time() - say.start:.0f} s",
        f"# measured:  E = {E_final:.4g} Pa, nu = {nu_final:.4f}, ft = {ft:.4g} Pa, "
        f"fc = {fc:.4g} Pa",
        *([f"# limit:     {limit}"] if limit else []),
        f"# macro-micro fit: {fit}",
        "#",
        "# units: SI (Pa), angles in degrees; use with pair_style concrete gamma " + f"{a.gamma}",
        f"E      {base['E']:.6g}",
        f"nu     {base['nu']:.6g}",
        f"alpha  {base['alpha']:.6g}",
        f"beta   {base['beta']:.6g}",
        f"chi    {base['chi']:.6g}",
        f"T      {T:.6g}",
        f"c      {c:.6g}",
        f"phi_i  {base['phi_i']:.6g}",
        f"phi_c  {a.phi_c:g}",
        f"zeta   {a.zeta:g}",
    ]
    out.write_text("\n".join(lines) + "\n")
    say(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
