#include "tanh_sinh.hpp"

#include <numbers>

namespace softfinger::models::detail {

namespace {
constexpr double kMaxT = 3.2;

TanhSinhNode node_at(double t) {
  const double u = 0.5 * std::numbers::pi * std::sinh(t);
  // 1 - tanh(u) = 1 / (e^u cosh u), exact where tanh(u) itself rounds to 1.
  const double complement = 1.0 / (std::exp(u) * std::cosh(u));
  const double cosh_u = std::cosh(u);
  return {complement, 0.5 * std::numbers::pi * std::cosh(t) / (cosh_u * cosh_u)};
}
}  // namespace

TanhSinhRule::TanhSinhRule() {
  for (double t = 0.0; t <= kMaxT; t += 1.0) levels_[0].push_back(node_at(t));
  for (int l = 1; l <= kMaxLevel; ++l) {
    const double h = std::ldexp(1.0, -l);
    for (double t = h; t <= kMaxT; t += 2.0 * h) levels_[l].push_back(node_at(t));
  }
}

const TanhSinhRule& TanhSinhRule::instance() {
  static const TanhSinhRule rule;
  return rule;
}

}  // namespace softfinger::models::detail
