// V (Eq. 16) as a run records it, against an independent computation from
// the recorded state: kinetic energy summed body by body (the payload's
// translation and rotation about O, each robot's point mass moving with the
// body), which by König's theorem equals the ½·m·|ẋ_c|² + ½·ωᵀJω that the
// run computes from C and the system inertia J, without using either.

#include <gtest/gtest.h>

#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"
#include "test_support.h"

namespace cot {
namespace {

// Both sides are sums of a dozen double products of the same recorded
// numbers: they agree to ~1e-15 of V; 1e-9 leaves room and is still far
// below what any wrong term would change (the rotational part here is a
// sizeable share of V, so scaling it by 0.1 moves V by tens of percent).
constexpr double kRelativeTolerance = 1e-9;

TEST(LyapunovRecord, VMatchesTheEnergySummedBodyByBody) {
  nlohmann::json doc = test::box_scenario();
  doc["payload"]["velocity"] = {0.05, -0.02, 0.01};
  doc["payload"]["angular_velocity"] = {0.3, -0.2, 0.4};
  doc["simulation"] = {{"duration", 2.0}, {"timestep", 0.002}, {"output_rate", 10.0}};
  const Scenario s = parse_scenario(doc, test::scenarios_dir() / "inline.json");
  const Trajectory tr = simulate(s, compute_mass_properties(s));

  // The box's own inertia about its centre O, closed form.
  const Vec3 size = std::get<BoxShape>(s.payload.shape).size;
  const Vec3 sq = size.cwiseProduct(size);
  const Mat3 I_O = s.payload.mass / 12.0 * Vec3(sq.y() + sq.z(), sq.x() + sq.z(), sq.x() + sq.y()).asDiagonal();
  const double kp = s.controller.gain("kp");
  const double n = static_cast<double>(s.robots.size());

  ASSERT_GT(tr.frame_count(), 10u);
  double largest_rotational_share = 0.0;
  for (std::size_t k = 0; k < tr.frame_count(); ++k) {
    const Mat3 R = tr.payload_orientation[k].toRotationMatrix();
    const Vec3& O = tr.payload_position[k];
    const Vec3& v_O = tr.payload_velocity[k];
    const Vec3& w_P = tr.payload_angular_velocity[k];
    const Vec3 w_W = R * w_P;

    double kinetic = 0.5 * s.payload.mass * v_O.squaredNorm() + 0.5 * w_P.dot(I_O * w_P);
    Vec3 offsets = Vec3::Zero();
    for (const Vec3& x : tr.robot_positions[k]) {
      kinetic += 0.5 * s.robot_mass * (v_O + w_W.cross(x - O)).squaredNorm();
      offsets += x - s.target;
    }
    const double expected = kp / (2.0 * n) * offsets.squaredNorm() + kinetic;
    EXPECT_NEAR(tr.lyapunov[k], expected, kRelativeTolerance * expected) << "frame " << k << ", t = " << tr.t[k];

    // What V's rotational term is at this frame: ½ωᵀJω = kinetic − ½·M·|v_C|².
    const double mass = s.payload.mass + n * s.robot_mass;
    Vec3 momentum = s.payload.mass * v_O;
    for (const Vec3& x : tr.robot_positions[k]) momentum += s.robot_mass * (v_O + w_W.cross(x - O));
    const double rotational = kinetic - 0.5 * momentum.squaredNorm() / mass;
    largest_rotational_share = std::max(largest_rotational_share, rotational / expected);
  }
  // The check above can tell a wrong rotational term only if that term matters.
  EXPECT_GT(largest_rotational_share, 0.2);
}

}  // namespace
}  // namespace cot
