"""The macro-micro relations of Hentz et al. (2004), Eq. 3, and their calibration (SPEC
Section 7): pure functions, no LAMMPS.

Eq. 3:  E  = (D0 / S) Kn (beta + chi r) / (alpha + r),   nu = (1 - r) / (alpha + r),
with r = Ks / Kn. In pair_style concrete every link has Kn = K S / D0 with one scale K for the
whole assembly (kn_scale in the code), so E / K = (beta + chi r) / (alpha + r): elastic tests at
several r give alpha from nu(r) and then beta, chi from E(r) / K by linear least squares.
"""

import numpy as np


def elastic_test_coefficients(K, r):
    """pair_coeff values (E, nu, alpha, beta, chi) that give links of stiffness scale K and
    ratio r = Ks / Kn, whatever the assembly: with alpha = beta = 1, chi = 0 the pair style
    uses r = (1 - nu) / (1 + nu) and K = E (1 + r)."""
    if not 0.0 < r <= 1.0:
        raise ValueError(f"r = Ks/Kn = {r} must lie in (0, 1]")
    if K <= 0.0:
        raise ValueError(f"stiffness scale K = {K} must be > 0")
    return {"E": K / (1.0 + r), "nu": (1.0 - r) / (1.0 + r), "alpha": 1.0, "beta": 1.0,
            "chi": 0.0}


def fit_macro_micro(r, E_over_K, nu):
    """alpha, beta, chi of Eq. 3 from elastic tests at several r = Ks / Kn.

    r, E_over_K (measured E divided by the links' stiffness scale K) and nu (measured) are
    sequences of the same length >= 2 (>= 3 to check the fit). alpha minimises the squared
    error of nu (alpha + r) = 1 - r, i.e. alpha = sum(nu (1 - r - nu r)) / sum(nu^2); then
    E/K (alpha + r) = beta + chi r is linear in beta, chi. Returns (alpha, beta, chi, rms) with
    rms the relative root-mean-square misfit of E and nu together.
    """
    r = np.asarray(r, dtype=float)
    ek = np.asarray(E_over_K, dtype=float)
    nu = np.asarray(nu, dtype=float)
    if not (len(r) == len(ek) == len(nu)) or len(r) < 2:
        raise ValueError("fit_macro_micro needs the same number (>= 2) of r, E/K and nu values")
    if np.any(nu <= 0.0):
        raise ValueError(f"measured Poisson ratios must be > 0 to fit alpha: {nu}")
    alpha = float(np.sum(nu * (1.0 - r - nu * r)) / np.sum(nu * nu))
    design = np.column_stack([np.ones_like(r), r])
    (beta, chi), *_ = np.linalg.lstsq(design, ek * (alpha + r), rcond=None)
    E_fit, nu_fit = macro_from_micro(r, alpha, beta, chi)
    misfit = np.concatenate([(E_fit - ek) / ek, (nu_fit - nu) / nu])
    return alpha, float(beta), float(chi), float(np.sqrt(np.mean(misfit**2)))


def macro_from_micro(r, alpha, beta, chi):
    """E / K and nu of Eq. 3 for r = Ks / Kn."""
    r = np.asarray(r, dtype=float)
    return (beta + chi * r) / (alpha + r), (1.0 - r) / (alpha + r)


def ratio_for_poisson(nu, alpha):
    """r = Ks / Kn that gives the Poisson ratio nu (Eq. 3 inverted); needs nu < 1 / alpha."""
    if nu >= 1.0 / alpha:
        raise ValueError(f"nu = {nu} is out of reach: the assembly gives nu < 1/alpha = "
                         f"{1.0 / alpha:.4g}")
    return (1.0 - alpha * nu) / (1.0 + nu)


def corrected_young_modulus(E_input, E_target, E_measured):
    """Step 3 of the procedure: the measured E scales with the E given to the pair style."""
    if E_measured <= 0.0:
        raise ValueError(f"measured E = {E_measured} must be > 0")
    return E_input * E_target / E_measured


def bisect_monotonic(f, target, lo, hi, rel_tol=0.01, max_iter=30, progress=None):
    """x in [lo, hi] with f(x) = target for an increasing f, by bisection on a log scale
    (strength parameters span decades). f is a simulation: each call is expensive and the
    calls are reported through progress(x, f(x)). Raises ValueError when the target lies
    outside [f(lo), f(hi)], with both values, so an unreachable target stops with what was
    reached."""
    flo, fhi = f(lo), f(hi)
    if progress:
        progress(lo, flo)
        progress(hi, fhi)
    if not flo <= target <= fhi:
        raise ValueError(f"target {target:.4g} outside [{flo:.4g}, {fhi:.4g}] reached for "
                         f"[{lo:.4g}, {hi:.4g}]")
    for _ in range(max_iter):
        mid = float(np.sqrt(lo * hi))
        fm = f(mid)
        if progress:
            progress(mid, fm)
        if abs(fm - target) <= rel_tol * abs(target):
            return mid, fm
        if fm < target:
            lo, flo = mid, fm
        else:
            hi, fhi = mid, fm
    return mid, fm
