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


# ---------------------------------------------------------------------------------------------
# Strength parameters within physical bounds (SPEC Section 7), and what the calibration accepts

import math  # noqa: E402
from dataclasses import dataclass, field  # noqa: E402


@dataclass(frozen=True)
class StrengthBounds:
    """The values a concrete's links may have: phi_i within [phi_i_min, phi_i_max] degrees,
    c at least T tan(phi_i) (the tension cut-off inside the Mohr-Coulomb envelope) and at most
    c_max_over_T x T."""

    phi_i_min: float = 20.0
    phi_i_max: float = 45.0
    c_max_over_T: float = 10.0

    def c_min(self, T, phi_i):
        return T * math.tan(math.radians(phi_i))

    def c_max(self, T):
        return self.c_max_over_T * T

    def clamp_phi(self, phi_i):
        return min(max(phi_i, self.phi_i_min), self.phi_i_max)

    def clamp_c(self, c, T, phi_i):
        return min(max(c, self.c_min(T, phi_i)), self.c_max(T))

    def violations(self, T, c, phi_i, rel=1e-5):
        """What of (T, c, phi_i) is outside the bounds, as phrases (empty when within); values
        within rel of a bound count as on it (the files hold six digits)."""
        out = []
        if phi_i < self.phi_i_min * (1 - rel):
            out.append(f"phi_i = {phi_i:.3g} degrees < {self.phi_i_min:g}")
        if phi_i > self.phi_i_max * (1 + rel):
            out.append(f"phi_i = {phi_i:.3g} degrees > {self.phi_i_max:g}")
        if c < self.c_min(T, phi_i) * (1 - rel):
            out.append(f"c = {c:.4g} Pa < T tan(phi_i) = {self.c_min(T, phi_i):.4g} Pa")
        if c > self.c_max(T) * (1 + rel):
            out.append(f"c = {c:.4g} Pa > {self.c_max_over_T:g} T = {self.c_max(T):.4g} Pa")
        return out

    def describe(self):
        return (f"phi_i within [{self.phi_i_min:g}, {self.phi_i_max:g}] degrees, "
                f"T tan(phi_i) <= c <= {self.c_max_over_T:g} T")


# the tolerances of a calibrated file (issue 11): relative for E, ft, fc, absolute for nu
TOLERANCES = {"E": 0.05, "nu": 0.03, "ft": 0.10, "fc": 0.10}


def missed_targets(measured, target, tolerances=None):
    """Phrases naming each target that `measured` misses beyond its tolerance, and by how much
    (empty when all are met). measured, target: dicts over E, nu, ft, fc (those present in
    both are compared)."""
    tolerances = TOLERANCES if tolerances is None else tolerances
    out = []
    for key, tol in tolerances.items():
        if key not in measured or key not in target:
            continue
        m, t = measured[key], target[key]
        if key == "nu":
            if abs(m - t) > tol:
                out.append(f"nu = {m:.4f} for a target of {t:g} ({m - t:+.4f}, tolerance {tol:g})")
        elif abs(m - t) > tol * abs(t):
            out.append(f"{key} = {m:.4g} Pa for a target of {t:.4g} Pa ({m / t - 1:+.1%}, "
                       f"tolerance {tol:.0%})")
    return out


def secant_step(history, target, lo, hi):
    """The next x for f(x) = target, f increasing and roughly proportional to x: a secant step
    through the two points of history ((x, f) pairs) closest to the target, or x target/f from
    a single point, kept within [lo, hi]. None when that x was measured already (the target is
    out of reach within the bounds, or found)."""
    if not history:
        raise ValueError("secant_step needs at least one measured point")
    ranked = sorted(history, key=lambda h: abs(h[1] - target))
    x1, f1 = ranked[0]
    if len(ranked) >= 2 and ranked[1][1] != f1:
        x2, f2 = ranked[1]
        x = x1 + (target - f1) * (x2 - x1) / (f2 - f1)
    else:
        x = x1 * target / f1 if f1 > 0 else 2.0 * x1
    x = min(max(x, lo), hi)
    if any(abs(x - h[0]) <= 1e-6 * max(abs(x), 1e-300) for h in history):
        return None
    return x


@dataclass
class StrengthSearch:
    """T for the tensile strength and (c, phi_i) for the compressive one, searched together so
    that each round runs one tension and one compression test at once (two cores).

    Quasi-static strengths scale with the strength parameters: ft(s T, s c, phi_i) =
    s ft(T, c, phi_i), and so does fc. The ratio fc/ft thus depends on k = c/T and phi_i only,
    and T sets the scale. Each round: a secant step on fc/ft(k) towards the target ratio, k
    within [tan(phi_i), c_max_over_T]; when the ratio stays above the target with k at its
    lower bound, phi_i is lowered (k following tan(phi_i)) down to phi_i_min; when it stays
    below with k at its upper bound, phi_i is raised, up to phi_i_max. When that bound is
    reached too, `limit` says so and (k, phi_i) stay at the closest ratio. T is then
    ft_target / g with g = ft/T interpolated at the new (k, phi_i) from the rounds measured.
    Drive it with propose() -> (T, c, phi_i, need_tension, need_compression) and record()."""

    ft: float
    fc: float
    T: float
    c: float
    phi_i: float
    bounds: StrengthBounds = field(default_factory=StrengthBounds)
    tol: float = 0.03
    rounds: list = field(default_factory=list)    # (T, k, phi_i, ft, fc), fc None if not run
    track: str = "k"                              # k | phi_down | phi_up | stopped
    limit: str = ""

    def __post_init__(self):
        self.phi_i = self.bounds.clamp_phi(self.phi_i)
        self.c = self.bounds.clamp_c(self.c, self.T, self.phi_i)
        self.k = self.c / self.T

    @property
    def tension(self):
        return [(T, ft) for (T, _, _, ft, _) in self.rounds]

    @property
    def compression(self):
        return [(T, k * T, p, fc) for (T, k, p, _, fc) in self.rounds if fc is not None]

    def record(self, T, c, phi_i, ft=None, fc=None):
        if ft is None:
            raise ValueError("StrengthSearch: every round measures ft")
        self.rounds.append((T, c / T, phi_i, ft, fc))

    def _ratio_points(self):
        return [(k, p, fc / ft) for (_, k, p, ft, fc) in self.rounds if fc is not None]

    def best_compression(self):
        """(T, c, phi_i, fc) of the round whose fc/ft is closest to the target ratio."""
        target = self.fc / self.ft
        T, k, p, ft, fc = min((r for r in self.rounds if r[4] is not None),
                              key=lambda r: abs(r[4] / r[3] - target))
        return T, k * T, p, fc

    def best_tension(self):
        return min(self.tension, key=lambda h: abs(h[1] - self.ft))

    def _met(self, value, target):
        return abs(value - target) <= self.tol * target

    def done(self):
        if not self.rounds:
            return False
        T, k, p, ft, fc = self.rounds[-1]
        if self.track == "stopped":
            return self._met(ft, self.ft) and (k, p) == (self.k, self.phi_i)
        return fc is not None and self._met(ft, self.ft) and self._met(fc, self.fc)

    def propose(self):
        """The next (T, c, phi_i) and which tests it needs; after done(), the values found."""
        if not self.rounds:
            return self.T, self.c, self.phi_i, True, True
        if self.done():
            T, k, p, _, _ = self.rounds[-1]
            self.T, self.k, self.phi_i, self.c = T, k, p, k * T
            return T, self.c, p, False, False
        if self.track != "stopped":
            self._step_ratio()
        self.T = self.ft / self._g_estimate(self.k, self.phi_i)
        self.c = self.k * self.T
        return self.T, self.c, self.phi_i, True, self.track != "stopped"

    def _g_estimate(self, k, phi):
        """ft/T at c/T = k: linear in k through the two rounds nearest in k, the nearest
        round's value when there is one (ft/T depends little on phi_i at a given k)."""
        points = [(r[1], r[3] / r[0]) for r in self.rounds]
        ranked = sorted(points, key=lambda pt: abs(pt[0] - k))
        if len(ranked) >= 2 and abs(ranked[0][0] - ranked[1][0]) > 1e-9 * abs(ranked[0][0]):
            (x1, g1), (x2, g2) = ranked[:2]
            g = g1 + (k - x1) * (g2 - g1) / (x2 - x1)
            lo, hi = min(g for _, g in points), max(g for _, g in points)
            return min(max(g, 0.5 * lo), 2.0 * hi)    # no wild extrapolation
        return ranked[0][1]

    def _step_ratio(self):
        b = self.bounds
        target = self.fc / self.ft
        points = self._ratio_points()
        last_k, last_phi, last_r = points[-1]
        k_min = math.tan(math.radians(last_phi))
        at_k_min = last_k <= k_min * (1 + 1e-6)
        at_k_max = last_k >= b.c_max_over_T * (1 - 1e-6)
        if self.track == "k":
            if at_k_min and last_r > target:
                self.track = "phi_down"
            elif at_k_max and last_r < target:
                self.track = "phi_up"
            else:
                history = [(k, r) for (k, p, r) in points if p == self.phi_i]
                k = secant_step(history, target, math.tan(math.radians(self.phi_i)),
                                b.c_max_over_T)
                if k is not None:
                    self.k = k
                    return
                self.track = "phi_down" if last_r > target else "phi_up"
        at_low = self.track == "phi_down"
        if at_low:
            history = [(p, r) for (k, p, r) in points
                       if k <= math.tan(math.radians(p)) * (1 + 1e-6)]
        else:
            history = [(p, r) for (k, p, r) in points if k >= b.c_max_over_T * (1 - 1e-6)]
        if not history:
            # the secant on k ended on a value measured before (fc/ft not monotonic in k)
            # without a round at the bound of k this track starts from: measure there first
            self.k = math.tan(math.radians(self.phi_i)) if at_low else b.c_max_over_T
            return
        phi = secant_step(history, target, b.phi_i_min, b.phi_i_max)
        if phi is None:
            self.track = "stopped"
            T, c, p, f = self.best_compression()
            ratio = min((r for (_, _, r) in points), key=lambda r: abs(r - target))
            closest = (f"closest: fc/ft = {ratio:.4g} (target {target:.4g}), fc = "
                       f"{ratio * self.ft:.4g} Pa at ft = {self.ft:.4g} Pa, with phi_i = "
                       f"{p:.4g} degrees and c = {c / T:.4g} T")
            if at_low:
                self.limit = (f"fc cannot come down to {self.fc:.4g} Pa within the bounds: "
                              f"stopped by phi_i >= {b.phi_i_min:g} degrees with c at its lower "
                              f"bound T tan(phi_i); {closest}")
            else:
                self.limit = (f"fc cannot rise to {self.fc:.4g} Pa within the bounds: stopped "
                              f"by c <= {b.c_max_over_T:g} T and phi_i <= {b.phi_i_max:g} "
                              f"degrees; {closest}")
            self.k, self.phi_i = c / T, p
            return
        self.phi_i = phi
        self.k = math.tan(math.radians(phi)) if at_low else b.c_max_over_T


def run_parallel(calls, jobs=2):
    """Runs the zero-argument callables, at most `jobs` at once (each starts a LAMMPS process,
    so threads suffice); returns their results in order. An exception in one is raised."""
    if jobs <= 1 or len(calls) <= 1:
        return [call() for call in calls]
    from concurrent.futures import ThreadPoolExecutor
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(call) for call in calls]
        return [f.result() for f in futures]
