// Unit tests of the contact of an element with a rigid face (src/wall_contact.h). Expected
// values are worked out by hand here from the formulas of the header's comment.

#include "wall_contact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace ConcreteDEM;

static const MacroMicro MM{4.0, 3.0, 5.0};

TEST(WallStiffness, IsHalfOfAPairContactOfEqualElements)
{
  // nu = 0.2, alpha = 4: r = (1 - 0.8)/1.2 = 1/6; kn = E pi R (4 + 1/6)/(3 + 5/6) = E pi R 25/23
  const double E = 30e9, R = 2e-3;
  const WallStiffness k(E, 0.2, MM, "test");
  EXPECT_NEAR(k.ratio(), 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(k.normal(R) / (E * PI * R * 25.0 / 23.0), 1.0, 1e-14);
  EXPECT_NEAR(k.tangential(R) / k.normal(R), 1.0 / 6.0, 1e-14);
  // two equal elements pressed together by 2 delta carry the force of one pressed by delta
  // on the face
  const auto pair = link_stiffness(E, 0.2, MM, PI * R * R, 2.0 * R);
  EXPECT_NEAR(pair.Kn * 2.0e-6, k.normal(R) * 1.0e-6, 1e-9 * pair.Kn * 2.0e-6);
}

TEST(WallStiffness, RejectsANonPositiveShearRatioOrModulus)
{
  EXPECT_THROW(WallStiffness(30e9, 0.3, MM, "test"), ParameterError);    // nu > 1/alpha
  EXPECT_THROW(WallStiffness(0.0, 0.2, MM, "test"), ParameterError);
}

TEST(WallNormal, PushesInProportionToTheOverlapAndNeverPulls)
{
  const double kn = 1e8, R = 1e-3;
  EXPECT_DOUBLE_EQ(wall_overlap(0.9e-3, R), 0.1e-3);
  EXPECT_DOUBLE_EQ(wall_normal_force(wall_overlap(0.9e-3, R), kn), 1e4);
  EXPECT_EQ(wall_normal_force(wall_overlap(1.0e-3, R), kn), 0.0);    // just touching
  EXPECT_EQ(wall_normal_force(wall_overlap(1.5e-3, R), kn), 0.0);    // away: no tension
}

TEST(WallShear, StickBelowMuFnThenSlipsAtMuFn)
{
  const Vec3 n{0.0, 0.0, 1.0};
  const double kt = 2e7, Fn = 1e3, mu = 0.3;
  Vec3 shear{0.0, 0.0, 0.0};
  const Vec3 step{1e-6, 0.0, 0.0};    // the element moves along +x by 1 um per step
  // stick: -kt k 1e-6 = -20 k N after k steps, up to mu Fn = 300 N (15 steps)
  for (int k = 1; k <= 15; k++) {
    EXPECT_FALSE(wall_shear_force(shear, n, step, kt, Fn, mu)) << k;
    EXPECT_NEAR(shear.x, -20.0 * k, 1e-9);
  }
  for (int k = 0; k < 5; k++) {
    EXPECT_TRUE(wall_shear_force(shear, n, step, kt, Fn, mu));
    EXPECT_NEAR(shear.x, -mu * Fn, 1e-9);
    EXPECT_EQ(shear.y, 0.0);
  }
  // reversing the motion unloads elastically from the cap: -300 + 20
  EXPECT_FALSE(wall_shear_force(shear, n, {-1e-6, 0.0, 0.0}, kt, Fn, mu));
  EXPECT_NEAR(shear.x, -280.0, 1e-9);
}

TEST(WallShear, TheNormalPartOfTheMotionDoesNotShear)
{
  const Vec3 n{0.0, 0.0, -1.0};
  Vec3 shear{0.0, 0.0, 0.0};
  wall_shear_force(shear, n, {0.0, 2e-6, 5e-6}, 1e7, 1e3, 0.5);
  EXPECT_EQ(shear.z, 0.0);
  EXPECT_NEAR(shear.y, -20.0, 1e-12);
}

TEST(WallShear, CapIsOnTheMagnitudeInTheTangentPlane)
{
  const Vec3 n{1.0, 0.0, 0.0};
  Vec3 shear{0.0, 30.0, 40.0};                                                  // |Fs| = 50
  EXPECT_TRUE(wall_shear_force(shear, n, {0.0, 0.0, 0.0}, 1e7, 100.0, 0.1));    // cap 10
  EXPECT_NEAR(shear.y, 6.0, 1e-12);
  EXPECT_NEAR(shear.z, 8.0, 1e-12);
}

TEST(WallShear, HeldAndFreeAreTheLimits)
{
  const Vec3 n{0.0, 0.0, 1.0};
  const double inf = std::numeric_limits<double>::infinity();
  Vec3 held{0.0, 0.0, 0.0};
  for (int k = 0; k < 1000; k++)
    EXPECT_FALSE(wall_shear_force(held, n, {1e-6, 0, 0}, 1e7, 1.0, inf));
  EXPECT_NEAR(held.x, -1e7 * 1e-3, 1e-6);    // far above any mu Fn: never slips
  Vec3 free{5.0, 0.0, 0.0};
  wall_shear_force(free, n, {1e-6, 0, 0}, 1e7, 1e3, 0.0);
  EXPECT_EQ(norm(free), 0.0);
}

TEST(WallShear, LeavingTheFaceForgetsTheHistory)
{
  const Vec3 n{0.0, 0.0, 1.0};
  Vec3 shear{10.0, 0.0, 0.0};
  wall_shear_force(shear, n, {1e-6, 0, 0}, 1e7, 0.0, 0.5);
  EXPECT_EQ(norm(shear), 0.0);
}

TEST(WallWords, FaceAndFrictionAreParsedAndBadValuesNamed)
{
  EXPECT_EQ(parse_face("wall", "w"), Face::wall);
  EXPECT_EQ(parse_face("layer", "w"), Face::layer);
  EXPECT_THROW(parse_face("plane", "w"), ParameterError);
  EXPECT_DOUBLE_EQ(parse_friction("0.1", "w"), 0.1);
  EXPECT_TRUE(std::isinf(parse_friction("inf", "w")));
  try {
    parse_friction("-0.1", "fix platen");
    FAIL();
  } catch (ParameterError &e) {
    EXPECT_NE(std::string(e.what()).find("-0.1"), std::string::npos);
  }
  EXPECT_THROW(parse_friction("abc", "w"), ParameterError);
}
