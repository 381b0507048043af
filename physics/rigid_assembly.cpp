#include "physics/rigid_assembly.h"

#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <string>

#ifndef BT_USE_DOUBLE_PRECISION
#error "cotransport needs Bullet built with BT_USE_DOUBLE_PRECISION (pkg-config bullet-float64)"
#endif

namespace cot::physics {

namespace {

// Bullet allocates with malloc and never checks it (a collision pool is
// written as soon as it is made): where memory runs out it writes through a
// null pointer, SIGSEGV. Allocating through operator new, running out is a
// std::bad_alloc as everywhere else (exit 3). Set before any Bullet object
// exists, so none is freed by a function other than its allocator's.
void* allocate_for_bullet(size_t bytes) { return ::operator new(bytes); }
void free_for_bullet(void* memory) { ::operator delete(memory); }
const bool kBulletAllocatesThroughNew = (btAlignedAllocSetCustom(allocate_for_bullet, free_for_bullet), true);

btVector3 to_bt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d from_bt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

btTransform to_bt(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), to_bt(X.translation()));
}

Eigen::Isometry3d from_bt(const btTransform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btMatrix3x3& R = X.getBasis();
  for (int r = 0; r < 3; ++r) out.linear().row(r) = from_bt(R.getRow(r)).transpose();
  out.translation() = from_bt(X.getOrigin());
  return out;
}

std::unique_ptr<btCollisionShape> make_shape(const CollisionGeometry& geometry) {
  struct Visitor {
    std::unique_ptr<btCollisionShape> operator()(const CollisionBox& b) const {
      return std::make_unique<btBoxShape>(to_bt(b.half_extents));
    }
    std::unique_ptr<btCollisionShape> operator()(const CollisionSphere& s) const {
      return std::make_unique<btSphereShape>(s.radius);
    }
    std::unique_ptr<btCollisionShape> operator()(const CollisionCylinder& c) const {
      const btVector3 half = c.axis == 0   ? btVector3(c.half_length, c.radius, c.radius)
                             : c.axis == 1 ? btVector3(c.radius, c.half_length, c.radius)
                                           : btVector3(c.radius, c.radius, c.half_length);
      if (c.axis == 0) return std::make_unique<btCylinderShapeX>(half);
      if (c.axis == 1) return std::make_unique<btCylinderShape>(half);
      return std::make_unique<btCylinderShapeZ>(half);
    }
    std::unique_ptr<btCollisionShape> operator()(const CollisionHull& h) const {
      auto hull = std::make_unique<btConvexHullShape>();
      for (const auto& p : h.points) hull->addPoint(to_bt(p), false);
      hull->recalcLocalAabb();
      return hull;
    }
  };
  return std::visit(Visitor{}, geometry);
}

// Principal frame B of the body in P: origin at C, axes the eigenvectors of
// the inertia, right-handed.
Eigen::Isometry3d principal_frame(const BodySpec& spec, Eigen::Vector3d* principal_moments) {
  const Eigen::Matrix3d I = spec.I_C_P;
  if (!I.isApprox(I.transpose(), 1e-12 * I.norm()))
    throw std::invalid_argument("physics: inertia tensor is not symmetric");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (I + I.transpose()));
  if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() <= 0.0)
    throw std::invalid_argument("physics: inertia tensor is not positive definite");
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0.0) R.col(2) = -R.col(2);
  *principal_moments = eig.eigenvalues();
  Eigen::Isometry3d X_PB = Eigen::Isometry3d::Identity();
  X_PB.linear() = R;
  X_PB.translation() = spec.p_PC_P;
  return X_PB;
}

}  // namespace

// Member order is destruction order in reverse: the world goes first, then
// the body and the shapes it points to, then the world's helpers.
struct RigidAssembly::Bullet {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  std::vector<std::unique_ptr<btCollisionShape>> children;
  std::unique_ptr<btCompoundShape> compound;
  std::unique_ptr<btRigidBody> body;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};

  ~Bullet() {
    if (body) world.removeRigidBody(body.get());
  }
};

BodyAccelerations accelerations(const BodySpec& spec, const BodyState& state,
                                const std::vector<Eigen::Vector3d>& forces_W,
                                const std::vector<Eigen::Vector3d>& points_W,
                                const std::vector<Eigen::Vector3d>& torques_W) {
  const Eigen::Vector3d x_C = state.com_position(spec);
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < forces_W.size(); ++k) {
    force += forces_W[k];
    torque += (points_W[k] - x_C).cross(forces_W[k]);
  }
  for (const auto& tau : torques_W) torque += tau;
  const Eigen::Matrix3d R = state.X_WP.linear();
  const Eigen::Matrix3d I_W = R * spec.I_C_P * R.transpose();
  BodyAccelerations out;
  out.a_WC = force / spec.mass;
  out.alpha_W = I_W.ldlt().solve(torque - state.w_W.cross(I_W * state.w_W));
  return out;
}

RigidAssembly::RigidAssembly(BodySpec spec, const BodyState& initial)
    : spec_(std::move(spec)), bullet_(std::make_unique<Bullet>()) {
  if (!(spec_.mass > 0.0)) throw std::invalid_argument("physics: mass must be > 0, got " + std::to_string(spec_.mass));
  Eigen::Vector3d moments;
  X_PB_ = principal_frame(spec_, &moments);
  X_BP_ = X_PB_.inverse();

  auto& b = *bullet_;
  b.world.setGravity(btVector3(0, 0, 0));
  b.compound = std::make_unique<btCompoundShape>();
  for (const auto& part : spec_.parts) {
    b.children.push_back(make_shape(part.geometry));
    b.compound->addChildShape(to_bt(X_BP_ * part.X_PS), b.children.back().get());
  }

  btRigidBody::btRigidBodyConstructionInfo info(spec_.mass, nullptr, b.compound.get(), to_bt(moments));
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  info.m_startWorldTransform = to_bt(initial.X_WP * X_PB_);
  b.body = std::make_unique<btRigidBody>(info);
  // Implicit gyroscopic term: the paper's ω×Jω, stable at large time steps.
  b.body->setFlags(BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
  // A payload that settles slowly must never be frozen by Bullet's sleeping.
  b.body->forceActivationState(DISABLE_DEACTIVATION);
  b.body->setLinearVelocity(to_bt(initial.v_WC));
  b.body->setAngularVelocity(to_bt(initial.w_W));
  b.world.addRigidBody(b.body.get());
}

RigidAssembly::~RigidAssembly() = default;

BodyState RigidAssembly::state() const {
  const btRigidBody& body = *bullet_->body;
  BodyState s;
  s.X_WP = from_bt(body.getCenterOfMassTransform()) * X_BP_;
  s.v_WC = from_bt(body.getLinearVelocity());
  s.w_W = from_bt(body.getAngularVelocity());
  return s;
}

void RigidAssembly::apply_force(const Eigen::Vector3d& f_W, const Eigen::Vector3d& p_W) {
  btRigidBody& body = *bullet_->body;
  body.applyForce(to_bt(f_W), to_bt(p_W) - body.getCenterOfMassPosition());
}

void RigidAssembly::apply_torque(const Eigen::Vector3d& tau_W) { bullet_->body->applyTorque(to_bt(tau_W)); }

void RigidAssembly::step(double dt) {
  // maxSubSteps = 0: exactly one internal step of dt, no interpolation.
  bullet_->world.stepSimulation(dt, 0, dt);
}

}  // namespace cot::physics
