"""Closed forms of SPEC Section 3 that the LAMMPS-level tests compare with: written once here,
independently of the C++ code under test."""

import numpy as np

# the macroscopic coefficients of the tests' pair_coeff lines
E, NU, ALPHA, BETA, CHI = 30e9, 0.2, 3.0, 2.0, 1.0


def link_stiffness(radius_a, radius_b, d0, E=E, nu=NU, alpha=ALPHA, beta=BETA, chi=CHI):
    """(Kn, Ks) of a link or contact with reference distance d0 (Eq. 3 inverted, Eq. 4):
    r = (1 - alpha nu)/(1 + nu), S = pi min(Ra, Rb)^2, Kn = E S (alpha + r)/(d0 (beta + chi r)),
    Ks = r Kn. Scalars or numpy arrays."""
    r = (1 - alpha * nu) / (1 + nu)
    S = np.pi * np.minimum(radius_a, radius_b) ** 2
    kn = E * S * (alpha + r) / (d0 * (beta + chi * r))
    return kn, r * kn
