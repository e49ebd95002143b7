"""Material laws of a concrete's dynamic increase factor (DIF) against strain rate, to compare
the homogeneous dynamic test of an assembly with (shared/SPEC.md sections 5 and 7). Strengths
in Pa, strain rates in 1/s, logarithms base 10. Each function takes an array of rates and
returns the DIFs (1 below the law's static rate).

- CEB-FIP Model Code 1990, tension (Eq. 10 of the paper, with the Model Code's factor 6) and
  compression;
- fib Model Code 2010 (its Eq. 5.1-104 to 5.1-107), tension and compression;
- Malvar and Crawford (1998), tension;
- the form of the paper's local law (Eq. 11) with any constants.
"""

import numpy as np

SIGMA_CO = 10e6    # Pa, the Model Codes' and Malvar's reference strength


def _rates(edot):
    return np.asarray(edot, dtype=float)


def ceb_tension(edot, fcs, fco=SIGMA_CO):
    """CEB-FIP 1990 in tension: (edot/3e-6)^(1.016 d) up to 30 1/s, theta (edot/3e-6)^(1/3)
    above, d = 1/(10 + 6 fcs/fco), log theta = 7.11 d - 2.33."""
    edot = _rates(edot)
    d = 1.0 / (10.0 + 6.0 * fcs / fco)
    theta = 10.0 ** (7.11 * d - 2.33)
    x = np.maximum(edot, 3e-6) / 3e-6
    return np.where(edot <= 30.0, x ** (1.016 * d), theta * x ** (1.0 / 3.0))


def ceb_compression(edot, fcs, fco=SIGMA_CO):
    """CEB-FIP 1990 in compression: (edot/30e-6)^(1.026 a) up to 30 1/s,
    g (edot/30e-6)^(1/3) above, a = 1/(5 + 9 fcs/fco), log g = 6.156 a - 2."""
    edot = _rates(edot)
    a = 1.0 / (5.0 + 9.0 * fcs / fco)
    g = 10.0 ** (6.156 * a - 2.0)
    x = np.maximum(edot, 30e-6) / 30e-6
    return np.where(edot <= 30.0, x ** (1.026 * a), g * x ** (1.0 / 3.0))


def mc2010_tension(edot, fcs=None):
    """fib Model Code 2010 in tension: (edot/1e-6)^0.018 up to 10 1/s, 0.0062 (edot/1e-6)^(1/3)
    above (independent of the strength)."""
    edot = _rates(edot)
    x = np.maximum(edot, 1e-6) / 1e-6
    return np.where(edot <= 10.0, x ** 0.018, 0.0062 * x ** (1.0 / 3.0))


def mc2010_compression(edot, fcs=None):
    """fib Model Code 2010 in compression: (edot/30e-6)^0.014 up to 30 1/s,
    0.012 (edot/30e-6)^(1/3) above."""
    edot = _rates(edot)
    x = np.maximum(edot, 30e-6) / 30e-6
    return np.where(edot <= 30.0, x ** 0.014, 0.012 * x ** (1.0 / 3.0))


def malvar_tension(edot, fcs, fco=SIGMA_CO):
    """Malvar and Crawford (1998) in tension: (edot/1e-6)^d up to 1 1/s, beta (edot/1e-6)^(1/3)
    above, d = 1/(1 + 8 fcs/fco), log beta = 6 d - 2."""
    edot = _rates(edot)
    d = 1.0 / (1.0 + 8.0 * fcs / fco)
    beta = 10.0 ** (6.0 * d - 2.0)
    x = np.maximum(edot, 1e-6) / 1e-6
    return np.where(edot <= 1.0, x ** d, beta * x ** (1.0 / 3.0))


def eq11_dif(edot, delta, edot_s, edot_t):
    """The local law of the form of the paper's Eq. 11 (pair_style concrete rate hentz, rate
    file): 1 up to edot_s, (edot/edot_s)^delta up to edot_t, theta (edot/edot_s)^(1/3) above
    with theta = (edot_t/edot_s)^(delta - 1/3) (the branches meet; concrete_law.h
    RateLaw::hentz)."""
    edot = np.asarray(edot, dtype=float)
    x = np.maximum(edot, edot_s) / edot_s
    theta = (edot_t / edot_s) ** (delta - 1.0 / 3.0)
    return np.where(edot <= edot_t, x ** delta, theta * x ** (1.0 / 3.0))


# the laws to plot beside a test, by mode: (name, function)
LAWS = {
    "tension": (("CEB-FIP 1990", ceb_tension), ("fib Model Code 2010", mc2010_tension),
                ("Malvar and Crawford 1998", malvar_tension)),
    "compression": (("CEB-FIP 1990", ceb_compression),
                    ("fib Model Code 2010", mc2010_compression)),
}
