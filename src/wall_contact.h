/* -*- c++ -*- ----------------------------------------------------------
   concrete-dem: the contact of an element with a rigid face (fix platen face wall, SPEC
   Section 6 "Faces as in a real test"), without LAMMPS types.

   The face is a rigid plane with unit normal n pointing from the face into the specimen. An
   element of radius R with centre x touches it when its overlap delta = R - n . (x - p) is
   positive (p a point of the plane). The face only pushes:

   - normal: Fn = k_n delta for delta > 0, else no force and no shear history;
   - shear (incremental, as the pair law's Eq. 2): each step Fs keeps its tangential part and
     Fs <- Fs - k_t dUs, dUs the tangential displacement increment of the element's contact
     point relative to the face; Coulomb cap |Fs| <= mu Fn (mu = infinity: no slip, the
     "held" limit; mu = 0: no friction, the "free" limit).

   Stiffness: the face is half of a pair contact. Two equal elements of radius R in contact
   have D_ref = 2R, S = pi R^2 and Kn = E S (alpha + r) / (D_ref (beta + chi r)), Ks = r Kn
   (Eq. 3, 4): two springs of 2 Kn in series, one on each side of the contact point. An element
   on a rigid face is one of the two halves: k_n = 2 Kn = E pi R (alpha + r) / (beta + chi r),
   k_t = r k_n. Normally it is the stiffness the element has against its own mirror image in
   the face, so a face neither stiffens nor softens the specimen's surface layer relative to
   its inside.
------------------------------------------------------------------------- */

#ifndef CONCRETE_DEM_WALL_CONTACT_H
#define CONCRETE_DEM_WALL_CONTACT_H

#include "concrete_law.h"
#include "concrete_params.h"

#include <cmath>
#include <limits>
#include <string>

namespace ConcreteDEM {

// How a platen meets the specimen (doc/fix_platen.md).
enum class Face {
  layer,    // a layer of the specimen's own elements driven as a rigid body (the paper's)
  wall      // a rigid plane in contact with the specimen: push-only, Coulomb friction
};

inline Face parse_face(const std::string &word, const std::string &where)
{
  if (word == "layer") return Face::layer;
  if (word == "wall") return Face::wall;
  throw ParameterError(where + ": face '" + word + "' must be 'layer' or 'wall'");
}

inline const char *face_name(Face face)
{
  return face == Face::layer ? "layer" : "wall";
}

// The friction coefficient of a face: a number >= 0, or "inf" (no slip).
inline double parse_friction(const std::string &word, const std::string &where)
{
  if (word == "inf") return std::numeric_limits<double>::infinity();
  const double mu = parse_number(word, where + ": friction");
  if (!(mu >= 0.0) || std::isinf(mu))
    throw ParameterError(where + ": friction '" + word + "' must be a number >= 0 or 'inf'");
  return mu;
}

// The springs of a face for a concrete of modulus E, Poisson ratio nu and macro-micro
// coefficients mm: k_n = kn_per_radius R, k_t = ratio k_n.
class WallStiffness {
 public:
  WallStiffness() = default;
  WallStiffness(double E, double nu, const MacroMicro &mm, const std::string &where)
  {
    if (!(E > 0.0)) throw ParameterError(where + ": E must be > 0");
    ratio_ = stiffness_ratio(nu, mm);
    if (!(ratio_ > 0.0))
      throw ParameterError(where + ": Ks/Kn = (1 - alpha nu)/(1 + nu) must be > 0 (nu < 1/alpha)");
    // 2 Kn of a pair of equal elements of radius 1: S = pi, D_ref = 2
    kn_per_radius_ = 2.0 * link_stiffness(E, nu, mm, PI, 2.0).Kn;
  }
  double normal(double radius) const { return kn_per_radius_ * radius; }
  double tangential(double radius) const { return ratio_ * kn_per_radius_ * radius; }
  double kn_per_radius() const { return kn_per_radius_; }
  double ratio() const { return ratio_; }

 private:
  double kn_per_radius_ = 0.0;
  double ratio_ = 0.0;
};

// Overlap of an element (centre height h = n . (x - p) above the face, radius R).
constexpr double wall_overlap(double height, double radius)
{
  return radius - height;
}

// Compressive normal force of the face on the element (along n), zero unless touching.
constexpr double wall_normal_force(double overlap, double kn)
{
  return overlap > 0.0 ? kn * overlap : 0.0;
}

// The shear force on the element after a step: shear (the force of the last step, updated in
// place), n the face's normal, dUs the displacement increment of the contact point relative to
// the face, Fn the normal force of this step. Returns true if the element slips.
inline bool wall_shear_force(Vec3 &shear, const Vec3 &n, const Vec3 &dUs, double kt, double Fn,
                             double mu)
{
  if (Fn <= 0.0 || mu == 0.0) {
    shear = {0.0, 0.0, 0.0};
    return false;
  }
  const Vec3 dUt = dUs - dot(dUs, n) * n;
  shear = shear - dot(shear, n) * n;
  shear = shear - kt * dUt;
  if (std::isinf(mu)) return false;
  const double cap = mu * Fn;
  const double magnitude = norm(shear);
  if (magnitude <= cap) return false;
  shear = (cap / magnitude) * shear;
  return true;
}

}    // namespace ConcreteDEM

#endif
