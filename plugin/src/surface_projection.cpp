#include "softfinger/plugin/surface_projection.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

namespace softfinger::plugin {
namespace {

// One state of Newton's method on R(v) = v + K'(P(v) - z) (surface_projection.hpp).
struct NewtonState {
  Eigen::Vector3d v, P, R;
  Eigen::Matrix3d dP;  // dP/dv at v
};

class Projection {
 public:
  Projection(const models::IntegratedLimitSurface& surface, double log_beta, const Eigen::Matrix3d& Ks,
             const Eigen::Vector3d& z)
      : surface_(surface), log_beta_(log_beta), Ks_(Ks), z_(z), size_of_twists_((Ks * z).norm()) {}

  NewtonState at(const Eigen::Vector3d& v) const {
    NewtonState s;
    s.v = v;
    s.P = surface_.point(v, log_beta_, &s.dP);
    s.R = v + Ks_ * (s.P - z_);
    return s;
  }

  // From a previous twist's direction u: P(c u) = P(u) for any c > 0, and the c that best satisfies
  // R = 0 along u is c = u . K'(z - P(u)) / |u|^2. False if c <= 0 (u points to the far side).
  bool start_from_direction(const Eigen::Vector3d& u, NewtonState& s) const {
    s = at(u);
    const double c = u.dot(Ks_ * (z_ - s.P)) / u.squaredNorm();
    if (!(c > 0.0)) return false;
    s.v = c * u;
    s.dP /= c;  // P depends on the direction only: dP/dv scales as 1 / |v|
    s.R = s.v + Ks_ * (s.P - z_);
    return true;
  }

  // The solution for a trial just outside. There q* is near the radial point z / level, the twist
  // is along that point's normal n and z - q* = c K'^-1 n, whose component along n is
  // n . (z - z / level): c = n . (z - z / level) / (n^T K'^-1 n). (Starting from K' (z - z / level)
  // instead, the twist's direction is K' z's, which for an anisotropic K' can be far from any
  // normal nearby: Newton then lands on the far side of the surface.)
  NewtonState start_near_radial_point(double level) const {
    Eigen::Vector3d normal;
    surface_.level(z_, log_beta_, &normal);
    const Eigen::Vector3d radial = z_ / level;
    const double normal_mobility = normal.dot(Eigen::LDLT<Eigen::Matrix3d>(Ks_).solve(normal));
    Eigen::Vector3d v = normal * (normal.dot(z_ - radial) / normal_mobility);
    if (!(normal_mobility > 0.0) || !(v.squaredNorm() > 0.0)) v = Ks_ * (z_ - radial);
    return at(v);
  }

  // Converged when |R| is below 1e-8 of the twist (the impulse then has about that relative error,
  // far below float Bullet) or 1e-12 of |K' z|, the size of the twists involved. The tables'
  // interpolation puts a floor under |R| near 1e-8 |v| in places (measured 6.5e-9 at pure spin on
  // a fingertip's metric): asking for less would only spend the backtracking below on noise.
  bool converged(const NewtonState& s) const {
    return s.R.norm() <= 1e-12 * size_of_twists_ || s.R.norm() <= 1e-8 * s.v.norm();
  }

  // The nearest point of the radial table's surface q(w) = w / level(w) in the metric, by
  // Gauss-Newton over the direction w (Levenberg damping, backtracking on the objective), from the
  // radial point z / level. That surface is convex to its interpolation and smooth where the point
  // table is not (for long patches, near where the centre of rotation leaves the patch, P(u) turns
  // faster than its grid resolves, and R(v) = 0 may have no solution close by): the fallback
  // when Newton on R does not converge. Returns the point; steps counts the iterations.
  Eigen::Vector3d nearest_radial_point(int& steps) const {
    constexpr int kMaxSteps = 60;
    Eigen::Vector3d w = z_.normalized();
    Eigen::Matrix3d J;
    Eigen::Vector3d q = radial_point(w, &J);
    double f = objective(q);
    double damping = 1e-6;
    for (steps = 0; steps < kMaxSteps; ++steps) {
      const Eigen::Vector3d gradient = J.transpose() * (Ks_ * (q - z_));
      const Eigen::Matrix3d gauss_newton = J.transpose() * Ks_ * J;
      const double scale = gauss_newton.trace() / 3.0;
      if (!(scale > 0.0)) break;
      bool improved = false;
      for (int tries = 0; tries < 20 && !improved; ++tries, damping *= 10.0) {
        const Eigen::Matrix3d damped = gauss_newton + damping * scale * Eigen::Matrix3d::Identity();
        const Eigen::Vector3d w_next = (w + damped.ldlt().solve(-gradient)).normalized();
        Eigen::Matrix3d J_next;
        const Eigen::Vector3d q_next = radial_point(w_next, &J_next);
        const double f_next = objective(q_next);
        if (f_next < f) {
          const bool stalled = f - f_next <= 1e-12 * f;
          w = w_next, q = q_next, J = J_next, f = f_next;
          improved = !stalled;
          if (stalled) return q;
          damping = std::max(damping * 0.01, 1e-9);
        }
      }
      if (!improved) break;
    }
    return q;
  }

  double objective(const Eigen::Vector3d& q) const { return (q - z_).dot(Ks_ * (q - z_)); }

  // Newton's method with backtracking; returns the steps taken.
  int solve(NewtonState& s) const {
    constexpr int kMaxSteps = 30;
    int steps = 0;
    while (steps < kMaxSteps && !converged(s)) {
      ++steps;
      const Eigen::Vector3d change = (Eigen::Matrix3d::Identity() + Ks_ * s.dP).partialPivLu().solve(-s.R);
      // Halve the step until |R| falls (at most 10 times: a Newton direction that does not reduce
      // |R| in a thousandth of its length is at the tables' noise). A solution has
      // v . (z - P) = (z - P)^T K' (z - P) > 0: a point with v pointing back towards z is the far
      // side of the surface, however small its |R|.
      bool improved = false;
      double fraction = 1.0;
      for (int halving = 0; halving < 10 && !improved; ++halving, fraction *= 0.5) {
        const Eigen::Vector3d v_next = s.v + fraction * change;
        if (!(v_next.squaredNorm() > 0.0)) continue;
        NewtonState next = at(v_next);
        if (next.R.norm() < s.R.norm() && next.v.dot(z_ - next.P) > 0.0) {
          s = next;
          improved = true;
        }
      }
      if (!improved) break;  // at the table's resolution: keep the best point found
    }
    return steps;
  }

 private:
  // The radial table's surface point along w, w / level(w), and its derivative in w (degree 0
  // in |w|: w is in its null space).
  Eigen::Vector3d radial_point(const Eigen::Vector3d& w, Eigen::Matrix3d* jacobian) const {
    Eigen::Vector3d gradient;
    const double g = surface_.level(w, log_beta_, &gradient);
    *jacobian = Eigen::Matrix3d::Identity() / g - w * gradient.transpose() / (g * g);
    return w / g;
  }

  const models::IntegratedLimitSurface& surface_;
  double log_beta_;
  const Eigen::Matrix3d& Ks_;
  const Eigen::Vector3d& z_;
  double size_of_twists_;
};

}  // namespace

SurfaceProjection project_onto_integrated_surface(const models::IntegratedLimitSurface& surface, double log_beta,
                                                  const Eigen::Matrix3d& K, const Eigen::Vector3d& t, double F,
                                                  double M, const Eigen::Vector3d& twist_guess) {
  SurfaceProjection result;
  if (!(F > 0.0) || !(M > 0.0)) {
    result.clamped = t.squaredNorm() > 0.0;
    return result;  // no friction available: p* = 0
  }
  const Eigen::Vector3d scale(F, F, M);
  const Eigen::Vector3d z = t.cwiseQuotient(scale);
  const double level = surface.level(z, log_beta);
  if (level <= 1.0) {
    result.impulse = t;  // inside: the patch sticks
    return result;
  }
  result.clamped = true;
  const Eigen::Matrix3d Ks = scale.asDiagonal() * K * scale.asDiagonal();  // K' = S K S
  const Projection projection(surface, log_beta, Ks, z);

  // A sliding patch's twist turns little between solver iterations: from its previous direction
  // Newton needs a step or two. Should that not converge (the load has moved far), the cold start.
  NewtonState s;
  bool solved = false;
  if (twist_guess.squaredNorm() > 0.0 && projection.start_from_direction(twist_guess, s)) {
    result.newton_steps = projection.solve(s);
    solved = projection.converged(s);
  }
  if (!solved) {
    s = projection.start_near_radial_point(level);
    result.newton_steps += projection.solve(s);
    solved = projection.converged(s);
  }
  // No KKT point close by: where the point table's surface lies a little outside the radial
  // table's (they differ by up to a few 1e-3 in level), a trial just outside the radial surface but
  // inside the point table's has none; nor has a trial far out where the point table does not
  // resolve a sharp bend of the surface. Newton then drifts. Then the better, in the projection's
  // own objective (q - z)^T K' (q - z), of its point and the nearest point of the radial surface,
  // whose twist K' (z - q) is normal to that surface there.
  if (!solved) {
    const Eigen::Vector3d radial = projection.nearest_radial_point(result.radial_steps);
    if (projection.objective(radial) < projection.objective(s.P)) {
      result.radial_fallback = true;
      result.impulse = radial.cwiseProduct(scale);
      result.twist = Ks * (z - radial);
      return result;
    }
  }
  result.impulse = s.P.cwiseProduct(scale);
  result.twist = s.v;
  return result;
}

}  // namespace softfinger::plugin
