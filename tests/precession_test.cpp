// The physics against a closed form: torque-free precession of an
// axisymmetric body. With I1 = I2 = I and I3 on the symmetry axis, Euler's
// equations give, in the body frame, ω3 constant and (ω1, ω2) turning at
//   Ω = (I3 − I) / I · ω3
// so ω_B(t) = (a·cos Ωt, a·sin Ωt, ω3) for ω_B(0) = (a, 0, ω3); in the world
// the angular momentum L = R·J·ω_B stays fixed.

#include <gtest/gtest.h>

#include <cmath>

#include "physics/rigid_assembly.h"

namespace cot {
namespace {

using Eigen::Vector3d;

constexpr double kI = 2.0;                               // kg·m², about the two equal axes
constexpr double kI3 = 3.0;                              // kg·m², about the symmetry axis z
constexpr double kSpin = 1.5;                            // ω3, rad/s
constexpr double kWobble = 0.4;                          // a, rad/s
constexpr double kPrecession = (kI3 - kI) / kI * kSpin;  // Ω = 0.75 rad/s
constexpr double kDuration = 20.0;                       // s: more than two precession periods (8.4 s)

struct Deviation {
  double angular_velocity = 0.0;  // max over the run of |ω_B − closed form|, rad/s
  double momentum = 0.0;          // max of |L(t) − L(0)| / |L(0)|
};

// Steps the body freely for kDuration at `dt`, comparing every step.
Deviation run_free_body(double dt) {
  physics::BodySpec spec;
  spec.mass = 10.0;
  spec.I_C_P = Vector3d(kI, kI, kI3).asDiagonal();
  spec.parts.push_back({physics::CollisionBox{Vector3d(0.5, 0.5, 0.3)}, Eigen::Isometry3d::Identity()});
  physics::BodyState initial;
  initial.w_W = Vector3d(kWobble, 0.0, kSpin);  // P starts aligned with the world
  physics::RigidAssembly body(spec, initial);

  const Vector3d L0 = spec.I_C_P * initial.w_W;
  Deviation worst;
  const long steps = std::lround(kDuration / dt);
  for (long n = 1; n <= steps; ++n) {
    body.step(dt);
    const double t = static_cast<double>(n) * dt;
    const physics::BodyState s = body.state();
    const Eigen::Matrix3d R = s.X_WP.linear();
    const Vector3d w_B = R.transpose() * s.w_W;
    const Vector3d expected(kWobble * std::cos(kPrecession * t), kWobble * std::sin(kPrecession * t), kSpin);
    worst.angular_velocity = std::max(worst.angular_velocity, (w_B - expected).norm());
    const Vector3d L = R * spec.I_C_P * w_B;
    worst.momentum = std::max(worst.momentum, (L - L0).norm() / L0.norm());
  }
  return worst;
}

TEST(Precession, FreeAxisymmetricBodyPrecessesAtTheClosedFormRate) {
  // Bullet integrates ω̇ = −J⁻¹ ω×Jω by one implicit-Euler step per dt (its
  // "implicit gyroscopic" flag), first order: the precessing component loses
  // a fraction ~ (Ω dt)²/2 per step and the error after T is ~ a·Ω²·dt·T/2
  // (amplitude) plus ~ a·Ω·dt (the phase of the orientation update), so
  // ~ a·(Ω²T/2 + Ω)·dt = 0.4 · 6.4 · dt = 2.6·dt rad/s (measured: 2.2·dt).
  // The bound is 4·dt: 4e-3 rad/s at dt = 1 ms, against a wobble of
  // 0.4 rad/s. Without the gyroscopic term, or with I3 20 % off, ω_B turns
  // at another rate and the error grows to ~ a within the run.
  const double dt = 1e-3;
  const Deviation d = run_free_body(dt);
  EXPECT_LT(d.angular_velocity, 4.0 * dt) << "max |ω_B − closed form| over " << kDuration << " s";
  // The same amplitude loss, I·a·Ω²·dt·T/2 ≈ 4.5e-3 of |L| = 4.57, bounds
  // the drift of the angular momentum: 1e-3 of |L| (measured: 1.8e-4).
  EXPECT_LT(d.momentum, 1e-3);
}

TEST(Precession, ErrorShrinksWithTheStepAsAFirstOrderMethodShould) {
  // Halving dt must halve the deviation (first order): 1.6 to 2.4 allows for
  // the higher-order terms at these steps. A wrong rate (a wrong inertia, or
  // no gyroscopic term) leaves an error that does not shrink with dt.
  const double coarse = run_free_body(4e-3).angular_velocity;
  const double fine = run_free_body(2e-3).angular_velocity;
  EXPECT_GT(coarse / fine, 1.6) << coarse << " vs " << fine;
  EXPECT_LT(coarse / fine, 2.4) << coarse << " vs " << fine;
}

}  // namespace
}  // namespace cot
