#pragma once
// Complete elliptic integrals K(m) and E(m) by the arithmetic-geometric mean, private to models/.
// Taking the complementary modulus k' = sqrt(1 - m) as an input (rather than m) keeps K and E
// accurate next to m = 1, where the disc's angular integral has its logarithmic singularity
// (COR on the integration circle): std::comp_ellint_1 takes k and loses k' to rounding there.
#include <cmath>
#include <numbers>

namespace softfinger::models::detail {

struct CompleteElliptic {
  double K;
  double E;
  double K_minus_E;  // K - E without cancellation (small m: ~ pi m / 4)
};

// m = k^2 in [0, 1) and k_complement = sqrt(1 - m) > 0, both given exactly by the caller.
inline CompleteElliptic complete_elliptic(double m, double k_complement) {
  // K = pi / (2 AGM(1, k')), E = K (1 - sum_{n>=0} 2^(n-1) c_n^2), c_0^2 = m,
  // c_{n+1} = (a_n - b_n) / 2 (Abramowitz & Stegun 17.6).
  double a = 1.0;
  double b = k_complement;
  double power = 0.5;
  double sum = power * m;
  for (int i = 0; i < 40; ++i) {
    const double c = 0.5 * (a - b);
    const double next_a = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = next_a;
    power *= 2.0;
    sum += power * c * c;
    if (std::abs(c) <= 1e-16 * a) break;
  }
  const double K = std::numbers::pi / (2.0 * a);
  return {K, K * (1.0 - sum), K * sum};
}

}  // namespace softfinger::models::detail
