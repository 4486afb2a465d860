// The tests' independent oracle (soft_finger_oracle.hpp). Everything here is written from
// docs/model.md's equations, not from the library: no header of models/, plugin/ or sim/ is
// included.
#include "oracle/soft_finger_oracle.hpp"

#include <tinyxml2.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "models/reference_quadrature.hpp"

namespace softfinger::oracle {
namespace {

using test::adaptive_simpson;

// Quadrature tolerance, relative to the integral: far below the simulations' errors (1e-4 and
// up), so the oracle's own error never shows in a test, and far above rounding (an absolute
// tolerance near it would let adaptive Simpson recurse without end).
constexpr double kRelativeTolerance = 1e-11;

// ---- The URDF's own values ----------------------------------------------------------------------

double number_attribute(const tinyxml2::XMLElement& element, const char* name,
                        const std::filesystem::path& file) {
  const char* text = element.Attribute(name);
  if (text == nullptr)
    throw std::runtime_error(file.string() + ": <" + element.Name() + "> has no " + name);
  return std::stod(text);
}

struct XmlFile {
  tinyxml2::XMLDocument document;
  explicit XmlFile(const std::filesystem::path& file) {
    if (document.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS)
      throw std::runtime_error(file.string() + ": cannot read: " + document.ErrorStr());
  }
  const tinyxml2::XMLElement& robot(const std::filesystem::path& file) const {
    const tinyxml2::XMLElement* root = document.FirstChildElement("robot");
    if (root == nullptr) throw std::runtime_error(file.string() + ": no <robot>");
    return *root;
  }
};

Fingertip fingertip_element(const tinyxml2::XMLElement& e, const std::filesystem::path& file) {
  Fingertip f;
  const std::string shape = e.Attribute("shape") ? e.Attribute("shape") : "";
  if (shape != "hemicylinder" && shape != "hemisphere")
    throw std::runtime_error(file.string() + ": fingertip shape '" + shape + "'");
  f.shape = shape == "hemicylinder" ? Shape::hemicylinder : Shape::hemisphere;
  f.radius = number_attribute(e, "radius", file);
  if (f.shape == Shape::hemicylinder) f.length = number_attribute(e, "length", file);
  f.mu = number_attribute(e, "mu", file);
  f.k = number_attribute(e, "k", file);
  f.hertz = e.Attribute("modulus") != nullptr;
  if (f.hertz) {
    f.modulus = number_attribute(e, "modulus", file);
    f.poisson = number_attribute(e, "poisson", file);
  } else {
    f.c = number_attribute(e, "c", file);
    f.gamma = number_attribute(e, "gamma", file);
  }
  return f;
}

bool same(const Fingertip& x, const Fingertip& y) {
  return x.shape == y.shape && x.radius == y.radius && x.length == y.length && x.mu == y.mu &&
         x.k == y.k && x.hertz == y.hertz && x.modulus == y.modulus && x.poisson == y.poisson &&
         x.c == y.c && x.gamma == y.gamma;
}

// ---- The pressure profile (docs/model.md section 2), without its C_k --------------------------

// w(t) = (1 - |t|^k)^(1/k) on |t| <= 1; uniform for k = infinity.
double profile(double t, double k) {
  if (std::isinf(k)) return 1.0;
  const double s = 1.0 - std::pow(std::abs(t), k);
  return s > 0.0 ? std::pow(s, 1.0 / k) : 0.0;
}

// Integral of g over [lo, hi], split at the given interior points (kinks of g), to
// kRelativeTolerance of its size (from a 64-point midpoint estimate).
double split_integral(const std::function<double(double)>& g, double lo, double hi,
                      std::initializer_list<double> kinks) {
  constexpr int kRoughPoints = 64;
  double rough = 0.0;
  for (int i = 0; i < kRoughPoints; ++i) rough += std::abs(g(lo + (i + 0.5) * (hi - lo) / kRoughPoints));
  const double tolerance = kRelativeTolerance * std::max(rough * (hi - lo) / kRoughPoints, 1e-300);
  double sum = 0.0, from = lo;
  for (double kink : kinks) {
    if (kink <= from || kink >= hi) continue;
    sum += adaptive_simpson(g, from, kink, tolerance);
    from = kink;
  }
  return sum + adaptive_simpson(g, from, hi, tolerance);
}

// ---- Mean sliding speed over the patch, weighted by pressure ---------------------------------
//
// Lengths in units of a. The twist tau = (vx, vy, a omega) moves the point (x, y) at
// (vx - tau_omega y, vy + tau_omega x). D(t) / (mu N) = the pressure-weighted mean of |v|.

// Rectangle |x| <= beta, |y| <= 1, pressure w(y). Along x the integral of |v| has a closed form
// (integral of sqrt(u^2 + b^2) du); across, y = sin(theta) takes out w's infinite slope at the
// edges, split where the twist's centre of rotation lies (b = 0) and at y = 0 (w's kink for k <= 1).
double rectangle_mean_speed(double beta, double k, const Twist& tau) {
  const auto along_x = [&](double y) {
    const double b = tau.vx - tau.omega * y;
    if (tau.omega == 0.0) return 2.0 * beta * std::hypot(tau.vy, b);
    const auto primitive = [b](double u) {
      const double r = std::hypot(u, b);
      return 0.5 * (u * r + (b != 0.0 ? b * b * std::asinh(u / std::abs(b)) : 0.0));
    };
    return (primitive(tau.vy + tau.omega * beta) - primitive(tau.vy - tau.omega * beta)) / tau.omega;
  };
  const auto weighted = [&](double theta) {
    const double y = std::sin(theta);
    return profile(y, k) * along_x(y) * std::cos(theta);
  };
  const auto weight = [&](double theta) {
    return profile(std::sin(theta), k) * 2.0 * beta * std::cos(theta);
  };
  const double half_pi = 0.5 * std::numbers::pi;
  double centre_of_rotation = 2.0;  // outside the patch: no kink
  if (tau.omega != 0.0 && std::abs(tau.vx / tau.omega) < 1.0)
    centre_of_rotation = std::asin(tau.vx / tau.omega);
  const double power =
      split_integral(weighted, -half_pi, half_pi, {std::min(0.0, centre_of_rotation),
                                                   std::max(0.0, centre_of_rotation)});
  const double load = split_integral(weight, -half_pi, half_pi, {0.0});
  return power / load;
}

// Disc r <= 1, pressure w(r). Around a circle of radius r, |v|^2 = A + B cos(psi) with
// A = V^2 + (tau_omega r)^2, B = 2 V |tau_omega| r, and the integral over psi is a complete
// elliptic integral of the second kind (std::comp_ellint_2, of modulus m = sqrt(2B / (A + B))):
//   integral over [0, 2 pi] of sqrt(A + B cos psi) = 4 sqrt(A + B) E(m).
// The radius as r = sin(theta), split where the circle passes through the centre of rotation
// (r = V / |tau_omega|, m = 1).
double disc_mean_speed(double k, const Twist& tau) {
  const double V = std::hypot(tau.vx, tau.vy), w = std::abs(tau.omega);
  const auto around = [&](double r) {
    const double A = V * V + w * w * r * r, B = 2.0 * V * w * r;
    if (B == 0.0) return 2.0 * std::numbers::pi * std::sqrt(A);
    const double modulus = std::min(1.0, std::sqrt(2.0 * B / (A + B)));
    return 4.0 * std::sqrt(A + B) * std::comp_ellint_2(modulus);
  };
  const auto weighted = [&](double theta) {
    const double r = std::sin(theta);
    return profile(r, k) * r * around(r) * std::cos(theta);
  };
  const auto weight = [&](double theta) {
    const double r = std::sin(theta);
    return profile(r, k) * 2.0 * std::numbers::pi * r * std::cos(theta);
  };
  const double half_pi = 0.5 * std::numbers::pi;
  const double through_centre = w > 0.0 && V < w ? std::asin(V / w) : 2.0;
  const double power = split_integral(weighted, 0.0, half_pi, {through_centre});
  const double load = split_integral(weight, 0.0, half_pi, {});
  return power / load;
}

double mean_speed(const Patch& p, const Twist& tau) {
  return p.shape == Shape::hemicylinder
             ? rectangle_mean_speed(p.half_length / p.half_width, p.k, tau)
             : disc_mean_speed(p.k, tau);
}

// ---- Minimisation for the integrated surface's radius ------------------------------------------

// Minimum of a convex function on [lo, hi] by golden-section search; throws if it lies at an
// end (the bracket was too small).
double golden_minimum(const std::function<double(double)>& f, double lo, double hi) {
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  const double width = hi - lo;
  double a = lo, b = hi;
  double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
  double f1 = f(x1), f2 = f(x2);
  // The minimum's value is quadratic in the position's error: 1e-6 of the bracket is plenty.
  while (b - a > 1e-6 * width) {
    if (f1 < f2) {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - ratio * (b - a), f1 = f(x1);
    } else {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + ratio * (b - a), f2 = f(x2);
    }
  }
  if (a - lo < 1e-5 * width || hi - b < 1e-5 * width)
    throw std::logic_error("oracle: minimum at the end of its bracket");
  return std::min(f1, f2);
}

struct Vector3 {
  double x, y, z;
};
Vector3 operator*(double s, Vector3 v) { return {s * v.x, s * v.y, s * v.z}; }
Vector3 operator+(Vector3 u, Vector3 v) { return {u.x + v.x, u.y + v.y, u.z + v.z}; }
double dot(Vector3 u, Vector3 v) { return u.x * v.x + u.y * v.y + u.z * v.z; }
Vector3 cross(Vector3 u, Vector3 v) {
  return {u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
}
Vector3 unit(Vector3 v) { return (1.0 / std::sqrt(dot(v, v))) * v; }

// The twists on the plane tau . q = 1 are q / |q|^2 + s1 e1 + s2 e2; their friction power is
// convex in (s1, s2), and the surface's level of q is 1 / its minimum. The optimal twist is the
// surface's normal, whose angle from q stays well below 87 degrees on these surfaces, so
// |s| < 20 / |q| brackets it.
double level_by_twists(const Patch& p, Vector3 q, bool in_plane_symmetric) {
  const double size = std::sqrt(dot(q, q));
  const Vector3 base = (1.0 / (size * size)) * q;
  const Vector3 helper = std::abs(q.z) < 0.9 * size ? Vector3{0, 0, 1} : Vector3{1, 0, 0};
  const Vector3 e1 = unit(cross(q, helper)), e2 = unit(cross(q, e1));
  const double reach = 20.0 / size;
  const auto power = [&](double s1, double s2) {
    const Vector3 t = base + s1 * e1 + s2 * e2;
    return mean_speed(p, {t.x, t.y, t.z});
  };
  if (in_plane_symmetric) {
    // Disc with the force along x: the optimal twist has vy = 0 (its centre of rotation is on
    // the line through the patch centre across the force), a line in the plane.
    const Vector3 across = unit(cross(q, Vector3{0, 1, 0}));
    const auto on_line = [&](double s) {
      const Vector3 t = base + s * across;
      return mean_speed(p, {t.x, 0.0, t.z});
    };
    return 1.0 / golden_minimum(on_line, -reach, reach);
  }
  const auto inner = [&](double s1) {
    return golden_minimum([&](double s2) { return power(s1, s2); }, -reach, reach);
  };
  return 1.0 / golden_minimum(inner, -reach, reach);
}

}  // namespace

Fingertip fingertip_from_urdf(const std::filesystem::path& gripper_urdf) {
  const XmlFile xml(gripper_urdf);
  std::optional<Fingertip> found;
  for (const tinyxml2::XMLElement* e = xml.robot(gripper_urdf).FirstChildElement("softfinger:fingertip");
       e != nullptr; e = e->NextSiblingElement("softfinger:fingertip")) {
    const Fingertip f = fingertip_element(*e, gripper_urdf);
    if (found && !same(*found, f))
      throw std::runtime_error(gripper_urdf.string() + ": the fingertips differ");
    found = f;
  }
  if (!found) throw std::runtime_error(gripper_urdf.string() + ": no softfinger:fingertip");
  return *found;
}

double mass_from_urdf(const std::filesystem::path& object_urdf) {
  const XmlFile xml(object_urdf);
  double mass = 0.0;
  for (const tinyxml2::XMLElement* link = xml.robot(object_urdf).FirstChildElement("link");
       link != nullptr; link = link->NextSiblingElement("link")) {
    const tinyxml2::XMLElement* inertial = link->FirstChildElement("inertial");
    const tinyxml2::XMLElement* m = inertial ? inertial->FirstChildElement("mass") : nullptr;
    if (m != nullptr) mass += number_attribute(*m, "value", object_urdf);
  }
  return mass;
}

// docs/model.md section 3: Hertz against a rigid object, E* = E / (1 - nu^2);
//   line contact (hemicylinder of length L): a = sqrt(4 N R / (pi L E*)),
//   disc (hemisphere):                      a = (3 N R / (4 E*))^(1/3);
// or the fit a = c N^gamma.
Patch patch_at(const Fingertip& f, double normal_force) {
  Patch p;
  p.shape = f.shape;
  p.k = f.k;
  p.mu = f.mu;
  p.normal_force = normal_force;
  if (f.hertz) {
    const double effective_modulus = f.modulus / (1.0 - f.poisson * f.poisson);
    p.half_width = f.shape == Shape::hemicylinder
                       ? std::sqrt(4.0 * normal_force * f.radius /
                                   (std::numbers::pi * f.length * effective_modulus))
                       : std::cbrt(3.0 * normal_force * f.radius / (4.0 * effective_modulus));
  } else {
    p.half_width = f.c * std::pow(normal_force, f.gamma);
  }
  p.half_length = f.shape == Shape::hemicylinder ? 0.5 * f.length : 0.0;
  return p;
}

double friction_power(const Patch& p, const Twist& t) {
  const Twist tau{t.vx, t.vy, p.half_width * t.omega};
  return p.mu * p.normal_force * mean_speed(p, tau);
}

double force_limit(const Patch& p) { return friction_power(p, {1.0, 0.0, 0.0}); }
double moment_limit(const Patch& p) { return friction_power(p, {0.0, 0.0, 1.0}); }

double ellipse_level(const Patch& p, double force, double moment) {
  return std::hypot(force / force_limit(p), moment / moment_limit(p));
}

double integrated_level(const Patch& p, double force_along, double force_across, double moment) {
  const double F = p.mu * p.normal_force;
  const double scale_moment = p.half_width * F;
  if (p.shape == Shape::hemisphere) {
    // The disc is the same in every direction: the force along x.
    return level_by_twists(p, {std::hypot(force_along, force_across) / F, 0.0, moment / scale_moment},
                           true);
  }
  return level_by_twists(p, {force_along / F, force_across / F, moment / scale_moment}, false);
}

double release_onset_grip_force(double mass, double mu) { return mass * kGravity / (2.0 * mu); }

double hold_utilisation(double mass, double mu, double grip_force) {
  return 0.5 * mass * kGravity / (mu * grip_force);
}

// The level falls monotonically with N (both limits grow with N): bisection in ln N from the
// release onset (level >= 1 from the force alone) up.
double pivot_onset_grip_force(const Fingertip& f, double weight, double offset) {
  const auto level = [&](double N) {
    return ellipse_level(patch_at(f, N), 0.5 * weight, 0.5 * weight * std::abs(offset));
  };
  double low = 0.5 * weight / f.mu, high = 2.0 * low;
  while (level(high) > 1.0) low = high, high *= 2.0;
  while (high > low * (1.0 + 1e-11)) {
    const double mid = std::sqrt(low * high);
    (level(mid) > 1.0 ? low : high) = mid;
  }
  return std::sqrt(low * high);
}

// Per patch f_t = W / 2 at every angle and m_z = (W e / 2) sin(theta): on the ellipse at
// sin(theta*) = (m_z,max / (W e / 2)) sqrt(1 - (W / (2 mu N))^2).
std::optional<double> wrist_rotate_onset_angle(const Fingertip& f, double weight, double offset,
                                               double grip_force) {
  const Patch p = patch_at(f, grip_force);
  const double force_use = 0.5 * weight / force_limit(p);
  if (force_use >= 1.0) return 0.0;
  const double sine =
      moment_limit(p) / (0.5 * weight * std::abs(offset)) * std::sqrt(1.0 - force_use * force_use);
  if (!(sine < 1.0)) return std::nullopt;
  return std::asin(sine);
}

}  // namespace softfinger::oracle
