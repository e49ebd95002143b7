/* -*- c++ -*- ----------------------------------------------------------
   concrete-dem: a rigid ogive-nosed projectile (fix projectile, doc/fix_projectile.md),
   without LAMMPS types.

   The body is a solid of revolution about its axis: a cylindrical shank of diameter d and a
   tangent ogive nose of caliber-radius-head psi (ogive radius s = psi d, psi >= 1/2), its
   tip on the axis. In the meridian half-plane the coordinates are rho >= 0, the distance from
   the axis, and h, the distance behind the tip along the axis (h = 0 at the tip). The nose
   is the arc of radius s centred at (-(s - d/2), l_n) from the tip (0, 0) to the shank's
   start (d/2, l_n), l_n = (d/2) sqrt(4 psi - 1) its length; the shank runs to h = L, the
   flat back face.

   closest() gives the signed distance of a point to the surface (positive outside) and the
   outward normal at the nearest surface point, in (rho, h) components. An element of radius R
   whose centre is at signed distance g from the surface overlaps it by delta = R - g when
   positive; the projectile pushes it along the normal with k_n delta (the stiffness of a
   rigid face, wall_contact.h) and, with friction, resists the sliding of its contact point
   with mu k_n delta against the tangential relative velocity.
------------------------------------------------------------------------- */

#ifndef CONCRETE_DEM_PROJECTILE_H
#define CONCRETE_DEM_PROJECTILE_H

#include "concrete_law.h"
#include "concrete_params.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace ConcreteDEM {

class OgiveProjectile {
 public:
  struct Closest {
    double distance;    // signed: > 0 outside the body, < 0 inside
    double n_rho;       // outward normal at the nearest surface point: radial component
    double n_h;         // and axial component (towards +h, behind the tip)
  };

  OgiveProjectile() = default;
  OgiveProjectile(double diameter, double crh, double length, const std::string &where) :
      d_(diameter), psi_(crh), length_(length)
  {
    if (!(diameter > 0.0) || !std::isfinite(diameter))
      throw ParameterError(where + ": diameter " + std::to_string(diameter) + " must be > 0");
    if (!(crh >= 0.5) || !std::isfinite(crh))
      throw ParameterError(where + ": crh " + std::to_string(crh) +
                           " must be >= 0.5 (a tangent ogive: 0.5 is a hemisphere)");
    s_ = crh * diameter;
    offset_ = s_ - 0.5 * diameter;
    nose_ = 0.5 * diameter * std::sqrt(4.0 * crh - 1.0);
    if (!(length > nose_) || !std::isfinite(length))
      throw ParameterError(where + ": length " + std::to_string(length) +
                           " must exceed the nose's length " + std::to_string(nose_));
  }

  double diameter() const { return d_; }
  double crh() const { return psi_; }
  double length() const { return length_; }
  double ogive_radius() const { return s_; }
  double nose_length() const { return nose_; }

  // the radius of the body at h behind the tip (0 outside [0, L])
  double profile(double h) const
  {
    if (h < 0.0 || h > length_) return 0.0;
    if (h >= nose_) return 0.5 * d_;
    const double a = h - nose_;
    return std::sqrt(std::max(s_ * s_ - a * a, 0.0)) - offset_;
  }

  Closest closest(double rho, double h) const
  {
    const double half = 0.5 * d_;
    // the ray from the arc's centre through the point
    const double cr = rho + offset_, ch = h - nose_;
    const double to_centre = std::sqrt(cr * cr + ch * ch);
    if (inside(rho, h)) {
      // the nearest of the arc, the shank's side and the back face
      Closest best = {-(length_ - h), 0.0, 1.0};
      if (h >= nose_) {
        if (half - rho < -best.distance) best = {-(half - rho), 1.0, 0.0};
      } else if (to_centre > 0.0) {
        const double ur = cr / to_centre, uh = ch / to_centre;
        if (s_ - to_centre < -best.distance) best = {-(s_ - to_centre), ur, uh};
      }
      return best;
    }
    if (h > length_) {
      // behind the back face, or beside its edge
      if (rho <= half) return {h - length_, 0.0, 1.0};
      const double er = rho - half, eh = h - length_;
      const double g = std::sqrt(er * er + eh * eh);
      return {g, er / g, eh / g};
    }
    if (h >= nose_) return {rho - half, 1.0, 0.0};    // beside the shank
    // beside the nose: the arc where the ray meets it, else the tip
    const double ur = cr / to_centre, uh = ch / to_centre;
    if (uh >= -nose_ / s_) return {to_centre - s_, ur, uh};
    const double g = std::sqrt(rho * rho + h * h);
    if (g == 0.0) return {0.0, 0.0, -1.0};
    return {g, rho / g, h / g};
  }

  bool inside(double rho, double h) const { return h >= 0.0 && h <= length_ && rho < profile(h); }

  // the body's volume (the ogive's by quadrature, the shank's exactly), for its default mass
  double volume() const
  {
    const int n = 2000;
    double v = 0.0;
    for (int k = 0; k < n; k++) {
      const double r = profile((k + 0.5) * nose_ / n);
      v += r * r;
    }
    const double half = 0.5 * d_;
    return PI * (v * nose_ / n + half * half * (length_ - nose_));
  }

 private:
  double d_ = 1.0, psi_ = 0.5, length_ = 2.0;
  double s_ = 0.5, offset_ = 0.0, nose_ = 0.5;
};

// The contact force on an element from the projectile, in the frame of the meridian plane:
// the normal force k_n delta along the outward normal, and the friction mu k_n delta against
// the tangential relative velocity vt of the element's contact point (its magnitude |vt|),
// regularised over v_slip: below it the friction grows linearly with |vt|, so that a contact
// that does not slide feels none. The friction is also at most stop_force, the force that
// takes half of |vt| away in one time step (0.5 m_eff |vt| / dt): an explicit step cannot
// integrate a stiffer drag, whose force would reverse the sliding every step and book as
// dissipated energy the elements never lost. Returns the friction's magnitude (a force, >= 0).
inline double projectile_friction(double normal_force, double mu, double vt, double v_slip,
                                  double stop_force)
{
  if (!(mu > 0.0) || !(normal_force > 0.0) || !(vt > 0.0)) return 0.0;
  const double scale = vt < v_slip ? vt / v_slip : 1.0;
  return std::min(mu * normal_force * scale, stop_force);
}

// The force that takes half of the sliding speed vt of a contact point away in one step dt,
// for an element of mass m: m_eff = m, or 2/7 m for a sphere that also rolls (I = 0.4 m R^2:
// 1 / m_eff = 1 / m + R^2 / I).
inline double friction_stop_force(double mass, double vt, double dt, bool rotates)
{
  const double m_eff = rotates ? mass * 2.0 / 7.0 : mass;
  return 0.5 * m_eff * vt / dt;
}

}    // namespace ConcreteDEM

#endif
