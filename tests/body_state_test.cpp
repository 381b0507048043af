// physics::BodyState::is_finite, which the step loop asks at every step to
// stop a run whose motion blew up: each part of the state on its own.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "physics/rigid_assembly.h"

namespace cot::physics {
namespace {

TEST(BodyState, IsFiniteOnlyWhileEveryNumberOfItIs) {
  BodyState s;
  s.X_WP.translation() = Eigen::Vector3d(1e300, -2.0, 3.0);
  s.v_WC = Eigen::Vector3d(0.5, 0.0, -1e-300);
  s.w_W = Eigen::Vector3d(0.0, 4.0, 0.0);
  ASSERT_TRUE(s.is_finite());
  for (const double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    for (int k = 0; k < 9; ++k) {
      BodyState t = s;
      t.X_WP.linear()(k % 3, k / 3) = bad;
      EXPECT_FALSE(t.is_finite()) << "rotation entry (" << k % 3 << ", " << k / 3 << ") = " << bad;
    }
    for (int k = 0; k < 3; ++k) {
      BodyState t = s;
      t.X_WP.translation()[k] = bad;
      EXPECT_FALSE(t.is_finite()) << "position " << k << " = " << bad;
      t = s;
      t.v_WC[k] = bad;
      EXPECT_FALSE(t.is_finite()) << "velocity " << k << " = " << bad;
      t = s;
      t.w_W[k] = bad;
      EXPECT_FALSE(t.is_finite()) << "angular velocity " << k << " = " << bad;
    }
  }
  // The largest finite double is finite.
  s.v_WC.x() = std::numeric_limits<double>::max();
  EXPECT_TRUE(s.is_finite());
}

}  // namespace
}  // namespace cot::physics
