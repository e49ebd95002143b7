// The geometry of the rigid ogive-nosed projectile (projectile.h): nose length, profile,
// signed distances and normals at points with closed-form answers, and the friction law.

#include "projectile.h"

#include <gtest/gtest.h>

#include <cmath>

using ConcreteDEM::OgiveProjectile;
using ConcreteDEM::ParameterError;

namespace {

// Hanchak et al. (1992): 25.4 mm diameter, CRH 3
const double D = 0.0254, PSI = 3.0, LEN = 0.1434;

TEST(Projectile, NoseLengthAndProfileOfATangentOgive)
{
  const OgiveProjectile p(D, PSI, LEN, "test");
  const double s = PSI * D;
  EXPECT_NEAR(p.nose_length(), 0.5 * D * std::sqrt(4 * PSI - 1), 1e-15);
  EXPECT_NEAR(p.nose_length(), std::sqrt(s * s - (s - D / 2) * (s - D / 2)), 1e-15);
  EXPECT_NEAR(p.profile(0.0), 0.0, 1e-15);                  // the tip
  EXPECT_NEAR(p.profile(p.nose_length()), D / 2, 1e-15);    // tangent to the shank
  EXPECT_NEAR(p.profile(0.5 * (p.nose_length() + LEN)), D / 2, 0.0);
  // the slope is continuous at the shank: the profile just ahead is below d/2 by O(dh^2)
  const double dh = 1e-5;
  EXPECT_LT(D / 2 - p.profile(p.nose_length() - dh), 1e-8);
  // a hemisphere (psi = 1/2): nose length d/2, profile a quarter circle
  const OgiveProjectile h(D, 0.5, LEN, "test");
  EXPECT_NEAR(h.nose_length(), D / 2, 1e-15);
  EXPECT_NEAR(h.profile(D / 4), std::sqrt(D * D / 4 - D * D / 16), 1e-15);
}

TEST(Projectile, SignedDistancesAndNormals)
{
  const OgiveProjectile p(D, PSI, LEN, "test");
  // ahead of the tip on the axis
  auto c = p.closest(0.0, -0.01);
  EXPECT_NEAR(c.distance, 0.01, 1e-15);
  EXPECT_NEAR(c.n_h, -1.0, 1e-15);
  // beside the shank
  c = p.closest(D / 2 + 0.003, 0.1);
  EXPECT_NEAR(c.distance, 0.003, 1e-15);
  EXPECT_NEAR(c.n_rho, 1.0, 0.0);
  // behind the back face
  c = p.closest(0.002, LEN + 0.004);
  EXPECT_NEAR(c.distance, 0.004, 1e-15);
  // a point on the arc, moved out along the arc's normal by g
  const double s = PSI * D, off = s - D / 2, hn = p.nose_length();
  const double angle = -0.5 * std::asin(hn / s);    // half way along the arc
  const double ur = std::cos(angle), uh = std::sin(angle), g = 0.002;
  c = p.closest(-off + (s + g) * ur, hn + (s + g) * uh);
  EXPECT_NEAR(c.distance, g, 1e-14);
  EXPECT_NEAR(c.n_rho, ur, 1e-12);
  EXPECT_NEAR(c.n_h, uh, 1e-12);
  // and inside by g: negative, the same normal
  c = p.closest(-off + (s - g) * ur, hn + (s - g) * uh);
  EXPECT_NEAR(c.distance, -g, 1e-14);
  EXPECT_TRUE(p.inside(-off + (s - g) * ur, hn + (s - g) * uh));
  // inside the shank, nearer its side than the back face
  c = p.closest(D / 2 - 0.001, 0.1);
  EXPECT_NEAR(c.distance, -0.001, 1e-15);
  EXPECT_NEAR(c.n_rho, 1.0, 0.0);
  // the distance is continuous across the surface of the nose
  const double h = 0.3 * hn, r = p.profile(h);
  EXPECT_NEAR(p.closest(r * (1 + 1e-9), h).distance, 0.0, 1e-10);
  EXPECT_NEAR(p.closest(r * (1 - 1e-9), h).distance, 0.0, 1e-10);
}

TEST(Projectile, VolumeOfTheShankAndTheNose)
{
  // a hemispherical nose: (2/3) pi (d/2)^3, the shank pi (d/2)^2 (L - d/2)
  const OgiveProjectile h(D, 0.5, LEN, "test");
  const double a = D / 2;
  EXPECT_NEAR(h.volume(), 2.0 / 3.0 * M_PI * a * a * a + M_PI * a * a * (LEN - a),
              1e-6 * h.volume());
}

TEST(Projectile, BadShapesStopWithTheValue)
{
  EXPECT_THROW(OgiveProjectile(0.0, PSI, LEN, "fix projectile"), ParameterError);
  try {
    OgiveProjectile(D, 0.3, LEN, "fix projectile");
    FAIL();
  } catch (ParameterError &e) {
    EXPECT_NE(std::string(e.what()).find("crh 0.3"), std::string::npos);
  }
  EXPECT_THROW(OgiveProjectile(D, PSI, 0.01, "fix projectile"), ParameterError);
}

TEST(Projectile, FrictionIsCoulombBeyondTheSlipSpeed)
{
  const double big = 1e30;
  EXPECT_DOUBLE_EQ(ConcreteDEM::projectile_friction(100.0, 0.1, 2.0, 0.01, big), 10.0);
  EXPECT_DOUBLE_EQ(ConcreteDEM::projectile_friction(100.0, 0.1, 0.005, 0.01, big), 5.0);
  EXPECT_DOUBLE_EQ(ConcreteDEM::projectile_friction(100.0, 0.0, 2.0, 0.01, big), 0.0);
  EXPECT_DOUBLE_EQ(ConcreteDEM::projectile_friction(0.0, 0.1, 2.0, 0.01, big), 0.0);
}

TEST(Projectile, FrictionTakesAtMostHalfTheSlidingSpeedInAStep)
{
  // an element of 1e-5 kg sliding at 0.1 m/s, dt 1e-8 s: 50 N stop half of it in a step
  // (2/7 of that if it rolls); Coulomb's 10 N is below, 1000 N above
  const double m = 1e-5, vt = 0.1, dt = 1e-8;
  EXPECT_DOUBLE_EQ(ConcreteDEM::friction_stop_force(m, vt, dt, false), 50.0);
  EXPECT_DOUBLE_EQ(ConcreteDEM::friction_stop_force(m, vt, dt, true), 50.0 * 2.0 / 7.0);
  const double stop = ConcreteDEM::friction_stop_force(m, vt, dt, false);
  EXPECT_DOUBLE_EQ(ConcreteDEM::projectile_friction(100.0, 0.1, vt, 1e-3, stop), 10.0);
  EXPECT_DOUBLE_EQ(ConcreteDEM::projectile_friction(1e4, 0.1, vt, 1e-3, stop), 50.0);
  // the step it takes: dv = f dt / m = vt / 2 when capped
  EXPECT_DOUBLE_EQ(ConcreteDEM::projectile_friction(1e4, 0.1, vt, 1e-3, stop) * dt / m, 0.5 * vt);
}

}    // namespace
