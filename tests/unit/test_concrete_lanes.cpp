// Unit tests of the two-lane arithmetic (src/concrete_lanes.h): each lane must give the bits
// of the scalar functions of concrete_law.h that the link loop uses one link at a time.

#include "concrete_lanes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

using namespace ConcreteDEM;

#if CONCRETE_DEM_LANES

namespace {
bool same_bits(double a, double b)
{
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

Vec3L pack(const Vec3 &a, const Vec3 &b)
{
  return {lanes(a.x, b.x), lanes(a.y, b.y), lanes(a.z, b.z)};
}
}    // namespace

// Stored shear forces turned slightly off the plane normal to dx (series), turned far off it
// (the scalar square root: not flagged), already tangent, and zero.
TEST(Lanes, RotationOfTheShearForceHasTheScalarBits)
{
  std::mt19937_64 gen(20261218);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto random_vec = [&](double scale) {
    return Vec3{scale * unit(gen), scale * unit(gen), scale * unit(gen)};
  };
  int series_lanes = 0, scalar_lanes = 0;
  for (int trial = 0; trial < 2000; trial++) {
    Vec3 dx[2], Fs[2];
    for (int k = 0; k < 2; k++) {
      dx[k] = random_vec(2.0e-3);
      const double r2 = dot(dx[k], dx[k]);
      // tangent part of a random force plus a normal part of relative size eps
      const Vec3 f = random_vec(50.0);
      const Vec3 t = f - (dot(f, dx[k]) / r2) * dx[k];
      const int kind = (trial + 3 * k) % 5;
      const double eps = kind == 0 ? 1e-7 : kind == 1 ? 3e-3 : kind == 2 ? 0.2 : 0.0;
      Fs[k] = t + (eps * norm(t) / std::sqrt(r2)) * dx[k];
      if (kind == 3) Fs[k] = {0.0, 0.0, 0.0};
      if (kind == 4) Fs[k] = {dx[k].y, -dx[k].x, 0.0};    // p = 0 exactly
    }
    const Vec3L dxl = pack(dx[0], dx[1]), Fsl = pack(Fs[0], Fs[1]);
    const Lanes inv_r2 = 1.0 / dot(dxl, dxl);
    LaneMask series;
    const Vec3L r = rotate_shear(Fsl, dxl, inv_r2, series);
    const int bits = lane_bits(series);
    for (int k = 0; k < 2; k++) {
      const Vec3 expected = rotate_shear(Fs[k], dx[k], 1.0 / dot(dx[k], dx[k]));
      const double p = dot(Fs[k], dx[k]);
      // x as rotate_shear forms it
      const double q = p * (1.0 / dot(dx[k], dx[k]));
      const double x = p * q * (1.0 / dot(Fs[k], Fs[k]));
      const bool series_expected = p == 0.0 || x < ROTATE_SERIES_LIMIT;
      ASSERT_EQ((bits >> k) & 1, series_expected ? 1 : 0) << "trial " << trial << " lane " << k;
      if (!series_expected) {
        scalar_lanes++;
        continue;
      }
      series_lanes++;
      const Vec3 got = lane(r, k);
      EXPECT_TRUE(same_bits(got.x, expected.x) && same_bits(got.y, expected.y) &&
                  same_bits(got.z, expected.z))
          << "trial " << trial << " lane " << k << ": " << got.x << " " << expected.x;
    }
  }
  // every kind of force was met in both lanes
  EXPECT_GT(series_lanes, 2000);
  EXPECT_GT(scalar_lanes, 400);
}

// The arithmetic nearest image against the scalar loop, in periodic and open directions.
TEST(Lanes, NearestImageHasTheScalarBits)
{
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> span(-1.45, 1.45);
  const double prd = 0.057, half = 0.5 * prd;
  const Lanes prd_l = {prd, prd}, inv_l = {1.0 / prd, 1.0 / prd}, open_l = {0.0, 0.0};
  int wrapped = 0;
  for (int trial = 0; trial < 20000; trial++) {
    const double a = span(gen) * prd, b = span(gen) * prd;
    // both images equally near: either answer is right, the two need not agree
    if (std::fabs(std::fabs(a) - half) < 1e-12 * prd ||
        std::fabs(std::fabs(b) - half) < 1e-12 * prd)
      continue;
    const Lanes d = lane_nearest_image(lanes(a, b), prd_l, inv_l);
    EXPECT_TRUE(same_bits(d[0], nearest_image(a, prd, half))) << a;
    EXPECT_TRUE(same_bits(d[1], nearest_image(b, prd, half))) << b;
    wrapped += std::fabs(a) > half;
    // an open direction: unchanged
    const Lanes o = lane_nearest_image(lanes(a, b), prd_l, open_l);
    EXPECT_TRUE(same_bits(o[0], a) && same_bits(o[1], b));
  }
  EXPECT_GT(wrapped, 10000);
  // -0.0 keeps its sign, as in the loop
  EXPECT_TRUE(same_bits(lane_nearest_image(lanes(-0.0, 0.0), prd_l, inv_l)[0], -0.0));
}

TEST(Lanes, SelectAndBits)
{
  const Lanes a = {1.0, 2.0}, b = {3.0, 4.0};
  const LaneMask m = a > Lanes{1.5, 1.5};
  EXPECT_EQ(lane_bits(m), 2);
  const Lanes s = lane_select(m, a, b);
  EXPECT_EQ(s[0], 3.0);
  EXPECT_EQ(s[1], 2.0);
  EXPECT_EQ(lane_bits(a < b), 3);
  EXPECT_EQ(lane_sqrt(Lanes{4.0, 2.0})[1], std::sqrt(2.0));
}

#else

TEST(Lanes, RotationOfTheShearForceHasTheScalarBits)
{
  GTEST_SKIP() << "built without two-lane arithmetic (CONCRETE_DEM_LANES 0)";
}

#endif
