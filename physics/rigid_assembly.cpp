#include "physics/rigid_assembly.h"

#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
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
  auto shape = std::visit(Visitor{}, geometry);
  // A sphere's margin is its radius, which keeps it exact.
  if (!std::holds_alternative<CollisionSphere>(geometry)) shape->setMargin(kCollisionMargin);
  return shape;
}

// A sphere about `centre` (shape frame) holding the shape with its margin.
struct BoundingSphere {
  btVector3 centre;
  double radius;
};

BoundingSphere bounding_sphere(const CollisionGeometry& geometry) {
  struct Visitor {
    BoundingSphere operator()(const CollisionBox& b) const { return {btVector3(0, 0, 0), b.half_extents.norm()}; }
    BoundingSphere operator()(const CollisionSphere& s) const { return {btVector3(0, 0, 0), s.radius}; }
    BoundingSphere operator()(const CollisionCylinder& c) const {
      return {btVector3(0, 0, 0), std::hypot(c.radius, c.half_length)};
    }
    BoundingSphere operator()(const CollisionHull& h) const {
      Eigen::Vector3d lo = h.points.front(), hi = lo;
      for (const auto& p : h.points) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      const Eigen::Vector3d centre = 0.5 * (lo + hi);
      double radius = 0.0;
      for (const auto& p : h.points) radius = std::max(radius, (p - centre).norm());
      return {to_bt(centre), radius};
    }
  };
  BoundingSphere sphere = std::visit(Visitor{}, geometry);
  if (!std::holds_alternative<CollisionSphere>(geometry)) sphere.radius += kCollisionMargin;
  return sphere;
}

// The distance from p to a box [lo, hi] (0 inside).
double distance_to_box(const btVector3& p, const btVector3& lo, const btVector3& hi) {
  const btVector3 gap(std::max({0.0, lo.x() - p.x(), p.x() - hi.x()}), std::max({0.0, lo.y() - p.y(), p.y() - hi.y()}),
                      std::max({0.0, lo.z() - p.z(), p.z() - hi.z()}));
  return gap.length();
}

// The signed distance between two convex shapes (with their margins): GJK
// apart, EPA's penetration depth inside. `point_on_b` gets the point of b's
// surface nearest to a. `axis`, where given, starts GJK from the separating
// direction it found for the same pair last time and keeps the new one: a
// pair that moved little converges in a step or two (a hull of hundreds of
// points pays for each step).
double closest_distance(const btCollisionShape& a, const btTransform& X_Wa, const btCollisionShape& b,
                        const btTransform& X_Wb, btVector3* point_on_b, btVector3* axis = nullptr) {
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
  btGjkPairDetector gjk(static_cast<const btConvexShape*>(&a), static_cast<const btConvexShape*>(&b), &simplex, &epa);
  if (axis && !axis->fuzzyZero()) gjk.setCachedSeparatingAxis(*axis);
  btDiscreteCollisionDetectorInterface::ClosestPointInput input;
  input.m_transformA = X_Wa;
  input.m_transformB = X_Wb;
  btPointCollector out;
  gjk.getClosestPoints(input, out, nullptr);
  if (axis) *axis = gjk.getCachedSeparatingAxis();
  // GJK finds no separating direction only for shapes that overlap and EPA
  // could not measure: touching, as far as the record goes.
  if (!out.m_hasResult) {
    if (point_on_b) *point_on_b = X_Wa.getOrigin();
    return 0.0;
  }
  if (point_on_b) *point_on_b = out.m_pointInWorld;
  return out.m_distance;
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

// Bullet's default pools hold 4096 contact manifolds and 4096 collision
// algorithms, built up front: about 15 ms and 13 MB of first-touched memory
// per world, a sixth of a whole 200 s run, for one body that has a
// manifold only per obstacle it nears. Past the pools Bullet allocates
// each one from the heap (btCollisionDispatcher), so a smaller pool only
// moves where a rare extra manifold lives.
btDefaultCollisionConstructionInfo small_pools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 64;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 64;
  return info;
}

// What a world step does to a body that no contact point reaches, from the
// solver on (Bullet 3.24): btSequentialImpulseConstraintSolver gives it
// the external impulses of initSolverBody (F·m⁻¹·dt, τ·I_W⁻¹·dt, in those
// operand orders) and convertBodies' implicit gyroscopic impulse, computed
// from the velocities before the step; with no constraint the solver's
// velocity change stays zero, and writeBackBodies sets (v + 0) + impulse,
// the + 0 kept because it turns a −0 into +0 as the solver's does; the
// transform it writes back is the body's own. integrateTransforms then
// moves the body by the new velocities. Nothing else in a world step
// touches this body: its damping is zero (a factor pow(1, dt) = 1), it
// never sleeps, it has no motion state and no CCD threshold.
void integrate_alone(btRigidBody& body, btScalar dt) {
  const btVector3 force_impulse = body.getTotalForce() * body.getInvMass() * dt;
  btVector3 torque_impulse = body.getTotalTorque() * body.getInvInertiaTensorWorld() * dt;
  torque_impulse += body.computeGyroscopicImpulseImplicit_Body(dt);
  const btVector3 no_change(0, 0, 0);
  body.setLinearVelocity(body.getLinearVelocity() + no_change + force_impulse);
  body.setAngularVelocity(body.getAngularVelocity() + no_change + torque_impulse);
  btTransform next;
  body.predictIntegratedTransform(dt, next);
  body.proceedToTransform(next);
}

// Whether the solver would act this step: a contact point within its
// manifold's processing threshold (0 here: touching or overlapping).
bool contact_reaches_solver(btDispatcher& dispatcher) {
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    for (int c = 0; c < manifold->getNumContacts(); ++c)
      if (manifold->getContactPoint(c).getDistance() <= manifold->getContactProcessingThreshold()) return true;
  }
  return false;
}

// Bullet's world of one body and static obstacles, stepped as
// stepSimulation(dt, 0, dt) steps it but through the calls that act here
// (Bullet 3.24's btDiscreteDynamicsWorld and btCollisionWorld), and with
// the solver's part done by integrate_alone on every step where no contact
// point reaches the solver. Up to the solver each step is Bullet's own: the
// body's interpolation transform, its box in the broadphase, the pairs and
// the manifolds evolve exactly as in a plain world, so a step that does
// touch sees the same contacts in the same order. What is left out does
// nothing for this world: kinematic bodies' state and motion states (there
// are none), predictive contacts (no CCD threshold), the static obstacles'
// boxes (they sleep, and setForceUpdateAllAabbs is off), dispatching an
// empty pair cache, and islands, solver set-up and activation for a body
// that sleeps never and touches nothing. What each of those calls costs
// besides (profiling zones, loops over every object) was most of a step.
class World final : public btDiscreteDynamicsWorld {
 public:
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;

  StepPath step(btRigidBody& body, btScalar dt) {
    body.applyGravity();
    // predictUnconstraintMotion, for a body without damping.
    body.predictIntegratedTransform(dt, body.getInterpolationWorldTransform());
    btDispatcherInfo& dispatch_info = getDispatchInfo();
    dispatch_info.m_timeStep = dt;
    dispatch_info.m_stepCount = 0;
    dispatch_info.m_debugDraw = getDebugDrawer();
    // performDiscreteCollisionDetection.
    updateSingleAabb(&body);
    getBroadphase()->calculateOverlappingPairs(getDispatcher());
    btOverlappingPairCache* pairs = getPairCache();
    if (pairs->getNumOverlappingPairs() > 0)
      getDispatcher()->dispatchAllCollisionPairs(pairs, dispatch_info, getDispatcher());
    StepPath path = StepPath::kBodyAloneAfterCollisionDetection;
    if (contact_reaches_solver(*getDispatcher())) {
      calculateSimulationIslands();
      getSolverInfo().m_timeStep = dt;
      solveConstraints(getSolverInfo());
      integrateTransforms(dt);
      updateActions(dt);
      updateActivationState(dt);
      path = StepPath::kWorld;
    } else {
      integrate_alone(body, dt);
    }
    body.clearForces();
    return path;
  }
};

}  // namespace

// Member order is destruction order in reverse: the world goes first, then
// the body and the shapes it points to, then the world's helpers.
struct RigidAssembly::Bullet {
  btDefaultCollisionConfiguration configuration{small_pools()};
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  std::vector<std::unique_ptr<btCollisionShape>> children;
  std::unique_ptr<btCompoundShape> compound;
  std::unique_ptr<btRigidBody> body;
  std::vector<std::unique_ptr<btCollisionShape>> obstacle_shapes;
  std::vector<std::unique_ptr<btRigidBody>> obstacle_bodies;
  std::vector<btVector3> obstacle_min, obstacle_max;  // world AABBs, with margins
  std::vector<BoundingSphere> part_spheres;           // each part's, in the part's frame
  std::vector<BoundingSphere> obstacle_spheres;       // each obstacle's, world
  // The obstacles' boxes in a tree of their own (the world's broadphase
  // holds the body too and grows boxes as it pleases): range sensing asks
  // it which boxes a query's cube meets, so far obstacles cost nothing.
  btDbvt obstacle_tree;
  // What the clearance last knew of each (part, obstacle) pair: its
  // distance, or a lower bound of it, at the part's pose then.
  struct PairMemo {
    bool measured = false;
    double distance = 0.0;                                // or less
    btVector3 centre{0, 0, 0};                            // the part's bounding sphere's centre then, world
    btQuaternion rotation = btQuaternion::getIdentity();  // the part's attitude then
    btVector3 axis{0, 0, 0};                              // GJK's separating direction then
  };
  std::vector<PairMemo> clearance_memo;                    // part-major
  int last_nearest_part = -1, last_nearest_obstacle = -1;  // what the last clearance() found
  btSphereShape query_point{0.0};
  // How far a point of the body's box can move when the body turns by an
  // angle θ: θ·reach (the box's centre's and half-diagonal's distances
  // from C, with the compound's margin).
  double reach = 0.0;
  World world{&dispatcher, &broadphase, &solver, &configuration};

  bool collision_detection_idle(double dt) const;

  ~Bullet() {
    for (auto& o : obstacle_bodies) world.removeRigidBody(o.get());
    if (body) world.removeRigidBody(body.get());
  }
};

// Whether Bullet's collision detection would change nothing this step, so
// that the step may leave it out. It holds where the pair cache is empty
// (so there are no manifolds either), the obstacles have settled in the
// broadphase's static tree (m_fixedleft = 0) with the body alone in the
// dynamic one, and the body's box as updateSingleAabb would make it (its
// boxes at its pose and at the pose predicted from its velocities, grown
// by the contact breaking threshold) lies inside the body's broadphase
// leaf, a box Bullet grows by a margin whenever it sets it. Here a box that
// holds that box is tested: the predicted pose is the present one moved by
// v·dt and turned by at most |ω|·dt. Then btDbvtBroadphase::setAabb leaves
// the leaf as it is and looks for no pair, and the rest of its step
// (btDbvtBroadphase::collide) touches only the stage lists and counters of
// a tree with one leaf, and the proxy's stored box, which it reads only
// times its velocity prediction (0); the interpolation transform it would
// predict is overwritten by integrateTransforms. So the pairs found later,
// and their order, are the plain world's.
bool RigidAssembly::Bullet::collision_detection_idle(double dt) const {
  if (broadphase.m_paircache->getNumOverlappingPairs() != 0 || broadphase.m_fixedleft != 0 ||
      broadphase.m_sets[0].m_leaves != 1)
    return false;
  btVector3 lo, hi;
  compound->getAabb(body->getWorldTransform(), lo, hi);
  const btVector3 shift = body->getLinearVelocity() * dt;
  // Rounding: Bullet's box is computed in a few operations; a nanometre
  // and a relative 1e-12 cover them many times over.
  btVector3 far = lo.absolute();
  far.setMax(hi.absolute());
  const double slack = gContactBreakingThreshold + body->getAngularVelocity().length() * dt * reach + 1e-9 +
                       1e-12 * std::max({far.x(), far.y(), far.z()});
  const btDbvtVolume& leaf = static_cast<const btDbvtProxy*>(body->getBroadphaseHandle())->leaf->volume;
  for (int a = 0; a < 3; ++a)
    if (std::min(lo[a], lo[a] + shift[a]) - slack < leaf.Mins()[a] ||
        std::max(hi[a], hi[a] + shift[a]) + slack > leaf.Maxs()[a])
      return false;
  return true;
}

HullMesh convex_hull(const std::vector<Eigen::Vector3d>& points) {
  btConvexHullComputer hull;
  hull.compute(points.front().data(), sizeof(Eigen::Vector3d), static_cast<int>(points.size()), 0.0, 0.0);
  HullMesh out;
  for (int v = 0; v < hull.vertices.size(); ++v) out.vertices.push_back(from_bt(hull.vertices[v]));
  // Each face is a loop of edges, counter-clockwise from outside: a fan.
  for (int f = 0; f < hull.faces.size(); ++f) {
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    const int apex = first->getSourceVertex();
    for (const btConvexHullComputer::Edge* e = first->getNextEdgeOfFace(); e->getTargetVertex() != apex;
         e = e->getNextEdgeOfFace())
      out.triangles.push_back({apex, e->getSourceVertex(), e->getTargetVertex()});
  }
  return out;
}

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

RigidAssembly::RigidAssembly(BodySpec spec, const BodyState& initial, std::vector<Obstacle> obstacles,
                             const ContactMaterial& material, Stepping stepping)
    : spec_(std::move(spec)),
      obstacles_(std::move(obstacles)),
      bullet_(std::make_unique<Bullet>()),
      stepping_(stepping) {
  if (!(spec_.mass > 0.0)) throw std::invalid_argument("physics: mass must be > 0, got " + std::to_string(spec_.mass));
  Eigen::Vector3d moments;
  X_PB_ = principal_frame(spec_, &moments);
  X_BP_ = X_PB_.inverse();

  auto& b = *bullet_;
  b.world.setGravity(btVector3(0, 0, 0));
  b.compound = std::make_unique<btCompoundShape>();
  for (const auto& part : spec_.parts) {
    b.children.push_back(make_shape(part.geometry));
    b.part_spheres.push_back(bounding_sphere(part.geometry));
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
  b.body->setUserIndex(-1);
  b.world.addRigidBody(b.body.get());
  if (obstacles_.empty()) return;
  btVector3 local_lo, local_hi;
  b.compound->getAabb(btTransform::getIdentity(), local_lo, local_hi);
  b.reach = (0.5 * (local_lo + local_hi)).length() + (0.5 * (local_hi - local_lo)).length();

  // Bullet multiplies the two objects' coefficients; obstacles carry 1.
  b.body->setRestitution(material.restitution);
  b.body->setFriction(material.friction);
  // Only touching or overlapping points reach the solver: Bullet's
  // speculative contacts (points still apart) would bounce the body before
  // it touches and at less than e·v. The cost is a penetration of up to one
  // step's approach, which the split impulse removes without adding speed.
  b.body->setContactProcessingThreshold(0.0);
  btContactSolverInfo& solver_info = b.world.getSolverInfo();
  solver_info.m_restitutionVelocityThreshold = 0.0;  // e at every speed, as the scenario says
  // Every penetration is undone by the split impulse (position only): by
  // default Bullet corrects shallow ones through the velocity, which adds
  // speed that the contact's restitution never asked for.
  solver_info.m_splitImpulsePenetrationThreshold = 0.0;
  solver_info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;  // Coulomb's cone, not one direction
  // Static obstacles never move: by default Bullet still recomputes every
  // object's bounding box each step, and resetting a static one moves it
  // into the broadphase's dynamic tree; that was most of what ten obstacles
  // cost per step. Bullet keeps statics asleep, so only the body is updated.
  b.world.setForceUpdateAllAabbs(false);
  for (std::size_t k = 0; k < obstacles_.size(); ++k) {
    b.obstacle_shapes.push_back(make_shape(obstacles_[k].geometry));
    btRigidBody::btRigidBodyConstructionInfo obstacle_info(0.0, nullptr, b.obstacle_shapes.back().get());
    obstacle_info.m_startWorldTransform = to_bt(obstacles_[k].X_WS);
    obstacle_info.m_restitution = 1.0;
    obstacle_info.m_friction = 1.0;
    auto obstacle = std::make_unique<btRigidBody>(obstacle_info);
    obstacle->setUserIndex(static_cast<int>(k));
    obstacle->setContactProcessingThreshold(0.0);
    btVector3 lo, hi;
    b.obstacle_shapes.back()->getAabb(obstacle_info.m_startWorldTransform, lo, hi);
    b.obstacle_min.push_back(lo);
    b.obstacle_max.push_back(hi);
    b.obstacle_tree.insert(btDbvtVolume::FromMM(lo, hi), reinterpret_cast<void*>(static_cast<std::intptr_t>(k)));
    BoundingSphere sphere = bounding_sphere(obstacles_[k].geometry);
    sphere.centre = obstacle_info.m_startWorldTransform * sphere.centre;
    b.obstacle_spheres.push_back(sphere);
    b.world.addRigidBody(obstacle.get());
    b.obstacle_bodies.push_back(std::move(obstacle));
  }
  b.obstacle_tree.optimizeTopDown();
  b.clearance_memo.assign(spec_.parts.size() * obstacles_.size(), {});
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

StepPath RigidAssembly::step(double dt) {
  contacts_.clear();
  btRigidBody& body = *bullet_->body;
  if (stepping_ == Stepping::kBodyAloneWhereClear && (obstacles_.empty() || bullet_->collision_detection_idle(dt))) {
    // What stepSimulation(dt, 0, dt) does around its internal step, for
    // this body: the (zero) gravity force added, then the forces cleared.
    // The collision detection between them is left out: there is nothing
    // to collide with, or nothing it would change (collision_detection_idle).
    body.applyGravity();
    integrate_alone(body, dt);
    body.clearForces();
    return StepPath::kBodyAlone;
  }
  if (stepping_ == Stepping::kWorld) {
    // maxSubSteps = 0: exactly one internal step of dt, no interpolation.
    bullet_->world.stepSimulation(dt, 0, dt);
    if (obstacles_.empty()) return StepPath::kWorld;
  } else if (bullet_->world.step(body, dt) != StepPath::kWorld) {
    return StepPath::kBodyAloneAfterCollisionDetection;  // no contact point: none to report
  }
  const btDispatcher& dispatcher = bullet_->dispatcher;
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = const_cast<btDispatcher&>(dispatcher).getManifoldByIndexInternal(m);
    const bool body_first = manifold->getBody0() == bullet_->body.get();
    const btCollisionObject* other = body_first ? manifold->getBody1() : manifold->getBody0();
    // Bullet's normal points from the second object to the first, and the
    // first is pushed along it.
    const double sign = body_first ? 1.0 : -1.0;
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      const btManifoldPoint& p = manifold->getContactPoint(c);
      // Points still apart were not solved this step (processing threshold
      // 0) and keep the impulse of the last step that solved them. A solved
      // point may end with no normal impulse but some friction (the solver's
      // earlier passes): it still acted.
      if (p.getDistance() > manifold->getContactProcessingThreshold()) continue;
      if (p.m_appliedImpulse == 0.0 && p.m_appliedImpulseLateral1 == 0.0 && p.m_appliedImpulseLateral2 == 0.0) continue;
      Contact contact;
      contact.obstacle = other->getUserIndex();
      contact.part = body_first ? p.m_index0 : p.m_index1;
      contact.point_W = from_bt(body_first ? p.getPositionWorldOnA() : p.getPositionWorldOnB());
      contact.normal_W = sign * from_bt(p.m_normalWorldOnB);
      contact.normal_impulse = p.getAppliedImpulse();
      contact.impulse_W = sign * from_bt(p.m_normalWorldOnB * p.m_appliedImpulse +
                                         p.m_lateralFrictionDir1 * p.m_appliedImpulseLateral1 +
                                         p.m_lateralFrictionDir2 * p.m_appliedImpulseLateral2);
      contacts_.push_back(contact);
    }
  }
  return StepPath::kWorld;
}

Clearance RigidAssembly::clearance() const {
  Clearance out;
  auto& b = *bullet_;  // the bodies as they are; only the memo changes
  if (obstacles_.empty()) return out;
  const btTransform X_WB = b.body->getCenterOfMassTransform();
  const std::size_t parts = static_cast<std::size_t>(b.compound->getNumChildShapes());
  std::vector<btTransform> X_Wparts(parts);
  std::vector<btVector3> centres(parts);
  std::vector<btQuaternion> rotations(parts);
  for (std::size_t part = 0; part < parts; ++part) {
    X_Wparts[part] = X_WB * b.compound->getChildTransform(static_cast<int>(part));
    centres[part] = X_Wparts[part] * b.part_spheres[part].centre;
    rotations[part] = X_Wparts[part].getRotation();
  }
  const auto measure = [&](std::size_t part, std::size_t k) {
    Bullet::PairMemo& memo = b.clearance_memo[part * obstacles_.size() + k];
    const double d =
        closest_distance(*b.compound->getChildShape(static_cast<int>(part)), X_Wparts[part], *b.obstacle_shapes[k],
                         b.obstacle_bodies[k]->getWorldTransform(), nullptr, &memo.axis);
    memo.measured = true;
    memo.distance = d;
    memo.centre = centres[part];
    memo.rotation = rotations[part];
    if (out.obstacle < 0 || d < out.distance) out = {d, static_cast<int>(k), static_cast<int>(part)};
  };
  // The last nearest pair first: it is most likely nearest again, and its
  // distance rules out every pair whose lower bound is beyond it.
  const bool have_last = b.last_nearest_part >= 0;
  if (have_last)
    measure(static_cast<std::size_t>(b.last_nearest_part), static_cast<std::size_t>(b.last_nearest_obstacle));

  // A lower bound of a pair's distance: the largest of the pair's last
  // measured distance less how far any point of the part has moved since
  // (its bounding sphere's centre's shift plus the sphere's radius times the
  // angle turned), and the distances of their bounding boxes, of their
  // bounding spheres and of the part's sphere to the obstacle's box; none is
  // ever more than the shapes' distance. Only pairs whose bound is within
  // the least distance found are measured, nearest bound first, until a
  // bound is beyond it. Most frames need one or two GJK runs whatever the
  // number of obstacles: without the last distance a payload far from all
  // of them (a hull of hundreds of points) was measured against each, every
  // frame.
  struct Pair {
    double bound;
    std::size_t part;
    std::size_t obstacle;
  };
  std::vector<Pair> candidates;
  for (std::size_t part = 0; part < parts; ++part) {
    const BoundingSphere& sphere = b.part_spheres[part];
    const btVector3& centre = centres[part];
    bool have_box = false;
    btVector3 lo, hi;
    for (std::size_t k = 0; k < obstacles_.size(); ++k) {
      if (have_last && part == static_cast<std::size_t>(b.last_nearest_part) &&
          k == static_cast<std::size_t>(b.last_nearest_obstacle))
        continue;
      const Bullet::PairMemo& memo = b.clearance_memo[part * obstacles_.size() + k];
      double bound = -BT_LARGE_FLOAT;
      if (memo.measured) {
        const double cos_half = std::min(1.0, std::abs(rotations[part].dot(memo.rotation)));
        bound = memo.distance - centre.distance(memo.centre) - sphere.radius * 2.0 * std::acos(cos_half);
        if (out.obstacle >= 0 && bound > out.distance) continue;
      }
      if (!have_box) {
        b.compound->getChildShape(static_cast<int>(part))->getAabb(X_Wparts[part], lo, hi);
        have_box = true;
      }
      const btVector3 gap(std::max({0.0, b.obstacle_min[k].x() - hi.x(), lo.x() - b.obstacle_max[k].x()}),
                          std::max({0.0, b.obstacle_min[k].y() - hi.y(), lo.y() - b.obstacle_max[k].y()}),
                          std::max({0.0, b.obstacle_min[k].z() - hi.z(), lo.z() - b.obstacle_max[k].z()}));
      const BoundingSphere& other = b.obstacle_spheres[k];
      bound = std::max({bound, gap.length(), centre.distance(other.centre) - sphere.radius - other.radius,
                        distance_to_box(centre, b.obstacle_min[k], b.obstacle_max[k]) - sphere.radius});
      if (out.obstacle >= 0 && bound > out.distance) continue;
      candidates.push_back({bound, part, k});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Pair& a, const Pair& c) {
    return a.bound != c.bound ? a.bound < c.bound : (a.part != c.part ? a.part < c.part : a.obstacle < c.obstacle);
  });
  for (const Pair& p : candidates) {
    if (out.obstacle >= 0 && p.bound > out.distance) break;
    measure(p.part, p.obstacle);
  }
  b.last_nearest_part = out.part;
  b.last_nearest_obstacle = out.obstacle;
  return out;
}

std::vector<NearestPoint> RigidAssembly::nearest_points(const Eigen::Vector3d& p_W, double range) const {
  const auto& b = *bullet_;
  // The obstacles whose boxes meet the cube of half-side `range` about p_W:
  // every box within `range` of it does. The cube is grown by far more than
  // the rounding of its corners and of the distance below (relative to the
  // coordinates' size), so that only the test below decides, exactly as a
  // scan of every obstacle would.
  struct Candidates : btDbvt::ICollide {
    std::vector<std::size_t> obstacles;
    void Process(const btDbvtNode* leaf) override {
      obstacles.push_back(static_cast<std::size_t>(reinterpret_cast<std::intptr_t>(leaf->data)));
    }
  } candidates;
  const double grown = range + 1e-9 * (range + p_W.cwiseAbs().maxCoeff() + 1.0);
  const btVector3 half(grown, grown, grown);
  if (b.obstacle_tree.m_root)
    b.obstacle_tree.collideTV(b.obstacle_tree.m_root, btDbvtVolume::FromMM(to_bt(p_W) - half, to_bt(p_W) + half),
                              candidates);

  std::vector<NearestPoint> out;
  btTransform X_Wp = btTransform::getIdentity();
  X_Wp.setOrigin(to_bt(p_W));
  for (const std::size_t k : candidates.obstacles) {
    // The bounding box is never farther than the surface: skip what it rules out.
    const Eigen::Vector3d lo = from_bt(b.obstacle_min[k]), hi = from_bt(b.obstacle_max[k]);
    if ((p_W - p_W.cwiseMax(lo).cwiseMin(hi)).norm() > range) continue;
    btVector3 point;
    const double d =
        closest_distance(b.query_point, X_Wp, *b.obstacle_shapes[k], b.obstacle_bodies[k]->getWorldTransform(), &point);
    if (d <= range) out.push_back({static_cast<int>(k), from_bt(point), d});
  }
  // The tree's order is not the obstacles': nearest first, ties by index.
  std::sort(out.begin(), out.end(), [](const NearestPoint& a, const NearestPoint& c) {
    return a.distance != c.distance ? a.distance < c.distance : a.obstacle < c.obstacle;
  });
  return out;
}

}  // namespace cot::physics
