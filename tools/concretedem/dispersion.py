"""Dispersion of longitudinal waves in an elastic bar: the first Pochhammer-Chree mode.

The one place of the package where the dispersion correction of Hopkinson bar signals lives
(SPEC Section 6, "Measured signals"): the phase velocity c(f) of the first longitudinal mode of
a solid circular bar, and the shift of a signal along the bar in the frequency domain.

Frequency equation
------------------
A bar of radius a, Young's modulus E, density rho, Poisson's ratio nu has the longitudinal,
shear and bar wave speeds c_L^2 = E (1 - nu) / ((1 + nu)(1 - 2 nu) rho),
c_T^2 = E / (2 (1 + nu) rho) and c0^2 = E / rho. An axisymmetric wave exp(i(k z - w t)) of
phase velocity c = w / k satisfies the Pochhammer frequency equation (Graff, Wave motion in
elastic solids, Eq. 8.1.39; Bancroft 1941)

    2 P (Q^2 + K^2) J1(P) J1(Q) - (Q^2 - K^2)^2 J0(P) J1(Q) - 4 K^2 P Q J1(P) J0(Q) = 0

with K = k a, P^2 = K^2 (c^2/c_L^2 - 1), Q^2 = K^2 (c^2/c_T^2 - 1). Divided by Q it is a real
function of P^2 and Q^2 for either sign of them (J0(x) and J1(x)/x are even in x; for an
imaginary argument they become I0 and I1(y)/y), which is the form solved here
(`pochhammer_residual`). The first mode goes from c = c0 at long wavelengths (a/Lambda -> 0,
Lambda = 2 pi / k the wavelength) to the Rayleigh wave speed c_R at short ones; the first
correction is Rayleigh's c/c0 = 1 - nu^2 pi^2 (a/Lambda)^2.

Solver. c/c0 depends on nu and K only. `first_mode_table(nu)` follows the first root by
continuation from K -> 0 (c/c0 = 1) to K = 120 (a/Lambda = 19) on a graded grid of 850
points: at each K the residual is sampled on 401 points within 0.02 of the previous K's root,
the sign change nearest to it is taken (modes of one family never cross, and the second mode
stays above c_T while the first one tends to c_R < c_T) and refined with Brent's method to
1e-13. Note that the first mode's c(f) is not monotonic: it falls a little below c_R
(c/c0 = 0.5739 at k a = 15.4 for nu = 0.29, c_R/c0 = 0.5764) and tends to c_R from below, so
a solver that only searches below the previous root fails there. The table is stored against
the normalised frequency f a / c0 = (c/c0) K / (2 pi), which increases along the branch, and
`phase_velocity_ratio` interpolates it (PCHIP, error below 2e-7 in c/c0); above the table's
last frequency (f a / c0 = 11) it keeps the last value (within 1e-3 of c_R). The table is
computed once per nu (0.5 s) and cached.

Shifting a signal
-----------------
`shift(x, dt, distance, bar)` moves a record of a wave that travels along the bar by
`distance` in the direction the wave travels: distance > 0 gives the wave as it arrives
`distance` further on (later, with the high frequencies lagging: the Pochhammer-Chree
oscillations grow behind the front); distance < 0 gives the wave where it was `|distance|`
earlier on its path. In the numpy FFT convention (X(f) = sum x(t) exp(-i 2 pi f t)) each
component is multiplied by exp(-i 2 pi f distance / c(f)). So, for a gauge at distance L from
a specimen face: the incident wave travels towards the face (distance +L), the reflected and
transmitted waves travel away from it (distance -L). The record is zero padded to a length
that holds the shift at a quarter of c0 plus the record (the first mode's group velocity is
never below 0.38 c0 for nu = 0.29: its minimum at f a / c0 = 0.32), and cut back to its own
length after the inverse transform, so nothing wraps around. The record should start and end near zero
(window it): a step at an end is a discontinuity of the periodic signal and rings.

Limits. Phase only: the amplitude factors of Tyas and Watson (2001) (M1, the ratio of the
mean axial strain over the cross-section to the surface strain a gauge measures, and M2, the
effective modulus, both functions of f a / c0) are NOT implemented, so a surface gauge's
strain is taken as the cross-section's mean at every frequency; the error grows with the
content of the record at f a / c0 of order 0.1 and above. Only the first mode is carried:
content above the second mode's cut-off (f a / c0 = 0.38 for nu = 0.29 or 0.3) is not
physical after the shift. The bar is linear elastic, homogeneous, with a constant
cross-section between gauge and face.

FFT backend: scipy.fft, on purpose. It has the numpy.fft interface, is part of scipy (which
this module needs anyway for the Bessel functions and the root finder), and is within a factor
of two of pyfftw (Debian python3-pyfftw) for the records of Hopkinson bars, while numpy.fft
(numpy 1.24) is slow on lengths that are not powers of two. bench/dispersion/fft_backends.py
measured, one rfft + irfft pair on this 2-core machine: 12,000 samples numpy 0.30 ms, scipy
0.35 ms, pyfftw 0.08 ms; 102,400 samples numpy 13.7 ms, scipy 1.2 ms, pyfftw 0.6 ms. A whole
shift() of 1e5 samples takes about 6 ms, most of it in c(f) and the complex exponential, so
pyfftw would save under a millisecond per wave; one code path gives the same numbers on every
machine and needs no planner cache or threads.
"""

import functools

import numpy as np
from scipy import fft as scipy_fft
from scipy import interpolate, optimize, special


def bar_wave_speed(E, rho):
    """c0 = sqrt(E / rho), the long-wavelength (1D) bar wave speed (m/s)."""
    return float(np.sqrt(E / rho))


def _speed_ratios(nu):
    """(c_L/c0)^2 and (c_T/c0)^2 for Poisson's ratio nu."""
    if not (-1.0 < nu < 0.5):
        raise ValueError(f"Poisson's ratio nu = {nu} must lie in (-1, 0.5)")
    return (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu)), 1.0 / (2.0 * (1.0 + nu))


def rayleigh_ratio(nu):
    """c_R / c0, the Rayleigh surface wave speed over the bar wave speed: the root in (0, 1) of
    (2 - eta^2)^2 = 4 sqrt(1 - eta^2 c_T^2/c_L^2) sqrt(1 - eta^2), eta = c_R / c_T."""
    lsq, tsq = _speed_ratios(nu)
    ratio = tsq / lsq

    def f(eta):
        e2 = eta * eta
        return (2.0 - e2) ** 2 - 4.0 * np.sqrt(1.0 - e2 * ratio) * np.sqrt(1.0 - e2)

    eta = optimize.brentq(f, 0.5, 1.0 - 1e-15, xtol=1e-15)
    return float(eta * np.sqrt(tsq))


def _even_bessels(s):
    """J0(x) and J1(x)/x for x^2 = s (either sign), both scaled by exp(-sqrt(-s)) where s < 0
    (modified Bessel functions, exponentially scaled so that large arguments stay finite)."""
    s = np.asarray(s, dtype=float)
    j0 = np.empty_like(s)
    j1x = np.empty_like(s)
    small = np.abs(s) < 1e-4
    pos = (s > 0) & ~small
    neg = (s < 0) & ~small
    x = np.sqrt(s[pos])
    j0[pos] = special.j0(x)
    j1x[pos] = special.j1(x) / x
    y = np.sqrt(-s[neg])
    j0[neg] = special.i0e(y)
    j1x[neg] = special.i1e(y) / y
    z = s[small]  # series, error below 1e-16
    scale = np.exp(-np.sqrt(np.maximum(-z, 0.0)))
    j0[small] = (1.0 - z / 4.0 + z * z / 64.0) * scale
    j1x[small] = (0.5 - z / 16.0 + z * z / 384.0) * scale
    return j0, j1x


def pochhammer_residual(xi, K, nu):
    """The Pochhammer frequency equation divided by Q and K^4 (zero on a mode), as a function
    of xi = c/c0 and K = k a (arrays broadcast). Real for every xi > 0."""
    lsq, tsq = _speed_ratios(nu)
    xi, K = np.broadcast_arrays(np.asarray(xi, dtype=float), np.asarray(K, dtype=float))
    K2 = K * K
    P2 = K2 * (xi * xi / lsq - 1.0)
    Q2 = K2 * (xi * xi / tsq - 1.0)
    J0P, j1P = _even_bessels(P2)
    J0Q, j1Q = _even_bessels(Q2)
    # P J1(P) = P^2 j1(P), J1(Q)/Q = j1(Q), J0(Q) = J0Q
    residual = (2.0 * P2 * j1P * (Q2 + K2) * j1Q - (Q2 - K2) ** 2 * J0P * j1Q
                - 4.0 * K2 * P2 * j1P * J0Q)
    return residual / (K2 * K2)


def _root_near(K, nu, guess, halfwidth=0.02, points=401):
    """The root xi of the residual at K nearest to guess, among those in
    [guess - halfwidth, guess + halfwidth] (bracketed on a grid of points, refined by Brent)."""
    xs = np.linspace(guess - halfwidth, guess + halfwidth, points)
    fs = pochhammer_residual(xs, K, nu)
    change = np.nonzero(np.sign(fs[1:]) != np.sign(fs[:-1]))[0]
    if change.size == 0:
        raise RuntimeError(f"no first-mode root within {halfwidth} of c/c0 = {guess} at "
                           f"k a = {K}, nu = {nu}")
    j = change[np.argmin(np.abs(0.5 * (xs[change] + xs[change + 1]) - guess))]
    f = lambda x: float(pochhammer_residual(x, K, nu))  # noqa: E731
    return optimize.brentq(f, xs[j], xs[j + 1], xtol=1e-14, rtol=1e-13)


@functools.lru_cache(maxsize=16)
def first_mode_table(nu, K_max=120.0):
    """The first longitudinal mode for Poisson's ratio nu on a grid of K = k a: a tuple of
    arrays (K, xi = c/c0, Omega = f a / c0), K from 0 (xi = 1) up to K_max."""
    nu = float(nu)
    # graded grid: fine where xi changes fastest (K of order 1)
    K = np.concatenate([np.linspace(0.01, 0.5, 50, endpoint=False),
                        np.linspace(0.5, 8.0, 600, endpoint=False),
                        np.geomspace(8.0, K_max, 200)])
    xi = np.empty_like(K)
    prev = 1.0
    for j, k in enumerate(K):
        prev = _root_near(k, nu, prev)
        xi[j] = prev
    K = np.concatenate([[0.0], K])
    xi = np.concatenate([[1.0], xi])
    return K, xi, xi * K / (2.0 * np.pi)


@functools.lru_cache(maxsize=16)
def _interpolant(nu):
    _, xi, omega = first_mode_table(nu)
    return interpolate.PchipInterpolator(omega, xi, extrapolate=False), omega[-1], xi[-1]


def phase_velocity_ratio(normalized_frequency, nu):
    """c/c0 of the first mode at the normalised frequency f a / c0 (array), Poisson's ratio nu.
    Negative frequencies give the value at |f|."""
    om = np.abs(np.asarray(normalized_frequency, dtype=float))
    spline, om_max, xi_last = _interpolant(round(float(nu), 12))
    out = np.full(om.shape, xi_last)
    inside = om <= om_max
    out[inside] = spline(om[inside])
    return out


def first_mode_ratio_at_wavelength(a_over_lambda, nu):
    """c/c0 of the first mode at a / Lambda (radius over wavelength), solved directly (no
    table): for checks against tabulations that are given against a / Lambda or d / Lambda."""
    out = []
    K_table, xi_table, _ = first_mode_table(round(float(nu), 12))
    for r in np.atleast_1d(a_over_lambda):
        K = 2.0 * np.pi * float(r)
        if K == 0.0:
            out.append(1.0)
            continue
        # the root nearest the interpolated branch: the grid is fine enough that no other
        # mode lies closer (the second mode stays above c_T, the first tends to c_R)
        out.append(_root_near(K, nu, float(np.interp(K, K_table, xi_table)), 0.005, 101))
    return np.array(out) if np.ndim(a_over_lambda) else out[0]


@functools.lru_cache(maxsize=16)
def minimum_group_velocity_ratio(nu):
    """The smallest group velocity c_g / c0 = d(omega a / c0) / d(k a) of the first mode for
    Poisson's ratio nu (over the whole branch of first_mode_table; central differences)."""
    K, _, omega = first_mode_table(round(float(nu), 12))
    return float(np.min(np.gradient(2.0 * np.pi * omega, K)))


def minimum_group_velocity(bar):
    """The bar's smallest first-mode group velocity (m/s): the slowest a wave packet travels
    in it; c0 without dispersion (bar.nu None)."""
    if bar.nu is None:
        return bar.c0
    return bar.c0 * minimum_group_velocity_ratio(bar.nu)


class Bar:
    """An elastic bar: E (Pa), rho (kg/m^3), nu (None if no dispersion is wanted), radius (m);
    c0 (m/s), area (m^2) and the first-mode c(f)."""

    def __init__(self, E, rho, nu, radius):
        if not (E > 0 and rho > 0 and radius > 0):
            raise ValueError(f"bar E = {E}, rho = {rho} and radius = {radius} must be positive")
        if nu is not None:
            _speed_ratios(nu)
        self.E, self.rho, self.radius = float(E), float(rho), float(radius)
        self.nu = None if nu is None else float(nu)
        self.c0 = bar_wave_speed(E, rho)
        self.area = np.pi * self.radius**2

    def phase_velocity(self, f):
        """c(f) of the first mode (m/s) at frequencies f (Hz, array)."""
        if self.nu is None:
            raise ValueError("the bar's Poisson's ratio is needed for its dispersion")
        return self.c0 * phase_velocity_ratio(np.asarray(f) * self.radius / self.c0, self.nu)


def _fft_length(n):
    """A length >= n with small prime factors (fast transforms)."""
    return scipy_fft.next_fast_len(int(n), real=True)


def shift(x, dt, distance, bar, dispersion=True):
    """The record x (uniform time step dt) of a wave travelling along bar, moved by distance
    (m) in its direction of travel (see the module docstring for the sign). With
    dispersion=False, a pure delay distance / c0 by linear interpolation (zero where the
    shifted record has no data). Returns an array of the length of x on the same times."""
    x = np.asarray(x, dtype=float)
    n = x.size
    if not dispersion:
        t = np.arange(n) * dt
        return np.interp(t - distance / bar.c0, t, x, left=0.0, right=0.0)
    pad = int(np.ceil(abs(distance) / (0.25 * bar.c0 * dt)))
    nfft = _fft_length(n + pad + 16)
    spectrum = scipy_fft.rfft(x, nfft)
    f = scipy_fft.rfftfreq(nfft, dt)
    c = bar.phase_velocity(f)
    spectrum *= np.exp(-2j * np.pi * f * distance / c)
    return scipy_fft.irfft(spectrum, nfft)[:n]
