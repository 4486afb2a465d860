#pragma once
// Tanh-sinh (double-exponential) quadrature on a finite interval, private to models/.
//
// Why this rule: the limit-surface integrands have endpoint singularities that a Gauss or
// midpoint rule converges on only algebraically: the pressure weight (1 - |s|^k)^(1/k) has an
// infinite slope at the patch edge, |s|^k is not smooth at the centre for non-integer k, and
// the closed-form inner integrals carry y^2 log|y| terms at the COR. Splitting the interval at
// those points and using tanh-sinh, x = tanh(pi/2 sinh t), makes every one of them an endpoint
// singularity, where the rule still converges exponentially (Takahasi & Mori 1974; Bailey,
// Jeyabalan & Li 2005, "A comparison of three high-precision quadrature schemes").
//
// The integrand is called as f(x, from_a, to_b) with from_a = x - a and to_b = b - x given
// separately, so that it can evaluate its singular factor from the exact distance to the end
// rather than from x, where 1 - x has cancelled.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace softfinger::models::detail {

struct TanhSinhNode {
  double complement;  // 1 - |x| on the reference interval [-1, 1], > 0
  double weight;      // dx/dt at the node, (pi/2) cosh t / cosh^2(pi/2 sinh t)
};

// Nodes with t = j h, h = 2^-level, stored level by level: level 0 holds t = 0, 1, 2, 3 and
// each further level the odd multiples of its step, up to t = 3.2 (where 1 - |x| ~ 1e-16 and
// the weight ~ 4e-15: every integrand here is bounded, so the cut tail is negligible).
class TanhSinhRule {
 public:
  static constexpr int kMaxLevel = 10;
  static const TanhSinhRule& instance();
  const std::vector<TanhSinhNode>& level(int l) const { return levels_[l]; }

 private:
  TanhSinhRule();
  std::vector<TanhSinhNode> levels_[kMaxLevel + 1];
};

struct QuadratureResult {
  double value = 0.0;
  double magnitude = 0.0;  // integral of |f|: the scale the error is relative to
  double error = 0.0;      // estimated relative error
  int level = 0;
};

// Estimated relative error from three successive levels, assuming the rule's error squares
// with each level once it converges (Bailey et al. 2005): e = r1^(log r1 / log r2).
inline double tanh_sinh_error(double i0, double i1, double i2, double scale) {
  if (scale == 0.0) return 0.0;
  const double r1 = std::abs(i2 - i1) / scale;
  const double r2 = std::abs(i2 - i0) / scale;
  if (r1 == 0.0) return 0.0;
  if (r2 == 0.0 || r1 >= 1.0 || r2 >= 1.0) return r1;
  return std::max(std::pow(r1, std::log(r1) / std::log(r2)), r1 * r1);
}

// Integrates a vector-valued integrand: f(x, from_a, to_b, out) adds nothing and must write all
// `Dim` components of out. Levels are added until every component's estimated relative error
// (relative to the largest component magnitude) is below tolerance; throws std::runtime_error
// if max_level is reached first. scale_floor (>= 0) is a magnitude the error may also be
// measured against: the magnitude of the whole integral when [a, b] is one small piece of it,
// so that a sliver next to a kink is not asked for digits that do not matter.
template <int Dim, class F>
void integrate_tanh_sinh(F&& f, double a, double b, double tolerance, int max_level,
                         double (&value)[Dim], double& magnitude, double scale_floor = 0.0) {
  const TanhSinhRule& rule = TanhSinhRule::instance();
  const double half = 0.5 * (b - a);
  double sum[Dim] = {};
  double abs_sum = 0.0;
  double history[3][Dim] = {};
  double out[Dim];
  auto add = [&](double from_a, double to_b, double weight) {
    f(a + from_a, from_a, to_b, out);
    double largest = 0.0;
    for (int i = 0; i < Dim; ++i) {
      sum[i] += weight * out[i];
      largest = std::max(largest, std::abs(out[i]));
    }
    abs_sum += weight * largest;
  };
  for (int level = 0; level <= max_level; ++level) {
    for (const TanhSinhNode& node : rule.level(level)) {
      const double near = half * node.complement;  // distance of the node from its end
      const double weight = half * node.weight;
      if (node.complement == 1.0) {  // t = 0, the midpoint
        add(half, half, weight);
      } else {
        add(near, 2.0 * half - near, weight);  // next to a
        add(2.0 * half - near, near, weight);  // next to b
      }
    }
    const double h = level == 0 ? 1.0 : std::ldexp(1.0, -level);
    for (int i = 0; i < Dim; ++i) {
      history[0][i] = history[1][i];
      history[1][i] = history[2][i];
      history[2][i] = h * sum[i];
    }
    magnitude = h * abs_sum;
    if (level >= 3) {
      double worst = 0.0;
      for (int i = 0; i < Dim; ++i)
          worst = std::max(worst, tanh_sinh_error(history[0][i], history[1][i], history[2][i],
                                                std::max(magnitude, scale_floor)));
      if (worst <= tolerance) {
        for (int i = 0; i < Dim; ++i) value[i] = history[2][i];
        return;
      }
    }
  }
  char message[128];
  std::snprintf(message, sizeof message,
                "tanh-sinh quadrature did not converge to %.3g within %d levels", tolerance,
                max_level);
  throw std::runtime_error(message);
}

}  // namespace softfinger::models::detail
