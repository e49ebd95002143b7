"""examples/calibration/in.uniaxial between the SHPB's face conditions (-var face layer|wall,
-var friction MU; concretedem.faces) on a small FCC block, each test a few seconds:

- with wall faces the deck writes the material file fix platen reads from the coefficients it
  gives pair_coeff, and fix platen reports both faces with the friction asked;
- the elastic stiffness between frictionless wall faces: the block's modulus between layer
  faces in series with the two faces' contacts, k_n = 2 Kn (doc/fix_platen.md) per element of
  the face layer, computed here from the coefficients;
- friction at the faces confines the block: its lateral strain falls from the frictionless
  face to the face that never slips;
- a tension test with wall faces and a friction with layer faces stop with a message.
"""

from pathlib import Path

import pytest

from closed_form import link_stiffness
from concretedem.faces import FaceCondition
from concretedem.uniaxial import Specimen, elastic_moduli, run_uniaxial
from lmprun import run_deck

ROOT = Path(__file__).resolve().parents[2]
A = 2.8284271247461903e-3          # the FCC lattice constant: nearest neighbours 2 mm apart
R = 1e-3
PREP = f"""
units si
atom_style sphere
atom_modify map array
lattice fcc {A!r}
region box block -1 5 -1 5 -1 9
create_box 1 box
region s block 0 4 0 4 0 8
create_atoms 1 region s
set type 1 diameter {2 * R!r}
set type 1 density 3378
write_data block.data nocoeff
"""
COEFFS = dict(E=30e9, nu=0.05, alpha=3.0, beta=5.0, chi=8.0, T=1e15, c=1e15, phi_i=30.0,
              phi_c=20.0, zeta=3.0)


@pytest.fixture(scope="module")
def block(tmp_path_factory):
    work = tmp_path_factory.mktemp("faces")
    run_deck(PREP, work)
    # the block's extent (element centres) along z: 8 lattice constants
    return work, Specimen(work / "block.data", 8 * A + 2 * R, 16 * A * A)


def elastic(work, spec, name, face, rate=5.0):
    return run_uniaxial(spec, COEFFS, work / name, strain_rate=rate, max_strain=1e-4,
                        loading=FaceCondition.parse(face).loading())


def test_wall_faces_read_the_coefficients_the_deck_gives_the_links(block):
    work, spec = block
    curve = elastic(work, spec, "wall01", "wall-0.1")
    material = dict(line.split() for line in (work / "wall01" / "uniaxial.material")
                    .read_text().splitlines())
    assert {k: float(v) for k, v in material.items()} == COEFFS
    log = curve.log.read_text()
    assert log.count("face wall at z = ") == 2 and "friction 0.1" in log
    assert "(lower face)" in log and "(upper face)" in log
    assert "WARNING" not in log


def test_frictionless_walls_add_their_contacts_in_series(block):
    """The stiffness F / d between frictionless wall faces against that between free layer
    faces: the layers are the block's outermost planes of elements (one largest radius thick),
    driven at their centres; a wall drives the same plane through one contact per element,
    k_n = 2 Kn of two equal elements in contact (doc/fix_platen.md), so the walls' stiffness
    is the layers' in series with two faces of N k_n, N = 41 elements in the z = 0 plane of a
    4 x 4 x 8 FCC block (5 x 5 corners and 4 x 4 face centres). At 1 1/s the block is
    quasi-static (at 5 1/s the walls' stiffness is 3 % above the series')."""
    work, spec = block
    E_wall, _ = elastic_moduli(elastic(work, spec, "wall0", "wall-0", rate=1.0))
    E_layer, _ = elastic_moduli(elastic(work, spec, "free", "layer-free", rate=1.0))
    kn, _ = link_stiffness(R, R, 2 * R, E=COEFFS["E"], nu=COEFFS["nu"], alpha=COEFFS["alpha"],
                           beta=COEFFS["beta"], chi=COEFFS["chi"])
    k_face = 41 * 2 * kn
    # both tests report E = (F / area) / (d / length): F / d = E area / length
    k_layer = E_layer * spec.area / spec.length
    k_wall = E_wall * spec.area / spec.length
    assert k_wall == pytest.approx(1.0 / (1.0 / k_layer + 2.0 / k_face), rel=0.005)
    assert k_wall < 0.97 * k_layer      # the faces' compliance is visible


def test_friction_at_the_faces_confines_the_block(block):
    work, spec = block
    lateral = {}
    for face in ("wall-0", "wall-0.3", "wall-inf"):
        curve = elastic(work, spec, face, face)
        lateral[face] = elastic_moduli(curve)[1]
    assert lateral["wall-0"] > lateral["wall-0.3"] >= lateral["wall-inf"] * (1 - 1e-6)


@pytest.mark.parametrize("variables, message", [
    (dict(face="wall", mode="tension"), "mode tension needs face layer: a wall face pushes only"),
    (dict(face="layer", friction="0.1"), "friction 0.1: a friction coefficient needs face wall"),
    (dict(face="plate"), "face must be layer or wall, not plate"),
])
def test_bad_face_switches_stop_with_a_message(block, variables, message):
    work, spec = block
    with pytest.raises(RuntimeError, match=message):
        run_uniaxial(spec, COEFFS, work / f"bad-{len(message)}", strain_rate=5, max_strain=1e-4,
                     **({"mode": variables.pop("mode")} if "mode" in variables else {}),
                     loading=_raw_loading(**variables))


class _raw_loading:
    """Deck variables as given (no validation), to reach the deck's own checks."""

    def __init__(self, **variables):
        self._v = variables

    def variables(self):
        return dict(platen_layer="1.0", lateral="held", gauge="platens", **self._v)
