#include "app/simulation/safety_stage.h"

#include <Eigen/Dense>
#include <functional>
#include <limits>

namespace cot {

namespace {

// Constraints met within this share of their force scale count as met: the
// active set's own solve leaves rounding of that size.
constexpr double kSlack = 1e-12;

bool meets_all(const Vec3& u, const std::vector<BarrierConstraint>& constraints, double scale) {
  for (const auto& c : constraints)
    if (c.normal.dot(u) < c.bound - kSlack * scale) return false;
  return true;
}

}  // namespace

BarrierConstraint barrier_constraint(const SafetySpec& safety, const Vec3& x, const Vec3& v, const Vec3& point) {
  const Vec3 r = x - point;
  const double d = r.norm();
  const Vec3 n = r / d;
  const double h = d - safety.clearance;
  const double h_dot = n.dot(v);
  const double lambda = safety.rate;
  // ḧ = n·u/m + vᵀ·∇²d·v. The point is sensed afresh at every update, so d
  // is the distance to a convex obstacle, whose Hessian is positive
  // semidefinite (0 along a flat face): leaving that term out is the safe side.
  return {n, -safety.mass * (2.0 * lambda * h_dot + lambda * lambda * h)};
}

Vec3 nearest_allowed_force(const Vec3& u_nominal, const std::vector<BarrierConstraint>& constraints) {
  double scale = u_nominal.norm();
  for (const auto& c : constraints) scale = std::max(scale, std::abs(c.bound));
  if (meets_all(u_nominal, constraints, scale)) return u_nominal;
  // KKT: u = u0 + Σ_A μ_j n_j with μ ≥ 0 and the active constraints tight.
  // The problem is strictly convex, so the first active set (smallest first)
  // whose point has μ ≥ 0 and meets every constraint is the optimum.
  const int m = static_cast<int>(constraints.size());
  Vec3 best = u_nominal;
  bool found = false;
  for (int size = 1; size <= 3 && !found; ++size) {
    std::vector<int> active(static_cast<std::size_t>(size));
    // Every subset of `size` constraints, in lexicographic order.
    std::function<void(int, int)> choose = [&](int from, int slot) {
      if (found) return;
      if (slot == size) {
        Eigen::MatrixXd N(3, size);
        Eigen::VectorXd rhs(size);
        for (int k = 0; k < size; ++k) {
          N.col(k) = constraints[static_cast<std::size_t>(active[k])].normal;
          rhs(k) = constraints[static_cast<std::size_t>(active[k])].bound - N.col(k).dot(u_nominal);
        }
        const Eigen::MatrixXd gram = N.transpose() * N;
        Eigen::FullPivLU<Eigen::MatrixXd> lu(gram);
        if (lu.rank() < size) return;  // dependent normals: a smaller set covers it
        const Eigen::VectorXd mu = lu.solve(rhs);
        if ((mu.array() < 0.0).any()) return;
        const Vec3 u = u_nominal + N * mu;
        if (!meets_all(u, constraints, scale)) return;
        best = u;
        found = true;
        return;
      }
      for (int j = from; j < m; ++j) {
        active[static_cast<std::size_t>(slot)] = j;
        choose(j + 1, slot + 1);
      }
    };
    choose(0, 0);
  }
  if (found) return best;
  // No force meets them all: meet the most violated one alone.
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& c : constraints) {
    const double violation = c.bound - c.normal.dot(u_nominal);
    if (violation > worst) {
      worst = violation;
      best = u_nominal + violation * c.normal;
    }
  }
  return best;
}

Vec3 safe_force(const SafetySpec& safety, const Vec3& u, const Vec3& x, const Vec3& v, const std::vector<Vec3>& points) {
  std::vector<BarrierConstraint> constraints;
  for (const auto& p : points)
    // A point at the robot's centre gives no direction to keep away from.
    if ((x - p).norm() > 0.0) constraints.push_back(barrier_constraint(safety, x, v, p));
  return nearest_allowed_force(u, constraints);
}

}  // namespace cot
