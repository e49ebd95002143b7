"""The perforation of a concrete slab by a rigid projectile: the experiment of Hanchak,
Forrestal, Young and Ehrgott (Int. J. Impact Eng. 12 (1992) 1-7), the Lambert-Jonas fit of
residual against striking velocities, and the modified NDRC formula for comparison. Pure
functions on numbers and numpy arrays; `cdem perforation` tabulates them.

Lambert and Jonas (1976): the residual velocity of a projectile striking at v_s above the
ballistic limit v_bl,

    v_r = a (v_s^p - v_bl^p)^(1/p)     (v_s > v_bl; 0 below),

a and p fitted with v_bl (a rigid projectile that pushes out no plug: a = 1, p = 2, the energy
balance of Recht and Ipson).

The modified NDRC formula (National Defense Research Committee 1946, as modified by Kennedy
1976), in SI units (projectile mass M in kg, diameter d in m, striking velocity V in m/s,
concrete strength fc in Pa):

    G = 3.8e-5 N* M / (d sqrt(fc)) (V / d)^1.8,
    x / d = 2 G^(1/2) for G <= 1, G + 1 for G > 1       (penetration depth x),
    e / d = 3.19 (x/d) - 0.718 (x/d)^2 for x/d <= 1.35,
            1.32 + 1.24 (x/d) for 1.35 < x/d <= 13.5     (perforation thickness e),

N* the nose-shape factor (0.72 flat, 0.84 blunt, 1.0 spherical, 1.14 very sharp). The
ballistic limit of a slab of thickness H is the V at which e = H; the residual velocity
beyond it is taken as sqrt(v_s^2 - v_bl^2) (a = 1, p = 2 above).

Forrestal's cavity-expansion analysis (Forrestal, Altman, Cargile and Hanchak 1994; Frew,
Hanchak, Green and Forrestal 1998): in the tunnel, once the nose is in and until the exit
face's crater, the axial force on an ogive nose of caliber-radius-head psi and shank radius
a is

    F = pi a^2 (S fc + N rho V^2),    N = (8 psi - 1) / (24 psi^2),

with S fc the target's quasi-static cavity resistance: S = 82.6 (fc / 1 MPa)^-0.544 from
penetration tests into concretes of 13 to 100 MPa (Frew et al. 1998; 10.0 at 48 MPa). A
run's R = F / (pi a^2) - N rho V^2 over the tunnel is the cavity resistance of the modelled
concrete, to compare with S fc.
"""

import math

import numpy as np

from .errors import InputError

# Hanchak et al. (1992), the 48 MPa (7 ksi) slabs: 610 x 610 x 178 mm, 9.5 mm aggregate,
# 2440 kg/m3; the projectile 0.50 kg, 25.4 mm, ogive nose CRH 3. Striking and residual
# velocities (m/s), as reprinted in later papers.
HANCHAK_48 = {
    "striking": (301.0, 360.0, 381.0, 434.0, 606.0, 749.0, 1058.0),
    "residual": (0.0, 67.0, 136.0, 214.0, 449.0, 615.0, 947.0),
    "fc": 48e6, "thickness": 0.178, "mass": 0.50, "diameter": 0.0254, "crh": 3.0,
    "rho": 2440.0, "ballistic_limit": 350.0,
}
NOSE_FACTORS = {"flat": 0.72, "blunt": 0.84, "spherical": 1.0, "sharp": 1.14}


def lambert_jonas(vs, a, p, vbl):
    """v_r = a (v_s^p - v_bl^p)^(1/p) above v_bl, 0 below (m/s; arrays or numbers)."""
    vs = np.asarray(vs, dtype=float)
    above = np.clip(vs, vbl, None)
    return np.where(vs > vbl, a * np.maximum(above ** p - vbl ** p, 0.0) ** (1.0 / p), 0.0)


def fit_lambert_jonas(vs, vr, fix_a=None, fix_p=None):
    """(a, p, v_bl) of the least-squares fit of lambert_jonas to the shots (v_s, v_r),
    v_r = 0 for the shots that did not perforate. fix_a, fix_p: keep a or p at that value
    (e.g. a = 1, p = 2 for a rigid projectile). Needs two perforating shots or more."""
    from scipy.optimize import least_squares
    vs, vr = np.asarray(vs, dtype=float), np.asarray(vr, dtype=float)
    if vs.shape != vr.shape or vs.size < 2:
        raise InputError("the Lambert-Jonas fit needs striking and residual velocities of "
                         "two shots or more")
    if np.count_nonzero(vr > 0) < 2:
        raise InputError("the Lambert-Jonas fit needs two perforating shots (v_r > 0) or more")
    lo, hi = ballistic_bracket(vs, vr)
    guess = [1.0 if fix_a is None else fix_a, 2.0 if fix_p is None else fix_p,
             0.5 * (lo + hi) if lo is not None else 0.9 * hi]
    lo = 0.0 if lo is None else lo

    def unpack(q):
        k, a, p = 0, fix_a, fix_p
        if a is None:
            a, k = q[k], k + 1
        if p is None:
            p, k = q[k], k + 1
        return a, p, q[k]

    free = [g for g, fixed in zip(guess, (fix_a, fix_p, None)) if fixed is None]
    bounds_lo = [b for b, fixed in zip((0.1, 1.0, 0.0), (fix_a, fix_p, None)) if fixed is None]
    bounds_hi = [b for b, fixed in zip((2.0, 10.0, hi), (fix_a, fix_p, None)) if fixed is None]
    free[-1] = min(max(free[-1], lo), hi * (1 - 1e-9))
    res = least_squares(lambda q: lambert_jonas(vs, *unpack(q)) - vr, free,
                        bounds=(bounds_lo, bounds_hi))
    return unpack(res.x)


def ballistic_bracket(vs, vr):
    """(the fastest shot that stopped, the slowest that perforated) of a series (v_r = 0 for
    a shot that did not perforate), None where there is none: the ballistic limit lies
    between."""
    vs, vr = np.asarray(vs, dtype=float), np.asarray(vr, dtype=float)
    stopped, through = vs[vr <= 0], vs[vr > 0]
    return (float(stopped.max()) if stopped.size else None,
            float(through.min()) if through.size else None)


def ndrc_penetration(mass, diameter, velocity, fc, nose_factor):
    """The modified NDRC penetration depth x (m) into thick concrete (module docstring)."""
    G = 3.8e-5 * nose_factor * mass / (diameter * math.sqrt(fc)) * (velocity / diameter) ** 1.8
    return diameter * (2.0 * math.sqrt(G) if G <= 1.0 else G + 1.0)


def ndrc_perforation_thickness(x, diameter):
    """The modified NDRC perforation thickness e (m) for a penetration depth x (m); None
    beyond the formula's range (x/d > 13.5)."""
    r = x / diameter
    if r <= 1.35:
        return diameter * (3.19 * r - 0.718 * r * r)
    if r <= 13.5:
        return diameter * (1.32 + 1.24 * r)
    return None


def ndrc_ballistic_limit(mass, diameter, thickness, fc, nose_factor):
    """The striking velocity (m/s) at which the modified NDRC perforation thickness equals
    the slab's (bisection; e grows with V)."""
    def e(v):
        value = ndrc_perforation_thickness(
            ndrc_penetration(mass, diameter, v, fc, nose_factor), diameter)
        return math.inf if value is None else value

    lo, hi = 1.0, 1.0
    while e(hi) < thickness:
        hi *= 2.0
        if hi > 1e5:
            raise InputError(f"no striking velocity below 1e5 m/s perforates {thickness:g} m "
                             "by the modified NDRC formula")
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if e(mid) < thickness else (lo, mid)
    return 0.5 * (lo + hi)


def ndrc_residual(vs, mass, diameter, thickness, fc, nose_factor):
    """(v_bl, v_r): the modified NDRC ballistic limit and the residual velocities of the
    striking velocities vs beyond it, sqrt(v_s^2 - v_bl^2) (a rigid projectile)."""
    vbl = ndrc_ballistic_limit(mass, diameter, thickness, fc, nose_factor)
    return vbl, lambert_jonas(vs, 1.0, 2.0, vbl)


def crater_diameter(x, y, z, detached, face, depth, ring):
    """The diameter of a crater on a face of the slab: among the elements whose initial centre
    lies within `depth` of the face (face: the face's z), by rings of width `ring` about the
    slab's normal through (0, 0), the outermost ring from the centre on in which more than
    half of the elements are detached (detached: booleans, e.g. damage >= 0.5 or moved away);
    its outer radius times two. 0 when the innermost ring is not (no crater)."""
    x, y, z = (np.asarray(a, dtype=float) for a in (x, y, z))
    detached = np.asarray(detached, dtype=bool)
    near = np.abs(z - face) <= depth
    r = np.hypot(x[near], y[near])
    d = detached[near]
    if r.size == 0:
        raise InputError(f"no element within {depth:g} of the face at z = {face:g}")
    k = np.floor(r / ring).astype(int)
    outer = 0
    for m in range(k.max() + 1):
        in_ring = k == m
        if not in_ring.any():
            continue
        if d[in_ring].mean() > 0.5:
            outer = m + 1
        else:
            break
    return 2.0 * outer * ring


def craters(frames, depth=0.01, ring=0.0025, damage=0.5, moved=0.005):
    """(entrance, exit) crater diameters (m) from the dump frames of an in.slab run: the
    first frame's positions as the initial ones (the top face at the largest z, the exit face
    at the smallest), the last frame's damage and positions; an element is detached when its
    damage reaches `damage` or it has moved more than `moved` from where it was."""
    first, last = frames[0]["columns"], frames[-1]["columns"]
    order0, order1 = np.argsort(first["id"]), np.argsort(last["id"])
    if not np.array_equal(first["id"][order0], last["id"][order1]):
        raise InputError("the first and the last frame hold different elements")
    x0, y0, z0 = (first[c][order0] for c in ("x", "y", "z"))
    shift = np.sqrt(sum((last[c][order1] - first[c][order0]) ** 2 for c in ("x", "y", "z")))
    detached = (last["c_damage"][order1] >= damage) | (shift > moved)
    top, bottom = z0.max(), z0.min()
    return (crater_diameter(x0, y0, z0, detached, top, depth, ring),
            crater_diameter(x0, y0, z0, detached, bottom, depth, ring))


def ogive_nose_factor(crh):
    """N = (8 psi - 1) / (24 psi^2) of Forrestal's cavity expansion for an ogive nose of
    caliber-radius-head psi (>= 0.5)."""
    if not crh >= 0.5:
        raise InputError(f"caliber-radius-head {crh!r}: an ogive needs psi >= 0.5")
    return (8.0 * crh - 1.0) / (24.0 * crh ** 2)


def forrestal_s(fc):
    """S = 82.6 (fc / 1 MPa)^-0.544 (Frew et al. 1998), fc in Pa."""
    if not fc > 0:
        raise InputError(f"fc {fc!r}: must be > 0")
    return 82.6 * (fc / 1e6) ** -0.544


def tunnel_resistance(travelled, speed, force, diameter, thickness, rho, crh, margin=2.0):
    """The cavity resistance R = |F| / (pi a^2) - N rho V^2 of a run (arrays of the distance
    travelled, the speed and the axial force along the axis, in time order), averaged over
    the depth of the tunnel: tip depths from `margin` diameters below the entrance face to
    `margin` diameters above the exit face, the tip's depth counted from its first contact
    (the first nonzero force), each sample weighted by the distance travelled in its
    interval (so that a projectile coasting in a cavity it has made does not weigh by its
    time). Returns (mean R, its standard deviation, the mean speed, the depth averaged
    over); None when the projectile does not travel in the tunnel."""
    travelled, speed, force = (np.asarray(v, dtype=float) for v in (travelled, speed, force))
    touching = np.flatnonzero(force != 0.0)
    if touching.size == 0:
        return None
    depth = travelled - travelled[touching[0]]
    step = np.diff(depth, prepend=depth[0])
    m = ((depth >= margin * diameter) & (depth <= thickness - margin * diameter)
         & (step > 0.0))
    if not m.any():
        return None
    w = step[m]
    area = math.pi * (0.5 * diameter) ** 2
    r = np.abs(force[m]) / area - ogive_nose_factor(crh) * rho * speed[m] ** 2
    mean = float(np.average(r, weights=w))
    std = float(np.sqrt(np.average((r - mean) ** 2, weights=w)))
    return mean, std, float(np.average(speed[m], weights=w)), float(w.sum())


# the energy columns of in.slab's series (after step, time, tip, speed, force, depth,
# contacts, broken links): the projectile's kinetic energy, then where its loss went
ENERGY_COLUMNS = 8
ENERGY_TERMS = ("friction on the projectile", "its contacts' elastic energy",
                "the elements' motion", "the elements' rotation", "elastic energy in the slab",
                "damage", "friction in the slab")


def energy_balance(rows):
    """Where the projectile's kinetic energy went in a run, from the last row of in.slab's
    series (columns ENERGY_COLUMNS on: the projectile's kinetic energy, then ENERGY_TERMS):
    (lost, {term: energy}, error), with lost = K0 - K, K0 = 0.5 M v0^2 of the first row's
    speed and the mass M = 2 K / v^2 of that row, and error = sum of the terms - lost."""
    rows = np.asarray(rows, dtype=float)
    if rows.ndim != 2 or rows.shape[1] < ENERGY_COLUMNS + 1 + len(ENERGY_TERMS):
        return None
    first, last = rows[0], rows[-1]
    k, v = first[ENERGY_COLUMNS], first[3]
    if not v > 0.0:
        return None
    lost = k - last[ENERGY_COLUMNS]
    terms = dict(zip(ENERGY_TERMS, last[ENERGY_COLUMNS + 1:ENERGY_COLUMNS + 1 + len(ENERGY_TERMS)]))
    return lost, terms, sum(terms.values()) - lost

