// Unit tests of the constitutive law (src/concrete_law.h) against closed-form values of
// shared/SPEC.md, computed here by hand and not by the code under test.

#include "concrete_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace ConcreteDEM;

TEST(MacroMicro, StiffnessMatchesClosedForm)
{
  // E = 30 GPa, nu = 0.2, alpha = 3, beta = 2, chi = 1; Ra = 1 mm, Rb = 2 mm, D0 = 3 mm
  const MacroMicro mm{3.0, 2.0, 1.0};
  const double S = interaction_surface(1e-3, 2e-3);
  EXPECT_DOUBLE_EQ(S, M_PI * 1e-6);
  const double r = (1.0 - 3.0 * 0.2) / 1.2;    // 1/3
  EXPECT_NEAR(stiffness_ratio(0.2, mm), 1.0 / 3.0, 1e-15);
  const Stiffness k = link_stiffness(30e9, 0.2, mm, S, 3e-3);
  const double Kn = 30e9 * M_PI * 1e-6 * (3.0 + r) / (3e-3 * (2.0 + r));
  EXPECT_NEAR(k.Kn, Kn, 1e-9 * Kn);
  EXPECT_NEAR(k.Ks, Kn / 3.0, 1e-9 * Kn);
}

TEST(MacroMicro, RatioVanishesAtNuOneOverAlpha)
{
  EXPECT_NEAR(stiffness_ratio(0.25, {4.0, 1.0, 1.0}), 0.0, 1e-15);
  EXPECT_LT(stiffness_ratio(0.3, {4.0, 1.0, 1.0}), 0.0);
}

class LinearSoftening : public ::testing::Test {
 protected:
  const double Kn = 2.0e8, TS = 1.0e3, zeta = 2.0;
  const double u_e = TS / Kn, u_r = (1.0 + zeta) * TS / Kn;
};

TEST_F(LinearSoftening, ElasticUpToStrengthThenLinearSofteningToRupture)
{
  LinkNormalState st;
  EXPECT_DOUBLE_EQ(link_normal_force(0.5 * u_e, Kn, TS, zeta, st), 0.5 * TS);
  EXPECT_FALSE(st.softening);
  EXPECT_NEAR(link_normal_force(u_e, Kn, TS, zeta, st), TS, 1e-9 * TS);
  EXPECT_TRUE(st.softening);
  // halfway between u_e and u_r the envelope is at TS/2
  EXPECT_NEAR(link_normal_force(0.5 * (u_e + u_r), Kn, TS, zeta, st), 0.5 * TS, 1e-9 * TS);
  EXPECT_FALSE(st.broken);
  EXPECT_GT(link_normal_force(u_r * (1.0 - 1e-9), Kn, TS, zeta, st), 0.0);
  EXPECT_FALSE(st.broken);
  EXPECT_DOUBLE_EQ(link_normal_force(u_r * (1.0 + 1e-12), Kn, TS, zeta, st), 0.0);
  EXPECT_TRUE(st.broken);
  // broken for good: no tension, and no compression either (that is the contact's job)
  EXPECT_DOUBLE_EQ(link_normal_force(0.5 * u_e, Kn, TS, zeta, st), 0.0);
  EXPECT_DOUBLE_EQ(link_normal_force(-u_e, Kn, TS, zeta, st), 0.0);
}

TEST_F(LinearSoftening, UnloadingFollowsSecantAndReloadingDoesNotRecoverStrength)
{
  LinkNormalState st;
  const double u_m = u_e + 0.25 * (u_r - u_e);    // envelope at 0.75 TS
  const double N_m = link_normal_force(u_m, Kn, TS, zeta, st);
  EXPECT_NEAR(N_m, 0.75 * TS, 1e-9 * TS);
  const double secant = 0.75 * TS / u_m;
  EXPECT_NEAR(link_normal_force(0.5 * u_m, Kn, TS, zeta, st), secant * 0.5 * u_m, 1e-9 * TS);
  EXPECT_NEAR(link_normal_force(u_m, Kn, TS, zeta, st), N_m, 1e-9 * TS);
  // compression acts with full stiffness whatever the damage
  EXPECT_DOUBLE_EQ(link_normal_force(-u_e, Kn, TS, zeta, st), -Kn * u_e);
  // beyond u_m the envelope continues downwards
  EXPECT_NEAR(link_normal_force(u_e + 0.5 * (u_r - u_e), Kn, TS, zeta, st), 0.5 * TS, 1e-9 * TS);
}

TEST_F(LinearSoftening, BrittleLinkBreaksAtOnset)
{
  LinkNormalState st;
  EXPECT_DOUBLE_EQ(link_normal_force(0.99 * u_e, Kn, TS, 0.0, st), 0.99 * TS);
  EXPECT_DOUBLE_EQ(link_normal_force(u_e, Kn, TS, 0.0, st), 0.0);
  EXPECT_TRUE(st.broken);
}

TEST_F(LinearSoftening, StrengthIsFrozenAtOnset)
{
  LinkNormalState st;
  link_normal_force(1.01 * u_e, Kn, TS, zeta, st);
  EXPECT_DOUBLE_EQ(st.strength, TS);
  // a higher strength afterwards (rate law) does not move the softening branch
  const double N = link_normal_force(2.0 * u_e, Kn, 5.0 * TS, zeta, st);
  EXPECT_NEAR(N, TS * (u_r - 2.0 * u_e) / (u_r - u_e), 1e-9 * TS);
}

TEST(ShearLaw, RotationKeepsMagnitudeAndMakesForceTangent)
{
  const Vec3 Fs{3.0, 4.0, 0.0};
  const Vec3 n{1.0 / std::sqrt(2.0), 0.0, 1.0 / std::sqrt(2.0)};
  const Vec3 r = rotate_shear(Fs, n);
  EXPECT_NEAR(norm(r), 5.0, 1e-12);
  EXPECT_NEAR(dot(r, n), 0.0, 1e-12);
}

// Small turns, where rotate_shear scales by its series, and larger ones, where it takes the
// square root: against the exact scale |Fs| / |t| in long double, to a few round-offs.
TEST(ShearLaw, RotationOfSmallAndLargeTurnsMatchesExactScale)
{
  const Vec3 Fs{3.0, -4.0, 1.5};
  const Vec3 p = (1.0 / norm(Fs)) * Fs;
  const Vec3 q = (1.0 / norm(cross(p, Vec3{0.0, 0.0, 1.0}))) * cross(p, Vec3{0.0, 0.0, 1.0});
  for (double angle : {1e-9, 1e-7, 1e-5, 1e-3, 5e-3, 9.9e-3, 1.01e-2, 3e-2, 0.3, 1.2}) {
    // n makes 90 degrees minus angle with Fs: x = sin^2(angle)
    const Vec3 n = std::cos(angle) * q + std::sin(angle) * p;
    const Vec3 r = rotate_shear(Fs, n);
    const long double fn =
        (long double) Fs.x * n.x + (long double) Fs.y * n.y + (long double) Fs.z * n.z;
    const long double tx = Fs.x - fn * n.x, ty = Fs.y - fn * n.y, tz = Fs.z - fn * n.z;
    const long double scale =
        std::sqrt(((long double) dot(Fs, Fs)) / (tx * tx + ty * ty + tz * tz));
    const double tol = 8.0 * std::numeric_limits<double>::epsilon() * norm(Fs);
    EXPECT_NEAR(r.x, (double) (scale * tx), tol) << "angle " << angle;
    EXPECT_NEAR(r.y, (double) (scale * ty), tol) << "angle " << angle;
    EXPECT_NEAR(r.z, (double) (scale * tz), tol) << "angle " << angle;
    EXPECT_NEAR(norm(r), norm(Fs), tol);
  }
}

TEST(ShearLaw, CapsOfLinkAndContact)
{
  const double S = 2.0e-6, c = 10e6, t = std::tan(30.0 * M_PI / 180.0);
  // compression N = -1000 N raises the link cap by 1000 tan(phi_i)
  EXPECT_NEAR(link_shear_cap(c, S, -1000.0, t), 20.0 + 1000.0 * t, 1e-9);
  const Vec3 capped = cap_shear({30.0, 40.0, 0.0}, 25.0);
  EXPECT_NEAR(norm(capped), 25.0, 1e-12);
  EXPECT_NEAR(capped.x / capped.y, 0.75, 1e-12);
  EXPECT_DOUBLE_EQ(norm(cap_shear({1.0, 0.0, 0.0}, -1.0)), 0.0);
  EXPECT_DOUBLE_EQ(contact_shear_cap(500.0, t), 0.0);    // tension: no friction
  EXPECT_NEAR(contact_shear_cap(-500.0, t), 500.0 * t, 1e-12);
}

TEST(Contact, CompressionOnlyAboutReferenceDistance)
{
  EXPECT_DOUBLE_EQ(contact_normal_force(1.9e-3, 2e-3, 1e8), 1e8 * (1.9e-3 - 2e-3));
  EXPECT_DOUBLE_EQ(contact_normal_force(2.1e-3, 2e-3, 1e8), 0.0);
  EXPECT_DOUBLE_EQ(contact_reference_distance(2e-3, true, 1.8e-3), 1.8e-3);
  EXPECT_DOUBLE_EQ(contact_reference_distance(2e-3, true, 2.5e-3), 2e-3);
  EXPECT_DOUBLE_EQ(contact_reference_distance(2e-3, false, 1.8e-3), 2e-3);
  // a crushed link's contact: from its compacted rest length D0 + u_p where shorter
  EXPECT_DOUBLE_EQ(contact_reference_distance(2e-3, true, 1.8e-3 - 0.1e-3), 1.7e-3);
  EXPECT_DOUBLE_EQ(contact_reference_distance(2e-3, true, 2.5e-3 - 0.2e-3), 2e-3);
  EXPECT_DOUBLE_EQ(contact_reference_distance(2e-3, true, 2.5e-3 - 0.6e-3), 1.9e-3);
}

// Oracle table of SPEC Section 5, sigma_cs = 60 MPa
TEST(RateLaw, OracleTable)
{
  const double edot[] = {1.0, 10.0, 100.0};
  const double ceb[] = {1.3243, 1.3934, 2.1488};
  const double malvar[] = {1.3257, 2.8562, 6.1534};
  const double hentz[] = {1.3788, 2.9705, 6.3998};
  const RateLaw c = RateLaw::ceb(60e6), m = RateLaw::malvar(60e6), h = RateLaw::hentz();
  for (int k = 0; k < 3; k++) {
    EXPECT_NEAR(c.dif(edot[k]), ceb[k], 5e-5) << "ceb at " << edot[k];
    EXPECT_NEAR(m.dif(edot[k]), malvar[k], 5e-5) << "malvar at " << edot[k];
    EXPECT_NEAR(h.dif(edot[k]), hentz[k], 5e-5) << "hentz at " << edot[k];
  }
}

TEST(RateLaw, StaticBelowThresholdAndContinuousHentz)
{
  const RateLaw h = RateLaw::hentz();
  EXPECT_DOUBLE_EQ(h.dif(1e-7), 1.0);
  EXPECT_DOUBLE_EQ(h.dif(-5.0), 1.0);    // closing pairs: no rate effect
  EXPECT_NEAR(h.dif(1.0 - 1e-9), h.dif(1.0 + 1e-9), 1e-8);
  EXPECT_DOUBLE_EQ(RateLaw().dif(1e3), 1.0);
}

TEST(RateLaw, DiscreteStrainRate)
{
  // Eq. 12: two elements 2 mm apart separating at 1 mm/s: 0.5 1/s
  EXPECT_DOUBLE_EQ(pair_strain_rate({2e-3, 0.0, 0.0}, {1e-3, 0.0, 0.0}), 0.5);
  EXPECT_DOUBLE_EQ(pair_strain_rate({2e-3, 0.0, 0.0}, {0.0, 1e-3, 0.0}), 0.0);
}

// The energy dissipated by softening is the area under the envelope less the elastic energy
// that the secant still holds: integrated here numerically along the envelope.
TEST_F(LinearSoftening, SofteningDissipationIsTheAreaAboveTheSecant)
{
  EXPECT_EQ(softening_dissipation(0.0, Kn, TS, zeta), 0.0);    // before onset
  EXPECT_NEAR(softening_dissipation(u_e, Kn, TS, zeta), 0.0, 1e-12 * TS * u_e);
  for (double frac : {0.2, 0.5, 0.9}) {
    const double u_max = u_e + frac * (u_r - u_e);
    const int n = 20000;
    double work = 0.0;
    for (int k = 0; k < n; k++) {
      const double u = (k + 0.5) * u_max / n;
      const double N = u < u_e ? Kn * u : TS * (u_r - u) / (u_r - u_e);
      work += N * u_max / n;
    }
    const double N_env = TS * (u_r - u_max) / (u_r - u_e);
    const double expected = work - 0.5 * N_env * u_max;
    EXPECT_NEAR(softening_dissipation(u_max, Kn, TS, zeta), expected, 1e-6 * TS * u_r);
  }
  // broken: the whole area under the envelope, 0.5 TS u_r, also for a brittle link
  EXPECT_DOUBLE_EQ(softening_dissipation(u_r, Kn, TS, zeta), 0.5 * TS * u_r);
  EXPECT_DOUBLE_EQ(softening_dissipation(2.0 * u_r, Kn, TS, zeta), 0.5 * TS * u_r);
  EXPECT_DOUBLE_EQ(softening_dissipation(u_e, Kn, TS, 0.0), 0.5 * TS * u_e);
}

// A spring sliding at its cap dissipates cap x slip (to first order in the step); a cap that
// drops releases all the elastic energy above it.
TEST(ShearLaw, DissipationOfTheReturnToTheCap)
{
  const double Ks = 1.0e8, cap = 50.0, du = 1e-8;
  const Vec3 n = {1.0, 0.0, 0.0};
  const Vec3 Fs = {0.0, -cap, 0.0};
  const Vec3 trial = trial_shear(Fs, n, {0.0, du, 0.0}, Ks);
  EXPECT_DOUBLE_EQ(trial.y, -cap - Ks * du);
  const Vec3 capped = cap_shear(trial, cap);
  // first order in the step: the error is Ks du / (2 cap) = 1 % here
  EXPECT_NEAR(shear_dissipation(trial, capped, Ks), cap * du, 0.0101 * cap * du);
  EXPECT_NEAR(shear_dissipation(trial, capped, Ks), cap * du + 0.5 * Ks * du * du, 1e-12);
  const Vec3 dropped = cap_shear(Fs, 20.0);
  EXPECT_NEAR(shear_dissipation(Fs, dropped, Ks), (cap * cap - 400.0) / (2 * Ks), 1e-15);
  EXPECT_DOUBLE_EQ(shear_energy(Fs, Ks), cap * cap / (2 * Ks));
  // the capping overload gives the same force and that dissipation
  double released = -1.0;
  const Vec3 same = cap_shear(trial, cap, Ks, released);
  EXPECT_EQ(same.y, capped.y);
  EXPECT_NEAR(released, shear_dissipation(trial, capped, Ks), 1e-12 * cap * du);
  cap_shear(Fs, 2.0 * cap, Ks, released);
  EXPECT_EQ(released, 0.0);    // below the cap: elastic, nothing released
  const Vec3 none = cap_shear(Fs, 0.0, Ks, released);
  EXPECT_EQ(none.y, 0.0);
  EXPECT_DOUBLE_EQ(released, shear_energy(Fs, Ks));    // a cap of zero releases it all
}

// With the step's displacement, the return books the trapezoid rule's dissipation: cap x slip
// exactly for a spring sliding at its cap; for a cap that drops from F0 to F1 while the end
// moves by du, the mean force's work less the elastic energy given back; nothing below the cap.
TEST(ShearLaw, DissipationOverAStepByTheTrapezoidRule)
{
  const double Ks = 1.0e8, cap = 50.0, du = 1e-8;
  const Vec3 n = {1.0, 0.0, 0.0};
  const Vec3 Fs = {0.0, -cap, 0.0}, dUs = {0.0, du, 0.0};
  const Vec3 trial = trial_shear(Fs, n, dUs, Ks);
  double d = -1.0;
  const Vec3 capped = cap_shear(trial, cap, Ks, dUs, d);
  EXPECT_EQ(capped.y, cap_shear(trial, cap).y);
  EXPECT_NEAR(d, cap * du, 1e-12 * cap * du);
  // the cap drops to 20 while the end moves: work 0.5 (50 + 20) du, elastic energy 50^2 -> 20^2
  const Vec3 dropped = cap_shear(trial, 20.0, Ks, dUs, d);
  EXPECT_DOUBLE_EQ(dropped.y, -20.0);
  const double expected = 0.5 * (cap + 20.0) * du + (cap * cap - 400.0) / (2 * Ks);
  EXPECT_NEAR(d, expected, 1e-12 * expected);
  cap_shear(trial, 2.0 * cap, Ks, dUs, d);
  EXPECT_EQ(d, 0.0);
}

// Shear rupture: the trial force reaches the cap, or the cap is not positive.
TEST(ShearLaw, ShearRuptureWhereTheTrialForceReachesTheCap)
{
  EXPECT_FALSE(shear_reaches_cap({0.0, 9.99, 0.0}, 10.0));
  EXPECT_TRUE(shear_reaches_cap({0.0, 6.0, 8.0}, 10.0));
  EXPECT_TRUE(shear_reaches_cap({0.0, 0.0, 0.0}, 0.0));
  EXPECT_TRUE(shear_reaches_cap({0.0, 0.0, 0.0}, -1.0));
}

// The filtered strain rate: exact exponential relaxation for a step change of the rate.
TEST(RateLaw, FilteredStrainRateRelaxesExponentially)
{
  EXPECT_EQ(rate_filter_weight(1e-8, 0.0), 1.0);    // instantaneous: the paper's Eq. 12
  const double dt = 1e-8, tau = 2e-6;
  const double w = rate_filter_weight(dt, tau);
  EXPECT_NEAR(w, 1.0 - std::exp(-dt / tau), 1e-16);
  double f = 0.0;
  for (int n = 1; n <= 1000; n++) {
    f = filtered_strain_rate(f, 10.0, w);
    EXPECT_NEAR(f, 10.0 * (1.0 - std::exp(-n * dt / tau)), 1e-12);
  }
  const double held = f;
  for (int n = 1; n <= 1000; n++) {
    f = filtered_strain_rate(f, 0.0, w);
    EXPECT_NEAR(f, held * std::exp(-n * dt / tau), 1e-12);
  }
  EXPECT_EQ(filtered_strain_rate(3.0, 7.0, 1.0), 7.0);
}

/* ---------------------------------------------------------------------
   Options of the link law beyond the paper (SPEC Section 3, "compression like concrete")
------------------------------------------------------------------------ */

class SofteningShapes : public ::testing::Test {
 protected:
  const double Kn = 2.0e8, TS = 1.0e3, zeta = 4.0;
  const double u_e = TS / Kn;
  const NormalLaw linear{Softening::LINEAR, zeta};
  const NormalLaw exponential{Softening::EXPONENTIAL, zeta};
};

TEST_F(SofteningShapes, LinearIsThePapersLaw)
{
  LinkNormalState a, b;
  for (double x : {0.3, 1.0, 1.7, 2.5, 1.2, 3.9, 4.99, 5.01}) {
    const double u = x * u_e;
    EXPECT_DOUBLE_EQ(linear.force(u, Kn, TS, a), link_normal_force(u, Kn, TS, zeta, b));
  }
  EXPECT_TRUE(a.broken);
  EXPECT_DOUBLE_EQ(linear.rupture_ratio(), 1.0 + zeta);
}

TEST_F(SofteningShapes, ExponentialEnvelopeDecaysOverZetaTimesOnsetExtension)
{
  LinkNormalState st;
  EXPECT_DOUBLE_EQ(exponential.force(0.5 * u_e, Kn, TS, st), 0.5 * TS);
  // one decay length past onset the envelope is T S / e
  EXPECT_NEAR(exponential.force(u_e * (1.0 + zeta), Kn, TS, st), TS / M_E, 1e-9 * TS);
  EXPECT_NEAR(exponential.damage(st, Kn), 1.0 - 1.0 / M_E, 1e-12);
  // secant unloading: half the extension, half the force; compression at full stiffness
  EXPECT_NEAR(exponential.force(0.5 * u_e * (1.0 + zeta), Kn, TS, st), 0.5 * TS / M_E, 1e-9 * TS);
  EXPECT_DOUBLE_EQ(exponential.force(-u_e, Kn, TS, st), -Kn * u_e);
  // rupture where the envelope reaches 1 % of T S: u_r = u_e (1 + zeta ln 100)
  const double u_r = u_e * (1.0 + zeta * std::log(100.0));
  EXPECT_NEAR(exponential.rupture_ratio() * u_e, u_r, 1e-12 * u_r);
  EXPECT_GT(exponential.force(u_r * (1.0 - 1e-9), Kn, TS, st), 0.0099 * TS);
  EXPECT_FALSE(st.broken);
  EXPECT_DOUBLE_EQ(exponential.force(u_r * (1.0 + 1e-9), Kn, TS, st), 0.0);
  EXPECT_TRUE(st.broken);
  EXPECT_DOUBLE_EQ(exponential.damage(st, Kn), 1.0);
}

TEST_F(SofteningShapes, DamageIsZeroAtOnsetAndLinearInExtensionForLinearSoftening)
{
  LinkNormalState st;
  linear.force(0.9 * u_e, Kn, TS, st);
  EXPECT_EQ(linear.damage(st, Kn), 0.0);
  linear.force(u_e, Kn, TS, st);
  EXPECT_NEAR(linear.damage(st, Kn), 0.0, 1e-12);
  linear.force(u_e * (1.0 + 0.25 * zeta), Kn, TS, st);    // a quarter of the way to u_r
  EXPECT_NEAR(linear.damage(st, Kn), 0.25, 1e-12);
  linear.force(0.1 * u_e, Kn, TS, st);    // unloading does not heal
  EXPECT_NEAR(linear.damage(st, Kn), 0.25, 1e-12);
}

// the energy dissipated along a monotonic path, by quadrature of the force less the elastic
// energy the secant still holds: the closed forms of dissipation() and fracture_work()
static double dissipated_by_quadrature(const NormalLaw &law, double Kn, double TS, double u_end)
{
  LinkNormalState st;
  const int n = 200000;
  double work = 0.0, prev = 0.0;
  for (int k = 1; k <= n; k++) {
    const double u = u_end * k / n;
    const double N = law.force(u, Kn, TS, st);
    work += 0.5 * (prev + N) * (u_end / n);
    prev = N;
  }
  return work - (st.broken ? 0.0 : 0.5 * prev * u_end);
}

TEST_F(SofteningShapes, DissipationAgreesWithTheWorkDoneOnTheLink)
{
  for (const NormalLaw *law : {&linear, &exponential}) {
    for (double x : {2.0, 4.0, 9.0}) {
      const double u = x * u_e;
      EXPECT_NEAR(law->dissipation(u, Kn, TS), dissipated_by_quadrature(*law, Kn, TS, u),
                  1e-4 * TS * u_e);
    }
  }
  // fracture work: linear 0.5 T S u_r; exponential 0.5 T S u_e + T S zeta u_e (1 - 0.01)
  EXPECT_NEAR(linear.fracture_work(Kn, TS), 0.5 * TS * (1.0 + zeta) * u_e, 1e-12 * TS * u_e);
  EXPECT_NEAR(exponential.fracture_work(Kn, TS), TS * u_e * (0.5 + zeta * 0.99), 1e-9 * TS * u_e);
  const double u_past = 1.01 * exponential.rupture_ratio() * u_e;
  EXPECT_NEAR(dissipated_by_quadrature(exponential, Kn, TS, u_past),
              exponential.fracture_work(Kn, TS), 2e-3 * TS * u_e);
}

TEST(ShearCapOptions, PapersCapWhenOptionsAreOff)
{
  const ShearCap cap{std::tan(30.0 * M_PI / 180.0), false, 0.0};
  for (double N : {-500.0, 0.0, 200.0})
    EXPECT_DOUBLE_EQ(cap.cap(1.0e6, 1e-5, N, 0.7), link_shear_cap(1.0e6, 1e-5, N, cap.tan_phi));
}

TEST(ShearCapOptions, CohesionFallsWithDamage)
{
  const double t = 0.8, c = 2.0e6, S = 1e-5;
  const ShearCap cap{t, true, 0.0};
  EXPECT_NEAR(cap.cap(c, S, -100.0, 0.0), 20.0 + 100.0 * t, 1e-9);
  EXPECT_NEAR(cap.cap(c, S, -100.0, 0.25), 15.0 + 100.0 * t, 1e-9);
  EXPECT_NEAR(cap.cap(c, S, -100.0, 1.0), 100.0 * t, 1e-9);    // friction only when broken
}

TEST(ShearCapOptions, FrictionSaturatesLogarithmicallyInCompression)
{
  const double t = 0.8, c = 2.0e6, S = 1e-5, sat = 10.0e6;
  const ShearCap cap{t, false, sat};
  const double Fsat = sat * S;    // 100 N
  // at Fn = Fsat the friction part is tan(phi) Fsat ln 2; at 10 Fsat it is tan(phi) Fsat ln 11
  EXPECT_NEAR(cap.cap(c, S, -Fsat, 0.0), c * S + t * Fsat * std::log(2.0), 1e-9);
  EXPECT_NEAR(cap.cap(c, S, -10.0 * Fsat, 0.0), c * S + t * Fsat * std::log(11.0), 1e-9);
  // the paper's slope tan(phi) at Fn = 0
  const double h = 1e-6 * Fsat;
  EXPECT_NEAR((cap.cap(c, S, -h, 0.0) - cap.cap(c, S, 0.0, 0.0)) / h, t, 1e-5);
  // in tension the paper's line, down to its apex
  EXPECT_DOUBLE_EQ(cap.cap(c, S, 10.0, 0.0), c * S - 10.0 * t);
}

TEST(Reclose, BrokenLinkResistsCompressionFromItsOwnD0)
{
  // D0 beyond Ra + Rb (gamma > 1): the paper's contact waits for the surfaces to touch
  EXPECT_DOUBLE_EQ(contact_reference_distance(2e-3, true, 2.5e-3, false), 2e-3);
  EXPECT_DOUBLE_EQ(contact_reference_distance(2e-3, true, 2.5e-3, true), 2.5e-3);
  EXPECT_DOUBLE_EQ(contact_reference_distance(2e-3, true, 1.8e-3, true), 1.8e-3);
  // never-linked pairs are not affected
  EXPECT_DOUBLE_EQ(contact_reference_distance(2e-3, false, 2.5e-3, true), 2e-3);
  // no tension
  EXPECT_DOUBLE_EQ(contact_normal_force(2.6e-3, 2.5e-3, 1e8), 0.0);
  EXPECT_NEAR(contact_normal_force(2.4e-3, 2.5e-3, 1e8), -1e8 * 1e-4, 1e-9);
}

TEST(BilinearSoftening, KneeThenTailToRupture)
{
  const double Kn = 2.0e8, TS = 1.0e3, u_e = TS / Kn;
  const NormalLaw law{Softening::BILINEAR, 30.0, 0.2, 1.0};    // knee 0.2 T S at 2 u_e
  LinkNormalState st;
  EXPECT_DOUBLE_EQ(law.force(0.5 * u_e, Kn, TS, st), 0.5 * TS);
  // halfway down the drop: 0.6 T S at 1.5 u_e; at the knee 0.2 T S
  EXPECT_NEAR(law.force(1.5 * u_e, Kn, TS, st), 0.6 * TS, 1e-9 * TS);
  EXPECT_NEAR(law.force(2.0 * u_e, Kn, TS, st), 0.2 * TS, 1e-9 * TS);
  // halfway along the tail (2 u_e to 31 u_e): 0.1 T S
  EXPECT_NEAR(law.force(16.5 * u_e, Kn, TS, st), 0.1 * TS, 1e-9 * TS);
  EXPECT_NEAR(law.damage(st, Kn), 0.9, 1e-12);
  EXPECT_FALSE(st.broken);
  EXPECT_DOUBLE_EQ(law.force(31.0 * u_e * (1 + 1e-12), Kn, TS, st), 0.0);
  EXPECT_TRUE(st.broken);
  // fracture work: 0.5 T S u_e + the trapezoid of the drop + the triangle of the tail
  const double work = TS * u_e * (0.5 + 0.5 * 1.2 * 1.0 + 0.5 * 0.2 * 29.0);
  EXPECT_NEAR(law.fracture_work(Kn, TS), work, 1e-9 * TS * u_e);
  for (double x : {1.5, 2.0, 7.0, 30.0})
    EXPECT_NEAR(law.dissipation(x * u_e, Kn, TS), dissipated_by_quadrature(law, Kn, TS, x * u_e),
                1e-4 * TS * u_e);
}

TEST(SecantDamage, LossOfTheSecantStiffness)
{
  const double Kn = 2.0e8, TS = 1.0e3, u_e = TS / Kn;
  const NormalLaw law{Softening::EXPONENTIAL, 30.0};
  LinkNormalState st;
  law.force(0.5 * u_e, Kn, TS, st);
  EXPECT_EQ(law.secant_damage(st, Kn), 0.0);
  law.force(u_e, Kn, TS, st);
  EXPECT_NEAR(law.secant_damage(st, Kn), 0.0, 1e-12);
  // at 2 u_e: N_env = T S exp(-1/30), secant Kn u_max = 2 T S: D_s = 1 - exp(-1/30) / 2
  law.force(2.0 * u_e, Kn, TS, st);
  EXPECT_NEAR(law.secant_damage(st, Kn), 1.0 - 0.5 * std::exp(-1.0 / 30.0), 1e-12);
  EXPECT_NEAR(law.damage(st, Kn), 1.0 - std::exp(-1.0 / 30.0), 1e-12);
  // the cap with the secant damage: c S (1 - D_s) + Fn tan(phi)
  const ShearCap cap{0.8, true, 0.0, true};
  const double Ds = law.secant_damage(st, Kn);
  EXPECT_NEAR(cap.cap(1e6, 1e-5, -10.0, Ds), 10.0 * (1.0 - Ds) + 8.0, 1e-9);
}

TEST(ShearCapOptions, CapForATrialForceChangesNoOutcome)
{
  const double t = 0.8, c = 2.0e6, S = 1e-5, cS = c * S;    // c S = 20 N
  const ShearCap cap{t, false, 10.0e6};
  // a compressed intact link with a trial force below c S: c S, below cap() and above |trial|
  EXPECT_DOUBLE_EQ(cap.cap_for_trial(c, S, -300.0, 0.0, 15.0 * 15.0), cS);
  EXPECT_LT(cS, cap.cap(c, S, -300.0, 0.0));
  // a trial force at or above c S, tension, or damage: cap() itself
  EXPECT_DOUBLE_EQ(cap.cap_for_trial(c, S, -300.0, 0.0, cS * cS), cap.cap(c, S, -300.0, 0.0));
  EXPECT_DOUBLE_EQ(cap.cap_for_trial(c, S, 5.0, 0.0, 1.0), cap.cap(c, S, 5.0, 0.0));
  EXPECT_DOUBLE_EQ(cap.cap_for_trial(c, S, -300.0, 0.3, 1.0), cap.cap(c, S, -300.0, 0.3));
  // the damage that lowers c: none for an intact link or without the option
  const NormalLaw law{Softening::LINEAR, 2.0};
  LinkNormalState st;
  const double Kn = 2e8, TS = 1e3;
  law.force(2.0 * TS / Kn, Kn, TS, st);    // half-way down: D = 0.5, D_s = 0.75
  EXPECT_EQ(cap.damage(law, st, Kn), 0.0);
  EXPECT_NEAR((ShearCap{t, true, 0.0}.damage(law, st, Kn)), 0.5, 1e-12);
  EXPECT_NEAR((ShearCap{t, true, 0.0, true}.damage(law, st, Kn)), 0.75, 1e-12);
  EXPECT_EQ((ShearCap{t, true, 0.0}.damage(law, LinkNormalState{}, Kn)), 0.0);
}

TEST(SlipSoftening, CohesionFallsLinearlyOverTheSlipLength)
{
  const SlipSoftening slip{10.0};
  const double cS = 20.0, Ks = 4.0e6;    // u_s = c S / Ks = 5e-6 m
  const double sf = 10.0 * 5.0e-6;
  EXPECT_NEAR(slip.slip_length(cS, Ks), sf, 1e-18);
  EXPECT_EQ(slip.damage(0.0, cS, Ks), 0.0);
  EXPECT_NEAR(slip.damage(0.25 * sf, cS, Ks), 0.25, 1e-12);
  EXPECT_EQ(slip.damage(sf, cS, Ks), 1.0);
  EXPECT_EQ(slip.damage(2.0 * sf, cS, Ks), 1.0);
  // off: brittle, and no cohesion means no slip length (the cohesion is gone at once)
  EXPECT_FALSE(SlipSoftening{}.active());
  EXPECT_EQ(slip.damage(0.0, 0.0, Ks), 1.0);
  // the plastic slip of a return to the cap: the excess force over Ks, none below the cap,
  // the whole trial force where the cap is not positive
  EXPECT_NEAR(SlipSoftening::slip_increment(30.0 * 30.0, 20.0, Ks), 10.0 / Ks, 1e-18);
  EXPECT_EQ(SlipSoftening::slip_increment(10.0 * 10.0, 20.0, Ks), 0.0);
  EXPECT_NEAR(SlipSoftening::slip_increment(30.0 * 30.0, -5.0, Ks), 30.0 / Ks, 1e-18);
  // with the tensile damage of cohesion_damage: c (1 - D)(1 - D_slip)
  EXPECT_NEAR(combined_damage(0.5, 0.25), 1.0 - 0.5 * 0.75, 1e-15);
  EXPECT_EQ(combined_damage(0.0, 0.0), 0.0);
}

TEST(SlipSoftening, AConstantSlipRateBreaksTheLinkAtTheSlipLength)
{
  // a link sheared at a constant rate: elastic to c S, then plastic slip at a cap that falls
  // as c S (1 - s / s_f); the cohesion is gone when the plastic slip reaches s_f, i.e. at a
  // total displacement u_s + s_f (u_s of the elastic rise; the elastic unloading on the way
  // down is overtaken by the slip, whose increment is the excess over the cap)
  const SlipSoftening slip{10.0};
  const double cS = 20.0, Ks = 4.0e6, us = cS / Ks, sf = slip.slip_length(cS, Ks);
  const double du = us / 1000.0;
  double F = 0.0, s = 0.0, u = 0.0;
  while (slip.damage(s, cS, Ks) < 1.0 && u < 100.0 * us) {
    u += du;
    const double trial = F + Ks * du;
    const double cap = cS * (1.0 - slip.damage(s, cS, Ks));
    if (trial >= cap) {
      s += SlipSoftening::slip_increment(trial * trial, cap, Ks);
      F = cap;
    } else {
      F = trial;
    }
  }
  // the plastic slip is the displacement beyond the elastic part F / Ks: at rupture u = s_f
  // + (what the spring held, which goes to zero): u within a few increments of s_f + F/Ks
  EXPECT_NEAR(s, sf, 2.0 * du);
  EXPECT_NEAR(u, sf + F / Ks, 3.0 * du);
  EXPECT_LT(u, sf + us);
}

TEST(MomentLaw, ElasticRollingAndTwistingThenTheirCaps)
{
  const MomentLaw law{2.0, 0.5, 1.0, 0.25};
  const double Ks = 1.0e6, R = MomentLaw::radius(2e-3, 2e-3);    // R = 1 mm
  EXPECT_NEAR(R, 1e-3, 1e-15);
  const double Kr = 2.0 * Ks * R * R, Kt = 1.0 * Ks * R * R;
  const Vec3 n = {0.0, 0.0, 1.0};
  Vec3 Mr = {0.0, 0.0, 0.0};
  double Mt = 0.0, dissipated = 0.0;
  // a small relative rotation about x (rolling) and z (twisting): elastic, against it
  const double F_cap = 100.0;
  law.update(Mr, Mt, n, {1e-3, 0.0, 2e-3}, Ks, R, F_cap, dissipated);
  EXPECT_NEAR(Mr.x, -Kr * 1e-3, 1e-15);
  EXPECT_EQ(Mr.z, 0.0);
  EXPECT_NEAR(Mt, -Kt * 2e-3, 1e-15);
  EXPECT_EQ(dissipated, 0.0);
  EXPECT_NEAR(law.energy(Mr, Mt, Ks, R), 0.5 * Kr * 1e-6 + 0.5 * Kt * 4e-6, 1e-18);
  // far beyond: the moments stay at eta R F_cap, the excess energy is released
  const double e_before = law.energy(Mr, Mt, Ks, R);
  law.update(Mr, Mt, n, {1.0, 0.0, 1.0}, Ks, R, F_cap, dissipated);
  EXPECT_NEAR(norm(Mr), 0.5 * R * F_cap, 1e-15);
  EXPECT_LT(Mr.x, 0.0);
  EXPECT_NEAR(Mt, -0.25 * R * F_cap, 1e-15);
  const double trial_r = Kr * (1e-3 + 1.0), trial_t = Kt * (2e-3 + 1.0);
  const double released =
      0.5 * (trial_r * trial_r - Mr.x * Mr.x) / Kr + 0.5 * (trial_t * trial_t - Mt * Mt) / Kt;
  EXPECT_NEAR(dissipated, released, 1e-12 * released);
  EXPECT_GT(dissipated, e_before);
  // a cap of zero (a contact that carries no load): no moment
  law.update(Mr, Mt, n, {0.0, 0.0, 0.0}, Ks, R, 0.0, dissipated);
  EXPECT_EQ(norm(Mr), 0.0);
  EXPECT_EQ(Mt, 0.0);
}

TEST(MomentLaw, TheRollingMomentTurnsWithThePair)
{
  // a stored rolling moment keeps its magnitude and stays normal to the centre line when the
  // pair turns, as the shear force does; the twisting moment is a scalar along n
  const MomentLaw law{1.0, 10.0, 0.0, 0.0};
  Vec3 Mr = {0.0, 3.0, 0.0};    // normal to the old n = x
  double Mt = 0.0, dissipated = 0.0;
  const Vec3 n = {std::sqrt(0.5), std::sqrt(0.5), 0.0};
  law.update(Mr, Mt, n, {0.0, 0.0, 0.0}, 1.0e6, 1e-3, 1.0e6, dissipated);
  EXPECT_NEAR(dot(Mr, n), 0.0, 1e-15);
  EXPECT_NEAR(norm(Mr), 3.0, 1e-12);
  EXPECT_EQ(Mt, 0.0);    // no twisting spring
  EXPECT_FALSE((MomentLaw{}.active()));
  EXPECT_TRUE((MomentLaw{0.0, 0.0, 1.0, 1.0}.active()));
}

// fracture_exponent M: a link rated by DIF at onset keeps the static softening lengths times
// DIF^(M - 1), so the energy of its softening branch grows as DIF^M (closed forms)
TEST(RatedSoftening, LengthsAndFractureWorkScaleAsDifToTheExponent)
{
  const double Kn = 2.0e8, TSs = 1.0e3, dif = 4.0, TS = dif * TSs;
  const double u_es = TSs / Kn, u_e = TS / Kn;    // static and rated onset extensions
  for (const double M : {2.0, 1.0, 0.5, 0.0}) {
    // linear, zeta 3: u_r - u_e = 3 u_es DIF^(M - 1)
    const NormalLaw linear{Softening::LINEAR, 3.0, 0.0, 0.0, M};
    const double soft = 3.0 * u_es * std::pow(dif, M - 1.0);
    LinkNormalState st;
    EXPECT_DOUBLE_EQ(linear.force(0.5 * u_e, Kn, TS, st, TSs), 0.5 * TS);
    EXPECT_NEAR(linear.force(u_e + 0.5 * soft, Kn, TS, st, TSs), 0.5 * TS, 1e-9 * TS);
    EXPECT_FALSE(st.broken);
    EXPECT_NEAR(linear.damage(st, Kn, TSs), 0.5, 1e-12);
    EXPECT_EQ(linear.force(u_e + soft * (1.0 + 1e-9), Kn, TS, st, TSs), 0.0);
    EXPECT_TRUE(st.broken);
    // fracture work: the elastic triangle (DIF^2) plus the softening triangle (DIF^M)
    const double branch = 0.5 * TSs * 3.0 * u_es;    // static branch energy
    EXPECT_NEAR(linear.fracture_work(Kn, TS, TSs), 0.5 * TS * u_e + branch * std::pow(dif, M),
                1e-9 * TS * u_e);
    // the dissipation along the way is the quadrature of the envelope
    for (const double x : {0.25, 0.5, 0.9}) {
      const double u = u_e + x * soft;
      const double N_env = TS * (1.0 - x);
      const double area = 0.5 * TS * u_e + 0.5 * (TS + N_env) * (u - u_e);
      EXPECT_NEAR(linear.dissipation(u, Kn, TS, TSs), area - 0.5 * N_env * u, 1e-9 * TS * u_e);
    }
    // bilinear, knee 0.25 T S at 2 lengths, rupture at 30 lengths
    const NormalLaw bilinear{Softening::BILINEAR, 30.0, 0.25, 2.0, M};
    const double ell = u_es * std::pow(dif, M - 1.0);
    const double work = 0.5 * TS * u_e + 0.5 * TS * 1.25 * 2.0 * ell + 0.5 * 0.25 * TS * 28.0 * ell;
    EXPECT_NEAR(bilinear.fracture_work(Kn, TS, TSs), work, 1e-9 * TS * u_e);
    LinkNormalState sb;
    bilinear.force(u_e, Kn, TS, sb, TSs);
    EXPECT_NEAR(bilinear.force(u_e + 2.0 * ell, Kn, TS, sb, TSs), 0.25 * TS, 1e-9 * TS);
    // exponential: decay length zeta ell, branch energy TS zeta ell (1 - EXP_RESIDUAL)
    const NormalLaw exponential{Softening::EXPONENTIAL, 5.0, 0.0, 0.0, M};
    EXPECT_NEAR(exponential.fracture_work(Kn, TS, TSs),
                0.5 * TS * u_e + TS * 5.0 * ell * (1.0 - EXP_RESIDUAL), 1e-9 * TS * u_e);
  }
}

// softening_size L: links of lengths D0 and 3 D0 with the same section stress have the fracture
// work per unit section of a link of length L (closed forms); off, the law is the paper's bit
// for bit; a link longer than L (1 + 2 b) breaks at onset
TEST(SofteningSize, FractureWorkPerSectionIsThatOfTheReferenceLength)
{
  const double E = 3.0e10, T = 2.0e6, L = 3.0e-3;
  for (const Softening shape : {Softening::LINEAR, Softening::BILINEAR, Softening::EXPONENTIAL}) {
    NormalLaw law{shape, 30.0, 0.25, 2.0};
    law.softening_size = L;
    const double b = law.branch_coefficient();
    // per unit section, the work of a link of length D0: T u_e (0.5 + b g), u_e = T D0 / E
    const double target = T * (T * L / E) * (0.5 + b);
    for (const double D0 : {1.5e-3, 3.0e-3, 4.5e-3, 9.0e-3}) {
      const double S = 2.0e-6 * (D0 / 1e-3) * (D0 / 1e-3);    // any section
      const double Kn = E * S / D0, TS = T * S;
      const double g = law.size_factor(D0);
      EXPECT_NEAR(law.fracture_work(Kn, TS, 0.0, g) / S, target, 1e-9 * target);
      // and the force follows the scaled branch: half way along it (linear) half the strength
      if (shape == Softening::LINEAR) {
        const double u_e = TS / Kn;
        LinkNormalState st;
        law.force(u_e, Kn, TS, st, 0.0, g);
        EXPECT_NEAR(law.force(u_e + 0.5 * 30.0 * g * u_e, Kn, TS, st, 0.0, g), 0.5 * TS, 1e-9 * TS);
        EXPECT_NEAR(law.damage(st, Kn, 0.0, g), 0.5, 1e-9);
      }
    }
    EXPECT_DOUBLE_EQ(law.size_factor(L), 1.0);    // a link of length L keeps its lengths
    // beyond L (1 + 2 b) the elastic energy alone is more: g = 0, the link breaks at onset
    const double D_long = 1.01 * L * (1.0 + 2.0 * b);
    EXPECT_EQ(law.size_factor(D_long), 0.0);
    const double S = 1e-5, Kn = E * S / D_long, TS = T * S;
    LinkNormalState st;
    EXPECT_EQ(law.force(TS / Kn * (1.0 + 1e-12), Kn, TS, st, 0.0, 0.0), 0.0);
    EXPECT_TRUE(st.broken);
    EXPECT_DOUBLE_EQ(law.fracture_work(Kn, TS, 0.0, 0.0), 0.5 * TS * TS / Kn);
  }
  // off (L = 0): the factor is 1 and every function is the paper's, bit for bit
  const NormalLaw paper{Softening::BILINEAR, 30.0, 0.25, 2.0};
  EXPECT_EQ(paper.size_factor(1e-3), 1.0);
  const double Kn = 2.0e8, TS = 1.0e3, u_e = TS / Kn;
  for (const double x : {1.0, 1.5, 3.0, 10.0, 30.9}) {
    LinkNormalState a, b;
    EXPECT_EQ(paper.force(x * u_e, Kn, TS, a), paper.force(x * u_e, Kn, TS, b, 0.0, 1.0));
    EXPECT_EQ(paper.dissipation(x * u_e, Kn, TS), paper.dissipation(x * u_e, Kn, TS, 0.0, 1.0));
  }
}

TEST(RatedSoftening, PaperLawAndStaticLinksUnchanged)
{
  const double Kn = 2.0e8, TS = 1.0e3, u_e = TS / Kn;
  // M = 1 at DIF = 1 (or without a static strength) is the paper's law bit for bit
  const NormalLaw paper{Softening::BILINEAR, 30.0, 0.25, 2.0};
  const NormalLaw opening{Softening::BILINEAR, 30.0, 0.25, 2.0, 1.0};
  for (const double x : {1.0, 1.5, 3.0, 10.0, 30.9}) {
    LinkNormalState a, b, c;
    const double Na = paper.force(x * u_e, Kn, TS, a);
    EXPECT_EQ(Na, opening.force(x * u_e, Kn, TS, b, TS));
    EXPECT_EQ(Na, opening.force(x * u_e, Kn, TS, c));
    EXPECT_EQ(paper.dissipation(x * u_e, Kn, TS), opening.dissipation(x * u_e, Kn, TS, TS));
  }
  // M = 2 ignores the static strength: every length scales with the rated u_e
  LinkNormalState a, b;
  EXPECT_EQ(paper.force(3.0 * 4.0 * u_e, Kn, 4.0 * TS, a),
            paper.force(3.0 * 4.0 * u_e, Kn, 4.0 * TS, b, TS));
}

// crushing C, hardening h: a link compressed past C S compacts, its yield force C S - h Kn u_p,
// the plastic work the area under the yield force
TEST(Crushing, CompactsAtTheYieldForceAndDissipatesItsWork)
{
  const double Kn = 2.0e8, S = 1.0e-5, C = 40.0e6, CS = C * S;    // C S = 400 N
  const Crushing off{};
  double w = 0.0;
  EXPECT_FALSE(off.active());
  const Crushing plastic{C, 0.0};
  EXPECT_TRUE(plastic.active());
  // below the yield force: no compaction
  EXPECT_EQ(plastic.compact(-0.5 * CS / Kn, 0.0, Kn, S, w), 0.0);
  EXPECT_EQ(w, 0.0);
  // perfectly plastic: u - u_p stays at -C S / Kn, the work C S |du_p|
  const double u1 = -3.0 * CS / Kn;
  double up = plastic.compact(u1, 0.0, Kn, S, w);
  EXPECT_NEAR(up, u1 + CS / Kn, 1e-15);
  EXPECT_NEAR(Kn * (u1 - up), -CS, 1e-9);
  EXPECT_NEAR(w, CS * 2.0 * CS / Kn, 1e-12);
  // unloading and reloading below the yield force: the compaction stays
  EXPECT_EQ(plastic.compact(u1 + 0.5 * CS / Kn, up, Kn, S, w), up);
  EXPECT_EQ(plastic.compact(0.0, up, Kn, S, w), up);
  // hardening h = 1: yield force C S - Kn u_p, u_p = (u + C S / Kn) / 2
  const Crushing hard{C, 1.0};
  double wh = 0.0;
  const double uph = hard.compact(u1, 0.0, Kn, S, wh);
  EXPECT_NEAR(uph, 0.5 * (u1 + CS / Kn), 1e-15);
  EXPECT_NEAR(-Kn * (u1 - uph), CS - Kn * uph, 1e-9);
  // the work: the trapezoid of the yield force from C S to C S - Kn u_p over -u_p
  EXPECT_NEAR(wh, -uph * (CS + 0.5 * (-Kn * uph)), 1e-12);
  // in two steps the same compaction and work (path independent on loading)
  double w2 = 0.0;
  const double half = hard.compact(0.5 * (u1 + uph * 0 - CS / Kn), 0.0, Kn, S, w2);
  const double full = hard.compact(u1, half, Kn, S, w2);
  EXPECT_NEAR(full, uph, 1e-15);
  EXPECT_NEAR(w2, wh, 1e-12);
}
