/* -*- c++ -*- ----------------------------------------------------------
   concrete-dem: the constitutive law of the Hentz-Donze-Daudeville (2004) model.

   Plain C++17 without LAMMPS types: macro-micro stiffness (Eq. 3, 4), the link's normal law
   with softening, the incremental shear law with its Mohr-Coulomb cap (Eq. 2, 5, 6), the
   contact law (Section 2.3.2) and the local rate laws on the tensile strength (Eq. 10-12).
   Sign convention: the normal force N is positive in tension; the paper's Fn = -N is
   positive in compression. Section numbers refer to shared/SPEC.md.
------------------------------------------------------------------------- */

#ifndef CONCRETE_DEM_CONCRETE_LAW_H
#define CONCRETE_DEM_CONCRETE_LAW_H

#include <cmath>

namespace ConcreteDEM {

// a 3-vector of doubles (Vec3), or of two links' doubles at once (Vec3L, concrete_lanes.h):
// the same operations serve both
template <class T> struct Vec3T {
  T x, y, z;
};
using Vec3 = Vec3T<double>;

template <class T> constexpr Vec3T<T> operator+(const Vec3T<T> &a, const Vec3T<T> &b)
{
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T> constexpr Vec3T<T> operator-(const Vec3T<T> &a, const Vec3T<T> &b)
{
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T> constexpr Vec3T<T> operator*(T s, const Vec3T<T> &a)
{
  return {s * a.x, s * a.y, s * a.z};
}
template <class T> constexpr T dot(const Vec3T<T> &a, const Vec3T<T> &b)
{
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T> constexpr Vec3T<T> cross(const Vec3T<T> &a, const Vec3T<T> &b)
{
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3 &a)
{
  return std::sqrt(dot(a, a));
}

constexpr double PI = 3.14159265358979323846;

// d to its nearest periodic image along a direction of length prd, half_prd = prd / 2
// (infinite along a direction that is not periodic)
inline double nearest_image(double d, double prd, double half_prd)
{
  while (d > half_prd) d -= prd;
  while (d < -half_prd) d += prd;
  return d;
}

/* ---------------------------------------------------------------------
   Macro-micro relations (Section 3, Eq. 3 inverted, Eq. 4)
------------------------------------------------------------------------ */

// Fitted coefficients of the macro-micro relations. The paper calls chi "gamma".
struct MacroMicro {
  double alpha, beta, chi;
};

// Interaction surface of a pair (Eq. 4).
inline double interaction_surface(double radius_a, double radius_b)
{
  const double rmin = radius_a < radius_b ? radius_a : radius_b;
  return PI * rmin * rmin;
}

// Ks/Kn from the macroscopic Poisson ratio; positive only for nu < 1/alpha.
constexpr double stiffness_ratio(double nu, const MacroMicro &mm)
{
  return (1.0 - mm.alpha * nu) / (1.0 + nu);
}

struct Stiffness {
  double Kn, Ks;
};

// Kn = E S (alpha + r) / (D0 (beta + chi r)), Ks = r Kn.
inline Stiffness link_stiffness(double E, double nu, const MacroMicro &mm, double surface,
                                double D0)
{
  const double r = stiffness_ratio(nu, mm);
  const double Kn = E * surface * (mm.alpha + r) / (D0 * (mm.beta + mm.chi * r));
  return {Kn, r * Kn};
}

/* ---------------------------------------------------------------------
   Normal law of a cohesive link (Section 3)
------------------------------------------------------------------------ */

// What a link remembers of its normal history.
struct LinkNormalState {
  double u_max = 0.0;       // largest extension reached after rupture onset (0 before)
  double strength = 0.0;    // T S fixed at onset (the rate law's branch is then frozen)
  bool softening = false;
  bool broken = false;
};

// Softening shapes of the normal law after rupture onset (Section 3). LINEAR is the paper's:
// N falls linearly from T S at u_e to 0 at u_r = (1 + zeta) u_e. EXPONENTIAL (an option, as in
// YADE's CPM): N = T S exp(-(u_max - u_e) / (zeta u_e)), zeta the ductility ratio; the link
// breaks when its envelope has fallen to EXP_RESIDUAL T S, at u_r = u_e (1 + zeta ln(1/EXP_RESIDUAL)).
// BILINEAR (an option, the shape of the Model Code's softening of concrete): a steep drop to
// knee_force T S at u_k = (1 + knee_zeta) u_e, then a tail to zero at u_r = (1 + zeta) u_e; the
// drop makes the tensile peak sharp, the tail keeps the link whole at the lateral extensions of
// a compression test.
enum class Softening { LINEAR = 0, EXPONENTIAL = 1, BILINEAR = 2 };
constexpr double EXP_RESIDUAL = 0.01;

// What a rate law that raised the strength at onset (TS = DIF T_s S) does to the softening
// branch (Section 5 of shared/SPEC.md, "the fracture energy is the material's"): its lengths
// after onset (u_k - u_e, u_r - u_e, the exponential's decay length) are those of the static
// link times DIF^(fracture_exponent - 1), so that the energy of the softening branch grows as
// DIF^fracture_exponent. 2 is the paper's law (every length scales with u_e = TS / Kn, the
// fracture work with DIF^2); 1 keeps the static rupture opening (u_r - u_e as without a rate
// law: the fracture work grows as DIF); 0 keeps the static fracture energy of the branch.
constexpr double FRACTURE_EXPONENT_PAPER = 2.0;

// softening_size L (an option beyond the paper, a crack band rule): the fracture work of a link
// (0.5 T S u_e plus its softening branch, b T S ell) grows with the link's length D0, since
// u_e = T S / Kn and Kn ~ S / D0; per unit of its section it is that of a link of length L when
// the branch's length scale ell is u_e times g = ((L / D0) (0.5 + b) - 0.5) / b (>= 0: a link
// so long that its elastic energy alone exceeds the work breaks at onset). b is the branch's
// energy over T S ell: zeta / 2 (linear), (1 + k_f) k_z / 2 + k_f (zeta - k_z) / 2 (bilinear),
// zeta (1 - EXP_RESIDUAL) (exponential). L <= 0: g = 1, the paper's lengths.
struct NormalLaw {
  Softening shape = Softening::LINEAR;
  double zeta = 0.0;
  double knee_force = 0.0;    // bilinear: N at the knee over T S, in (0, 1)
  double knee_zeta = 0.0;     // bilinear: (u_k - u_e) / u_e, in (0, zeta)
  double fracture_exponent = FRACTURE_EXPONENT_PAPER;    // in [0, 2]
  double softening_size = 0.0;                           // L (length units), <= 0: off

  // the branch's energy over T S ell
  double branch_coefficient() const
  {
    if (shape == Softening::EXPONENTIAL) return zeta * (1.0 - EXP_RESIDUAL);
    if (shape == Softening::BILINEAR)
      return 0.5 * (1.0 + knee_force) * knee_zeta + 0.5 * knee_force * (zeta - knee_zeta);
    return 0.5 * zeta;
  }

  // g of a link of initial length D0 (1 without softening_size, or without softening)
  double size_factor(double D0) const
  {
    if (softening_size <= 0.0 || D0 <= 0.0) return 1.0;
    const double b = branch_coefficient();
    if (b <= 0.0) return 1.0;
    const double g = ((softening_size / D0) * (0.5 + b) - 0.5) / b;
    return g > 0.0 ? g : 0.0;
  }

  // The length scale ell of the softening branch of a link of onset strength TS whose static
  // strength is TS_static (TS_static <= 0: no rate law, ell = u_e): u_e DIF^(m - 2) with
  // DIF = TS / TS_static, m = fracture_exponent, i.e. u_e,static DIF^(m - 1).
  // size: the link's size_factor (1: none)
  double length(double u_e, double TS, double TS_static, double size = 1.0) const
  {
    const double ell =
        (fracture_exponent == FRACTURE_EXPONENT_PAPER || TS_static <= 0.0 || TS == TS_static)
        ? u_e
        : u_e * std::pow(TS / TS_static, fracture_exponent - FRACTURE_EXPONENT_PAPER);
    return size == 1.0 ? ell : ell * size;
  }

  // u_r - u_e over the length scale ell
  double rupture_lengths() const
  {
    return shape == Softening::EXPONENTIAL ? -zeta * std::log(EXP_RESIDUAL) : zeta;
  }

  // u_r / u_e of a link whose softening length is its onset extension (no rate law, or the
  // paper's fracture_exponent 2)
  double rupture_ratio() const { return 1.0 + rupture_lengths(); }

  // the extension at rupture, u_e + rupture_lengths() ell, and the bilinear law's knee,
  // u_e + knee_zeta ell (written as the ratio times u_e where ell = u_e, the paper's case,
  // so that it rounds as it always has)
  double rupture_extension(double u_e, double ell) const
  {
    return ell == u_e ? rupture_ratio() * u_e : u_e + rupture_lengths() * ell;
  }
  double knee_extension(double u_e, double ell) const
  {
    return ell == u_e ? (1.0 + knee_zeta) * u_e : u_e + knee_zeta * ell;
  }

  // the envelope N_env(u_max) for u_e <= u_max < u_r, strength force TS, length scale ell
  double envelope(double u_max, double u_e, double TS, double ell) const
  {
    if (zeta <= 0.0) return TS;
    if (shape == Softening::LINEAR) {
      const double u_r = rupture_extension(u_e, ell);
      return TS * (u_r - u_max) / (u_r - u_e);
    }
    if (shape == Softening::BILINEAR) {
      const double u_k = knee_extension(u_e, ell), u_r = rupture_extension(u_e, ell);
      if (u_max <= u_k) return TS * (1.0 - (1.0 - knee_force) * (u_max - u_e) / (u_k - u_e));
      return TS * knee_force * (u_r - u_max) / (u_r - u_k);
    }
    return TS * std::exp(-(u_max - u_e) / (zeta * ell));
  }
  double envelope(double u_max, double u_e, double TS) const
  {
    return envelope(u_max, u_e, TS, u_e);
  }

  // Tensile force N (positive in tension) of a link at extension u = D - D0 for the current
  // tensile strength force TS = T S (rated by a rate law: TS_static is then the static T_s S,
  // for the softening lengths; <= 0: TS is static). Updates the state: onset at u_e = TS/Kn,
  // softening along the envelope to rupture at u_r, secant unloading to the origin;
  // compression (u <= 0) acts with full Kn whatever the damage.
  double force(double u, double Kn, double TS, LinkNormalState &st, double TS_static = 0.0,
               double size = 1.0) const
  {
    if (st.broken) return 0.0;
    if (u <= 0.0) return Kn * u;    // compression: full stiffness, no limit
    if (!st.softening) {
      if (Kn * u < TS) return Kn * u;
      st.softening = true;
      st.strength = TS;
      st.u_max = u;
    }
    const double u_e = st.strength / Kn;
    const double ell = length(u_e, st.strength, TS_static, size);
    if (u > st.u_max) st.u_max = u;
    if (st.u_max >= rupture_extension(u_e, ell)) {
      st.broken = true;
      return 0.0;
    }
    // envelope value at the largest extension, then the secant through the origin
    return envelope(st.u_max, u_e, st.strength, ell) * (u / st.u_max);
  }

  // Softening damage D = 1 - N_env(u_max) / (T S): 0 before and at onset, 1 at rupture (for
  // linear softening (u_max - u_e) / (u_r - u_e)).
  double damage(const LinkNormalState &st, double Kn, double TS_static = 0.0,
                double size = 1.0) const
  {
    if (st.broken) return 1.0;
    if (!st.softening || st.strength <= 0.0) return 0.0;
    const double u_e = st.strength / Kn;
    return 1.0 -
        envelope(st.u_max, u_e, st.strength, length(u_e, st.strength, TS_static, size)) /
        st.strength;
  }

  // Secant damage D_s = 1 - N_env(u_max) / (Kn u_max), the loss of the secant stiffness (YADE
  // CPM's omega): 0 at onset, 1 at rupture, and above D in between (at 2 u_e with a slowly
  // falling envelope it is already about 1/2)
  double secant_damage(const LinkNormalState &st, double Kn, double TS_static = 0.0,
                       double size = 1.0) const
  {
    if (st.broken) return 1.0;
    if (!st.softening || st.strength <= 0.0 || st.u_max <= 0.0) return 0.0;
    const double u_e = st.strength / Kn;
    return 1.0 -
        envelope(st.u_max, u_e, st.strength, length(u_e, st.strength, TS_static, size)) /
        (Kn * st.u_max);
  }

  // Energy dissipated by a link whose largest extension after onset is u_max (strength TS fixed
  // at onset, TS_static as in force()): the area under the envelope up to u_max less the
  // elastic energy that the secant to the origin still holds, 0.5 N_env u_max; once broken, the
  // whole area to u_r.
  double dissipation(double u_max, double Kn, double TS, double TS_static = 0.0,
                     double size = 1.0) const
  {
    if (TS <= 0.0 || u_max <= 0.0) return 0.0;
    const double u_e = TS / Kn;
    const double ell = length(u_e, TS, TS_static, size);
    const double u_r = rupture_extension(u_e, ell);
    const double u = u_max < u_r ? u_max : u_r;
    double area = 0.5 * TS * u_e;
    if (zeta > 0.0 && u > u_e) {
      const double u_k = knee_extension(u_e, ell);
      if (shape == Softening::LINEAR)
        area += 0.5 * (TS + envelope(u, u_e, TS, ell)) * (u - u_e);
      else if (shape == Softening::BILINEAR && u <= u_k)
        area += 0.5 * (TS + envelope(u, u_e, TS, ell)) * (u - u_e);
      else if (shape == Softening::BILINEAR)
        area += 0.5 * TS * (1.0 + knee_force) * (u_k - u_e) +
            0.5 * (TS * knee_force + envelope(u, u_e, TS, ell)) * (u - u_k);
      else
        area += TS * zeta * ell * (1.0 - std::exp(-(u - u_e) / (zeta * ell)));
    }
    if (u_max >= u_r) return area;
    return area - 0.5 * envelope(u_max, u_e, TS, ell) * u_max;
  }

  // Energy per link dissipated from onset to rupture, the link's fracture work, 0.5 TS u_e plus
  // the area under the softening branch
  double fracture_work(double Kn, double TS, double TS_static = 0.0, double size = 1.0) const
  {
    const double u_e = TS / Kn;
    return dissipation(rupture_extension(u_e, length(u_e, TS, TS_static, size)), Kn, TS, TS_static,
                       size);
  }
};

// The paper's law (linear softening) as a function, as Section 3 writes it.
inline double link_normal_force(double u, double Kn, double TS, double zeta, LinkNormalState &st)
{
  return NormalLaw{Softening::LINEAR, zeta}.force(u, Kn, TS, st);
}

/* ---------------------------------------------------------------------
   Shear law (Eq. 2, 5, 6): incremental, rotated with the pair, capped
------------------------------------------------------------------------ */

// Below this x = (Fs.n)^2 / |Fs|^2 rotate_shear scales by a series: its first omitted term,
// 35/128 x^4, is under 3e-17, below the round-off of a double.
constexpr double ROTATE_SERIES_LIMIT = 1.0e-4;

// Rotates the stored shear force into the plane normal to the centre line dx, keeping its
// magnitude: the tangential part t = Fs - (Fs.n) n, n = dx / |dx|, scaled by |Fs| / |t| =
// 1 / sqrt(1 - x), x = (Fs.n)^2 / |Fs|^2. A pair turns little in a step, so x is small and
// the scale is a series in x. Both come from inv_r2 = 1 / |dx|^2 without the square root
// of |dx|^2, so the link loop's shear force does not wait for it.
inline Vec3 rotate_shear(const Vec3 &Fs, const Vec3 &dx, double inv_r2)
{
  const double p = dot(Fs, dx);
  if (p == 0.0) return Fs;    // already tangent (also Fs = 0)
  const double F2 = dot(Fs, Fs);
  const double q = p * inv_r2;    // (Fs.n) / |dx|
  const Vec3 t = Fs - q * dx;
  const double x = p * q * (1.0 / F2);
  if (x < ROTATE_SERIES_LIMIT) {
    const double x2 = x * x;
    return (1.0 + 0.5 * x + x2 * (0.375 + 0.3125 * x)) * t;
  }
  const double t2 = dot(t, t);
  if (t2 == 0.0) return {0.0, 0.0, 0.0};
  return std::sqrt(F2 / t2) * t;
}

// The same about a unit normal n.
inline Vec3 rotate_shear(const Vec3 &Fs, const Vec3 &n)
{
  return rotate_shear(Fs, n, 1.0);
}

// Scales Fs down to the cap Fs_max; a non-positive cap gives zero shear force.
inline Vec3 cap_shear(const Vec3 &Fs, double Fs_max)
{
  if (Fs_max <= 0.0) return {0.0, 0.0, 0.0};
  const double mag2 = dot(Fs, Fs);
  if (mag2 > Fs_max * Fs_max) return (Fs_max / std::sqrt(mag2)) * Fs;
  return Fs;
}

// One step of Eq. 5-6: rotate the stored force with the pair, add -Ks dUs, cap at Fs_max.
inline Vec3 update_shear(const Vec3 &Fs, const Vec3 &n, const Vec3 &dUs, double Ks, double Fs_max)
{
  return cap_shear(rotate_shear(Fs, n) - Ks * dUs, Fs_max);
}

// The elastic trial force of Eq. 5 before the cap: the stored force rotated with the pair,
// plus -Ks dUs.
inline Vec3 trial_shear(const Vec3 &Fs, const Vec3 &n, const Vec3 &dUs, double Ks)
{
  return rotate_shear(Fs, n) - Ks * dUs;
}

// The same about the centre line dx, inv_r2 = 1 / |dx|^2 (rotate_shear).
inline Vec3 trial_shear(const Vec3 &Fs, const Vec3 &dx, double inv_r2, const Vec3 &dUs, double Ks)
{
  return rotate_shear(Fs, dx, inv_r2) - Ks * dUs;
}

// Shear rupture (an extension of the paper, option shear_rupture): the trial force reaches
// the cap, which includes a cap <= 0 (tension beyond the apex of the Mohr-Coulomb envelope).
inline bool shear_reaches_cap(const Vec3 &trial, double Fs_max)
{
  return Fs_max <= 0.0 || dot(trial, trial) >= Fs_max * Fs_max;
}

/* ---------------------------------------------------------------------
   Dissipated energy (for the energy balance of a run)
------------------------------------------------------------------------ */

// Energy dissipated by the paper's linear softening (NormalLaw::dissipation): 0.5 (TS u_max -
// N_env u_e) before rupture, 0.5 TS u_r once broken.
inline double softening_dissipation(double u_max, double Kn, double TS, double zeta)
{
  return NormalLaw{Softening::LINEAR, zeta}.dissipation(u_max, Kn, TS);
}

// Energy released by the return to the shear cap of Eq. 6 (friction and sliding): the elastic
// energy of the trial force less that of the capped force, (|trial|^2 - |Fs|^2) / (2 Ks).
inline double shear_dissipation(const Vec3 &trial, const Vec3 &Fs, double Ks)
{
  return Ks > 0.0 ? 0.5 * (dot(trial, trial) - dot(Fs, Fs)) / Ks : 0.0;
}

// Elastic energy of a shear spring holding Fs.
inline double shear_energy(const Vec3 &Fs, double Ks)
{
  return Ks > 0.0 ? 0.5 * dot(Fs, Fs) / Ks : 0.0;
}

// cap_shear of a trial force that also gives the energy its return to the cap releases,
// shear_dissipation(trial, capped, Ks), computed from the magnitudes cap_shear needs anyway
inline Vec3 cap_shear(const Vec3 &trial, double Fs_max, double Ks, double &dissipated)
{
  const double mag2 = dot(trial, trial);
  if (Fs_max <= 0.0) {
    dissipated = Ks > 0.0 ? 0.5 * mag2 / Ks : 0.0;
    return {0.0, 0.0, 0.0};
  }
  const double cap2 = Fs_max * Fs_max;
  if (mag2 > cap2) {
    dissipated = Ks > 0.0 ? 0.5 * (mag2 - cap2) / Ks : 0.0;
    return (Fs_max / std::sqrt(mag2)) * trial;
  }
  dissipated = 0.0;
  return trial;
}

// cap_shear of the trial force of a step whose spring end moved by dUs (trial = the stored
// force rotated - Ks dUs), with the energy dissipated over the step by the trapezoid rule: the
// work of the mean of the stored and the new force over the step's displacement, less the
// change of the elastic energy. That is the released energy of the return, (|trial|^2 -
// |Fs|^2) / (2 Ks), plus 0.5 dUs . (trial - Fs): a spring sliding at its cap dissipates
// cap x slip exactly, where the released energy alone adds 0.5 Ks |dUs|^2 a step (an excess
// first order in the time step). Below the cap nothing is dissipated.
inline Vec3 cap_shear(const Vec3 &trial, double Fs_max, double Ks, const Vec3 &dUs,
                      double &dissipated)
{
  const Vec3 capped = cap_shear(trial, Fs_max, Ks, dissipated);
  if (dissipated != 0.0) dissipated += 0.5 * dot(dUs, trial - capped);
  return capped;
}

// Cap of a link: c S + Fn tan(phi_i), Fn = -N (compression positive).
constexpr double link_shear_cap(double c, double surface, double N, double tan_phi_i)
{
  return c * surface - N * tan_phi_i;
}

// The shear cap of a link with the options beyond the paper (Section 3, "compression like
// concrete"):
// - damage_coupled: the cohesion falls with the link's softening damage, c (1 - D);
// - sigma_sat > 0: the friction saturates in compression, Fn tan(phi_i) becomes
//   tan(phi_i) Fs_sat ln(1 + Fn / Fs_sat) with Fs_sat = sigma_sat S (the same slope at Fn = 0,
//   a logarithmic growth beyond Fs_sat); in tension (Fn < 0) the cap stays the paper's line.
// With both off it is link_shear_cap.
struct ShearCap {
  double tan_phi = 0.0;
  bool damage_coupled = false;
  double sigma_sat = 0.0;
  bool secant = false;    // the damage that lowers c is the secant damage (NormalLaw)

  double cap(double c, double surface, double N, double D) const
  {
    const double cohesion = damage_coupled ? c * surface * (1.0 - D) : c * surface;
    const double Fn = -N;
    if (sigma_sat > 0.0 && Fn > 0.0) {
      const double Fsat = sigma_sat * surface;
      return cohesion + tan_phi * Fsat * std::log1p(Fn / Fsat);
    }
    return cohesion + Fn * tan_phi;
  }

  // the damage that lowers the cohesion of a link in state st: 0 unless damage_coupled and
  // softening; the softening damage D or, with secant, the secant damage D_s
  double damage(const NormalLaw &law, const LinkNormalState &st, double Kn, double TS_static = 0.0,
                double size = 1.0) const
  {
    if (!damage_coupled || !st.softening) return 0.0;
    return secant ? law.secant_damage(st, Kn, TS_static, size)
                  : law.damage(st, Kn, TS_static, size);
  }

  // The cap that the shear law needs for a trial force of squared magnitude trial2: cap(),
  // except for an undamaged link in compression whose trial force is below its cohesion c S:
  // then c S, which lies between the trial force and cap() (the friction part is >= 0 in
  // compression), so that the return to the cap and shear rupture come out the same without
  // the logarithm of the saturating friction
  double cap_for_trial(double c, double surface, double N, double D, double trial2) const
  {
    const double cohesion = c * surface;
    if (sigma_sat > 0.0 && D == 0.0 && N <= 0.0 && trial2 < cohesion * cohesion) return cohesion;
    return cap(c, surface, N, D);
  }
};

// Slip softening of the shear cohesion (an option beyond the paper, with shear rupture): a
// link whose trial shear force passes its cap slips plastically instead of breaking at once;
// its cohesion falls linearly with the accumulated plastic slip s and is gone, and the link
// broken, at the slip length s_f = zeta u_s, with u_s = c S / Ks the elastic shear
// displacement at the cohesion. zeta = 0 is the brittle rupture of shear_rupture.
struct SlipSoftening {
  double zeta = 0.0;

  bool active() const { return zeta > 0.0; }
  // the slip length of a link of cohesion force cS (c S) and shear stiffness Ks
  double slip_length(double cS, double Ks) const { return Ks > 0.0 ? zeta * cS / Ks : 0.0; }
  // the damage of the cohesion after a plastic slip s: s / s_f, 1 at and beyond s_f
  double damage(double s, double cS, double Ks) const
  {
    const double sf = slip_length(cS, Ks);
    return sf > 0.0 && s < sf ? s / sf : 1.0;
  }
  // the plastic slip of a step whose trial force of magnitude sqrt(trial2) returns to the cap
  static double slip_increment(double trial2, double cap, double Ks)
  {
    const double mag = std::sqrt(trial2);
    const double over = mag - (cap > 0.0 ? cap : 0.0);
    return over > 0.0 && Ks > 0.0 ? over / Ks : 0.0;
  }
};

// Crushing (an option beyond the paper: a compressive strength of the links with plastic
// compaction). A link whose compressive force -N reaches its yield force
// F_y = C S + h Kn (-u_p) compacts plastically: its compaction u_p <= 0 shortens its rest
// length, and the whole normal law (elastic branch, tensile strength and softening) acts on the
// extension u - u_p from then on. C = 0 is the paper's link, elastic in compression without
// limit; h >= 0 is the hardening of the yield force over Kn (0: perfectly plastic).
struct Crushing {
  double strength = 0.0;     // C (Pa)
  double hardening = 0.0;    // h

  bool active() const { return strength > 0.0; }

  // the compaction after a step at extension u (D - D0) from the compaction u_p before: the
  // return of the elastic trial force Kn (u - u_p) to the yield force, the energy of the
  // plastic compaction added to dissipated (the yield force integrated over its growth)
  double compact(double u, double u_p, double Kn, double S, double &dissipated) const
  {
    const double CS = strength * S;
    if (!(Kn * (u - u_p) < -(CS - hardening * Kn * u_p))) return u_p;
    const double u_p_new = (u + CS / Kn) / (1.0 + hardening);
    dissipated += CS * (u_p - u_p_new) + 0.5 * hardening * Kn * (u_p_new * u_p_new - u_p * u_p);
    return u_p_new;
  }
};

// Damages of one cohesion combined: c (1 - D) (1 - D_slip) = c (1 - combined_damage).
constexpr double combined_damage(double D, double D_slip)
{
  return 1.0 - (1.0 - D) * (1.0 - D_slip);
}

/* ---------------------------------------------------------------------
   Rolling and twisting resistance (an option beyond the paper, with rotations): elastic-
   plastic moments between the two elements of a link or contact, driven by their relative
   rotation. With R = Ra Rb / (Ra + Rb) and Ks the shear stiffness of the pair:
   - rolling (the relative rotation across the centre line): K_r = beta_r Ks R^2, capped at
     eta_r R F_cap;
   - twisting (about the centre line): K_t = beta_t Ks R^2, capped at eta_t R F_cap;
   F_cap is the shear cap of the pair at this step (c S (1 - D) + Fn tan(phi_i) for a link,
   Fn tan(phi_c) for a contact), so a moment is limited by the same capacity as the shear force
   and vanishes with it. The rolling moment is stored as a vector normal to n, rotated with the
   pair like the shear force; the twisting moment as a scalar along n.
------------------------------------------------------------------------ */

struct MomentLaw {
  double beta_r = 0.0, eta_r = 0.0, beta_t = 0.0, eta_t = 0.0;

  bool active() const { return beta_r > 0.0 || beta_t > 0.0; }
  static double radius(double Ra, double Rb) { return Ra * Rb / (Ra + Rb); }

  // One step: the moments on b (rolling Mr, twisting Mt about n) from their stored values and
  // the relative rotation dtheta = (omega_b - omega_a) dt of b against a. Adds the energy the
  // return to the caps releases to dissipated.
  void update(Vec3 &Mr, double &Mt, const Vec3 &n, const Vec3 &dtheta, double Ks, double R,
              double F_cap, double &dissipated) const
  {
    const double R2Ks = R * R * Ks;
    const double twist = dot(dtheta, n);
    const Vec3 roll = dtheta - twist * n;
    const double cap_force = F_cap > 0.0 ? F_cap : 0.0;
    if (beta_r > 0.0) {
      const double Kr = beta_r * R2Ks;
      double released;
      Mr = cap_shear(rotate_shear(Mr, n) - Kr * roll, eta_r * R * cap_force, Kr, released);
      dissipated += released;
    }
    if (beta_t > 0.0) {
      const double Kt = beta_t * R2Ks;
      const double trial = Mt - Kt * twist, cap = eta_t * R * cap_force;
      const double capped = std::fabs(trial) > cap ? std::copysign(cap, trial) : trial;
      if (Kt > 0.0) dissipated += 0.5 * (trial * trial - capped * capped) / Kt;
      Mt = capped;
    }
  }

  // the elastic energy of the moments
  double energy(const Vec3 &Mr, double Mt, double Ks, double R) const
  {
    const double R2Ks = R * R * Ks;
    double e = 0.0;
    if (beta_r > 0.0 && R2Ks > 0.0) e += 0.5 * dot(Mr, Mr) / (beta_r * R2Ks);
    if (beta_t > 0.0 && R2Ks > 0.0) e += 0.5 * Mt * Mt / (beta_t * R2Ks);
    return e;
  }
};

// Cap of a contact: max(Fn, 0) tan(phi_c).
constexpr double contact_shear_cap(double N, double tan_phi_c)
{
  return (N < 0.0 ? -N : 0.0) * tan_phi_c;
}

// Contact (Section 4): compression only, N = Kn (D - D_ref) < 0 for D < D_ref.
constexpr double contact_normal_force(double D, double D_ref, double Kn)
{
  return D < D_ref ? Kn * (D - D_ref) : 0.0;
}

// Reference distance of a contact: min(D0, Ra + Rb) for a broken link, Ra + Rb otherwise. With
// reclose (an option beyond the paper) a broken link resists compression from its own D0, as a
// damaged link of YADE's CPM does: then D_ref = D0, also where D0 > Ra + Rb.
constexpr double contact_reference_distance(double radius_sum, bool was_linked, double D0,
                                            bool reclose = false)
{
  if (was_linked && reclose) return D0;
  return was_linked && D0 < radius_sum ? D0 : radius_sum;
}

/* ---------------------------------------------------------------------
   Local rate law on the tensile strength (Section 5, Eq. 10-12)
------------------------------------------------------------------------ */

// DIF = 1 up to edot_s, (edot/edot_s)^exponent up to edot_t, theta (edot/edot_s)^(1/3) above.
struct RateLaw {
  double edot_s = 0.0;      // static strain rate; 0 means no rate effect
  double exponent = 0.0;    // exponent of the low-rate branch
  double edot_t = 0.0;      // change of slope
  double theta = 1.0;       // factor of the high-rate branch

  double dif(double edot) const
  {
    if (edot_s <= 0.0 || edot <= edot_s) return 1.0;
    if (edot <= edot_t) return std::pow(edot / edot_s, exponent);
    return theta * std::cbrt(edot / edot_s);
  }

  // CEB-FIP Model Code 1990 in tension (Eq. 10); sigma_cs and sigma_co in the same unit.
  static RateLaw ceb(double sigma_cs, double sigma_co = 10.0e6, double edot_s = 3.0e-6)
  {
    const double delta = 1.0 / (10.0 + 6.0 * sigma_cs / sigma_co);
    return {edot_s, 1.016 * delta, 30.0, std::pow(10.0, 7.11 * delta - 2.33)};
  }

  // Malvar and Crawford (1998).
  static RateLaw malvar(double sigma_cs, double sigma_co = 10.0e6, double edot_s = 1.0e-6)
  {
    const double delta = 1.0 / (1.0 + 8.0 * sigma_cs / sigma_co);
    return {edot_s, delta, 1.0, std::pow(10.0, 6.0 * delta - 2.0)};
  }

  // The paper's local law (Eq. 11); theta makes the two branches meet at edot_t.
  static RateLaw hentz(double delta = 1.0 / 38.0, double edot_s = 5.0e-6, double edot_t = 1.0)
  {
    return {edot_s, delta, edot_t, std::pow(edot_t / edot_s, delta - 1.0 / 3.0)};
  }
};

// Discrete strain rate of a pair (Eq. 12): (V_b - V_a).(x_b - x_a) / |x_b - x_a|^2.
constexpr double pair_strain_rate(const Vec3 &dx, const Vec3 &dv)
{
  return dot(dv, dx) / dot(dx, dx);
}

// The filtered strain rate that the rate law sees: an exponential average of Eq. 12 with time
// constant tau, edot_f <- edot_f + w (edot - edot_f), w = 1 - exp(-dt / tau) (exact for an edot
// that is constant over the step); tau = 0 gives w = 1, the paper's instantaneous rate.
inline double rate_filter_weight(double dt, double tau)
{
  return tau > 0.0 ? -std::expm1(-dt / tau) : 1.0;
}

constexpr double filtered_strain_rate(double edot_filtered, double edot, double weight)
{
  return edot_filtered + weight * (edot - edot_filtered);
}

}    // namespace ConcreteDEM

#endif
