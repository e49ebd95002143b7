"""What a quasi-static uniaxial compression and tension test says about a link law: the
criteria of a concrete-like curve (issue 19 of the project, doc/compression.md).

Pure functions of the curves of concretedem.uniaxial.run_uniaxial (or of any arrays of axial
strain, stress, lateral strain and link counts), so that they can be checked on curves whose
answers are known, and one function that runs a variant's two tests.

Conventions: compression positive for the axial strain and stress of a compression test
(in.uniaxial's sign), tension positive for a tension test; the lateral strain is the radial
strain of the surface band, positive outwards. The volumetric strain, expansion positive, is
2 lateral - axial in compression.
"""

from dataclasses import dataclass, field

import numpy as np

# Model Code 2010: G_F = 73 fcm^0.18 (J/m2, fcm in MPa)
def model_code_fracture_energy(fc):
    return 73.0 * (fc / 1e6) ** 0.18


def _first_reaching(values, level, stop):
    """The first index k <= stop with values[k] >= level, or None."""
    hits = np.nonzero(values[:stop + 1] >= level)[0]
    return int(hits[0]) if hits.size else None


@dataclass
class CompressionMetrics:
    fc: float
    strain_peak: float
    lateral_ratio: dict          # fraction of fc (0.5, 0.9, 1.0) -> lateral / axial strain
    dilatancy_onset: float       # stress where the volume starts to grow, over fc
    broken: dict                 # fraction of fc (0.9, 1.0) -> broken links / links created
    damaged: dict                # the same for softening links
    post_peak: dict              # multiple of the peak strain (1.5, 2) -> stress / fc or None
    end: tuple = field(default=(0.0, 0.0))    # (strain / strain at the peak, stress / fc), end


def compression_metrics(strain, stress, lateral, broken, softening=None, links=0.0,
                        strain_platens=None):
    """The compression criteria of one curve (arrays in time order). The post-peak stresses
    are read at multiples of the peak strain of strain_platens (the platens' strain over the
    full length) when given: an inner gauge outside the failure zone unloads after the peak,
    so its strain never reaches twice its peak value."""
    strain, stress, lateral = (np.asarray(a, float) for a in (strain, stress, lateral))
    broken = np.asarray(broken, float)
    softening = np.zeros_like(broken) if softening is None else np.asarray(softening, float)
    k_peak = int(np.argmax(stress))
    fc, eps_peak = float(stress[k_peak]), float(strain[k_peak])
    if fc <= 0.0 or eps_peak <= 0.0:
        raise ValueError("compression_metrics: no positive peak on the curve")
    ratio, brk, dmg = {}, {}, {}
    for f in (0.5, 0.9, 1.0):
        k = k_peak if f == 1.0 else _first_reaching(stress, f * fc, k_peak)
        ratio[f] = float(lateral[k] / strain[k]) if strain[k] > 0 else float("nan")
        if f >= 0.9:
            brk[f] = float(broken[k] / links) if links > 0 else float("nan")
            dmg[f] = float(softening[k] / links) if links > 0 else float("nan")
    # the volume's minimum before the peak: from there on it grows
    volumetric = 2.0 * lateral[:k_peak + 1] - strain[:k_peak + 1]
    onset = float(stress[int(np.argmin(volumetric))] / fc)
    post = {}
    along = strain if strain_platens is None else np.asarray(strain_platens, float)
    along_peak = float(along[k_peak])
    for m in (1.5, 2.0):
        after = np.nonzero(along[k_peak:] >= m * along_peak)[0]
        post[m] = float(stress[k_peak + after[0]] / fc) if after.size else None
    return CompressionMetrics(fc, eps_peak, ratio, onset, brk, dmg, post,
                              (float(along[-1] / along_peak), float(stress[-1] / fc)))


@dataclass
class TensionMetrics:
    ft: float
    strain_peak: float
    linearity: float         # strain at the peak over ft / E (1 for a linear rise to the peak)
    fracture_energy: float   # J/m2: the work of the platens per unit cross-section
    end_stress: float        # stress at the end of the test over ft (the energy misses the rest)


def initial_modulus(strain, stress, lo=0.1, hi=0.4):
    """The slope of stress against strain between lo and hi times the peak stress, before the
    peak (a least-squares line): the test's elastic modulus. A record with fewer than three
    points there is fitted on its points below 0.6 of the peak."""
    strain, stress = np.asarray(strain, float), np.asarray(stress, float)
    k = int(np.argmax(stress))
    peak = stress[k]
    keep = (stress[:k + 1] >= lo * peak) & (stress[:k + 1] <= hi * peak)
    if keep.sum() < 3:    # a coarse record: the points up to 0.6 of the peak
        keep = (stress[:k + 1] > 0.0) & (stress[:k + 1] <= 0.6 * peak)
    if keep.sum() < 3:
        raise ValueError("initial_modulus: fewer than 3 points before 0.6 of the peak")
    return float(np.polyfit(strain[:k + 1][keep], stress[:k + 1][keep], 1)[0])


def modulus_between(strain, stress, e1, e2):
    """The slope of stress against strain for strains between e1 and e2 before the peak (a
    least-squares line): the elastic modulus from a window of the loading branch."""
    strain, stress = np.asarray(strain, float), np.asarray(stress, float)
    k = int(np.argmax(stress))
    keep = (strain[:k + 1] >= e1) & (strain[:k + 1] <= e2)
    if keep.sum() < 3:
        raise ValueError(f"modulus_between: fewer than 3 points between strains {e1} and {e2}")
    return float(np.polyfit(strain[:k + 1][keep], stress[:k + 1][keep], 1)[0])


def tension_metrics(strain, stress, strain_platens, length, E):
    """The tension criteria of one curve: ft, the strain at the peak against ft/E and the
    fracture energy G_F = (1/A) integral F d(delta) = length integral sigma d(eps_platens),
    the platens' elongation delta = length eps_platens (the work the test did on the specimen
    per unit area, all of it dissipated once the stress is back to zero)."""
    strain, stress = np.asarray(strain, float), np.asarray(stress, float)
    eps_p = np.asarray(strain_platens, float)
    k = int(np.argmax(stress))
    ft = float(stress[k])
    if ft <= 0.0:
        raise ValueError("tension_metrics: no positive peak on the curve")
    work = float(np.sum(0.5 * (stress[1:] + stress[:-1]) * np.diff(eps_p)) * length)
    return TensionMetrics(ft, float(strain[k]), float(strain[k] / (ft / E)), work,
                          float(stress[-1] / ft))


def criteria(comp, tens, target_ratio, fc_target):
    """dict criterion -> (value, passes) for issue 19's criteria."""
    gf_mc = model_code_fracture_energy(fc_target)
    ratio = comp.fc / tens.ft
    post2 = comp.post_peak[2.0]
    soft = post2 if post2 is not None else (comp.end[1] if comp.end[0] < 2.0 else None)
    return {
        "fc/ft": (ratio, abs(ratio / target_ratio - 1.0) <= 0.10),
        "peak strain": (comp.strain_peak, 1.8e-3 <= comp.strain_peak <= 3.0e-3),
        "lateral/axial at 0.9 fc": (comp.lateral_ratio[0.9], comp.lateral_ratio[0.9] <= 0.5),
        "broken at the peak": (comp.broken[1.0], comp.broken[1.0] <= 0.25),
        "stress at 2 x peak strain / fc": (soft, soft is not None and soft <= 0.8),
        "tension peak strain / (ft/E)": (tens.linearity, tens.linearity <= 1.5),
        "G_F / Model Code": (tens.fracture_energy / gf_mc,
                             0.5 <= tens.fracture_energy / gf_mc <= 2.0),
    }
