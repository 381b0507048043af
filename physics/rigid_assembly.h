#pragma once
// One free rigid body in a world without gravity: the payload with its robots
// welded on, and the static obstacles it may touch (docs/obstacles.md).
// Bullet lives behind this header.
//
// Frames: W is the world, P the body's reference frame (the payload frame of
// the scenario), C the body's centre of mass. Bullet wants its body frame at
// C along the principal axes; that transform stays inside the .cpp, and every
// pose here is the pose of P.

#include <Eigen/Geometry>
#include <array>
#include <cmath>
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
// Bullet has no dynamic non-convex shape without GImpact, so a mesh (payload
// part or obstacle) collides as its convex hull.
struct CollisionHull {
  std::vector<Eigen::Vector3d> points;
};
using CollisionGeometry = std::variant<CollisionBox, CollisionSphere, CollisionCylinder, CollisionHull>;

struct CollisionPart {
  CollisionGeometry geometry;
  Eigen::Isometry3d X_PS;  // pose of the part in P
};

// Every shape's collision margin (m). Bullet keeps a box's or a cylinder's
// margin inside its faces (faces are exact, edges and corners rounded by it)
// and adds a hull's outside its points; a sphere's is its radius. So
// distances and contacts are exact to within this much (docs/obstacles.md).
inline constexpr double kCollisionMargin = 1e-3;

// A static obstacle: its shape and the pose of the shape's frame in the world.
struct Obstacle {
  CollisionGeometry geometry;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
};

// The effective coefficients of every body–obstacle contact. Bullet
// multiplies the two objects' own coefficients; the body carries these and
// the obstacles 1, so the products are these numbers.
struct ContactMaterial {
  double restitution = 0.0;
  double friction = 0.5;
};

// One contact point that acted during the last step (a normal or a
// friction impulse).
struct Contact {
  int obstacle = 0;                                     // index into the obstacles
  int part = 0;                                         // index into BodySpec::parts
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();    // on the body's surface
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();   // from the obstacle into the body
  double normal_impulse = 0.0;                          // N·s along normal_W over the step
  Eigen::Vector3d impulse_W = Eigen::Vector3d::Zero();  // on the body, normal and friction (N·s)
};

// The least distance between the body and the obstacles, and the pair.
struct Clearance {
  double distance = 0.0;  // m; negative: that far inside
  int obstacle = -1;      // -1 without obstacles
  int part = -1;          // index into BodySpec::parts
};

// The point of one obstacle's surface nearest to a query point.
struct NearestPoint {
  int obstacle = 0;
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();
  double distance = 0.0;  // from the query point
};

// A convex hull as triangles, wound counter-clockwise seen from outside.
struct HullMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};
// The convex hull of `points` (Bullet's btConvexHullComputer): what a mesh
// collides as, for drawing.
HullMesh convex_hull(const std::vector<Eigen::Vector3d>& points);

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

  // Element by element: Eigen's allFinite compares x − x with itself, a call
  // per matrix, and the step loop asks at every step.
  bool is_finite() const {
    const auto finite = [](const auto& m) {
      for (Eigen::Index k = 0; k < m.size(); ++k)
        if (!std::isfinite(m.data()[k])) return false;
      return true;
    };
    return finite(X_WP.matrix()) && finite(v_WC) && finite(w_W);
  }
  Eigen::Vector3d com_position(const BodySpec& spec) const { return X_WP * spec.p_PC_P; }
  // Velocity of the body-fixed point currently at p_W.
  Eigen::Vector3d point_velocity(const BodySpec& spec, const Eigen::Vector3d& p_W) const {
    return point_velocity(com_position(spec), p_W);
  }
  // The same, with C's position x_C = com_position(spec) found once for many points.
  Eigen::Vector3d point_velocity(const Eigen::Vector3d& x_C, const Eigen::Vector3d& p_W) const {
    // v + ω × r written out: Eigen's cross product went through the stack
    // as scalars and came back as a pair, a store-forwarding stall per robot
    // and step.
    const Eigen::Vector3d r = p_W - x_C;
    return {v_WC.x() + (w_W.y() * r.z() - w_W.z() * r.y()), v_WC.y() + (w_W.z() * r.x() - w_W.x() * r.z()),
            v_WC.z() + (w_W.x() * r.y() - w_W.y() * r.x())};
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

// How the body is stepped. kBodyAloneWhereClear integrates the body as
// Bullet's world step would, but leaves out what would change nothing:
// the world's islands and solver on every step that no contact point
// reaches, and its collision detection too without obstacles or while the
// body's box stays inside its broadphase leaf with no pair. The bits are
// kWorld's, which steps Bullet's world every time and is there to check
// that (tests/body_alone_test.cpp).
enum class Stepping { kBodyAloneWhereClear, kWorld };
// Which way a step went: the body alone (nothing near enough for Bullet's
// collision detection to find), Bullet's collision detection and then the
// body alone (obstacles near, no contact point at or below 0), or the
// whole world step with its solver.
enum class StepPath { kBodyAlone, kBodyAloneAfterCollisionDetection, kWorld };

class RigidAssembly {
 public:
  // @throws std::invalid_argument for a non-positive mass or an inertia that
  // is not symmetric positive definite.
  RigidAssembly(BodySpec spec, const BodyState& initial, std::vector<Obstacle> obstacles = {},
                const ContactMaterial& material = {}, Stepping stepping = Stepping::kBodyAloneWhereClear);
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
  StepPath step(double dt);

  // The contacts that pushed during the last step (read from Bullet's
  // contact manifolds after it), in manifold order.
  const std::vector<Contact>& contacts() const { return contacts_; }
  // The least distance, now, between any part of the body and any obstacle
  // (Bullet's closest points by GJK, penetration depth by EPA).
  Clearance clearance() const;
  // Every obstacle whose surface lies within `range` of p_W: its nearest
  // point, nearest first (ties by obstacle index).
  std::vector<NearestPoint> nearest_points(const Eigen::Vector3d& p_W, double range) const;
  std::size_t obstacle_count() const { return obstacles_.size(); }

 private:
  struct Bullet;
  BodySpec spec_;
  Eigen::Isometry3d X_PB_;  // Bullet's body frame B (C, principal axes) in P
  Eigen::Isometry3d X_BP_;  // and its inverse, used every step
  std::vector<Obstacle> obstacles_;
  std::unique_ptr<Bullet> bullet_;
  Stepping stepping_;
  std::vector<Contact> contacts_;
  double last_dt_ = 0.0;
};

}  // namespace cot::physics
