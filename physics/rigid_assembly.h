#pragma once
// One free rigid body in a world without gravity: the payload with its robots
// welded on. Bullet lives behind this header.
//
// Frames: W is the world, P the body's reference frame (the payload frame of
// the scenario), C the body's centre of mass. Bullet wants its body frame at
// C along the principal axes; that transform stays inside the .cpp, and every
// pose here is the pose of P.

#include <Eigen/Geometry>
#include <memory>
#include <variant>
#include <vector>

namespace cot::physics {

struct CollisionBox {
  Eigen::Vector3d half_extents;
};
struct CollisionSphere {
  double radius;
};
struct CollisionCylinder {
  double radius;
  double half_length;
  int axis;  // 0 = x, 1 = y, 2 = z
};
// Bullet has no dynamic non-convex shape without GImpact; with a single body
// there are no contacts, so a mesh is represented by its convex hull.
struct CollisionHull {
  std::vector<Eigen::Vector3d> points;
};
using CollisionGeometry = std::variant<CollisionBox, CollisionSphere, CollisionCylinder, CollisionHull>;

struct CollisionPart {
  CollisionGeometry geometry;
  Eigen::Isometry3d X_PS;  // pose of the part in P
};

// Mass properties are given, never estimated: Bullet's compound inertia is an
// AABB approximation.
struct BodySpec {
  double mass = 0.0;
  Eigen::Vector3d p_PC_P = Eigen::Vector3d::Zero();     // centre of mass in P
  Eigen::Matrix3d I_C_P = Eigen::Matrix3d::Identity();  // inertia about C, P axes
  std::vector<CollisionPart> parts;
};

struct BodyState {
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_WC = Eigen::Vector3d::Zero();  // velocity of C, world frame
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();   // angular velocity, world frame

  bool is_finite() const { return X_WP.matrix().allFinite() && v_WC.allFinite() && w_W.allFinite(); }
  Eigen::Vector3d com_position(const BodySpec& spec) const { return X_WP * spec.p_PC_P; }
  // Velocity of the body-fixed point currently at p_W.
  Eigen::Vector3d point_velocity(const BodySpec& spec, const Eigen::Vector3d& p_W) const {
    return v_WC + w_W.cross(p_W - com_position(spec));
  }
};

// The body's accelerations under forces f_k applied at world points p_k and
// pure torques τ_j (robots with `actuation: "wrench"`), from the
// Newton–Euler equations with the gyroscopic term:
//   m·a_C = Σ f_k,   I_W·α + ω × I_W·ω = Σ (p_k − x_C) × f_k + Σ τ_j,   I_W = R·I_C_P·Rᵀ.
// These are the continuous-time accelerations at `state`; Bullet's step
// integrates the same equations (its gyroscopic term implicitly).
struct BodyAccelerations {
  Eigen::Vector3d a_WC = Eigen::Vector3d::Zero();     // of C, world frame
  Eigen::Vector3d alpha_W = Eigen::Vector3d::Zero();  // angular, world frame
};
BodyAccelerations accelerations(const BodySpec& spec, const BodyState& state,
                                const std::vector<Eigen::Vector3d>& forces_W,
                                const std::vector<Eigen::Vector3d>& points_W,
                                const std::vector<Eigen::Vector3d>& torques_W = {});

class RigidAssembly {
 public:
  // @throws std::invalid_argument for a non-positive mass or an inertia that
  // is not symmetric positive definite.
  RigidAssembly(BodySpec spec, const BodyState& initial);
  ~RigidAssembly();
  RigidAssembly(const RigidAssembly&) = delete;
  RigidAssembly& operator=(const RigidAssembly&) = delete;

  const BodySpec& spec() const { return spec_; }
  BodyState state() const;

  // Accumulates a force applied at the world point p_W for the next step only.
  void apply_force(const Eigen::Vector3d& f_W, const Eigen::Vector3d& p_W);
  // Accumulates a pure torque (world frame) for the next step only.
  void apply_torque(const Eigen::Vector3d& tau_W);
  // Advances by exactly dt (no substeps) and clears the applied forces.
  void step(double dt);

 private:
  struct Bullet;
  BodySpec spec_;
  Eigen::Isometry3d X_PB_;  // Bullet's body frame B (C, principal axes) in P
  Eigen::Isometry3d X_BP_;  // and its inverse, used every step
  std::unique_ptr<Bullet> bullet_;
};

}  // namespace cot::physics
