// sin and cos together, by fdlibm's kernels (Sun Microsystems, 1993: the
// polynomials glibc and musl build on) after a reduction by pi / 2 in two
// parts. Within an ulp of libm's values, and within 2^-53 of them near a
// zero of the function (the reduction's error, about 1e-26 per quarter
// turn, is all that is left there). About twice as fast as glibc's sin and
// cos, which save and restore the rounding mode at each call: the
// planner's sweeps take one pair at every integration step. Arithmetic
// only, so the same on every machine that builds the project (x86-64's
// baseline has no fused multiply-add to contract into).
#pragma once

#include <cmath>
#include <cstdint>

namespace formsim {

inline void sincos_of(double x, double& s, double& c) {
  // Beyond this the two-constant reduction loses bits; libm reduces exactly.
  if (!(std::abs(x) < 1e6)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2Hi = 1.57079632673412561417e+00;  // the first 33 bits of pi / 2
  constexpr double kPio2Lo = 6.07710050650619224932e-11;  // pi / 2 - kPio2Hi
  // Round to nearest by the 1.5 * 2^52 shift (no rounding instruction in
  // x86-64's baseline, and nearbyint would be a call).
  constexpr double kShift = 6755399441055744.0;
  const double k = (x * kTwoOverPi + kShift) - kShift;
  const double r = (x - k * kPio2Hi) - k * kPio2Lo;  // in [-pi / 4, pi / 4], nearly
  const double z = r * r;
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double sr = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
  const double cw = z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
  const double hz = 0.5 * z, one_minus = 1.0 - hz;
  const double cr = one_minus + (((1.0 - one_minus) - hz) + cw);
  switch (static_cast<std::int64_t>(k) & 3) {
    case 0:
      s = sr;
      c = cr;
      return;
    case 1:
      s = cr;
      c = -sr;
      return;
    case 2:
      s = -sr;
      c = -cr;
      return;
    default:
      s = -cr;
      c = sr;
      return;
  }
}

}  // namespace formsim
