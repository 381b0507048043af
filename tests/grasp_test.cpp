// The grasp without a 3N×3N matrix (docs/loads.md, "Computing it"): its
// rank and internal forces against the dense computation (G, its SVD and
// I − G⁺G, as the loads were first computed) on small teams, degenerate ones
// included, and a team of thousands of robots in closed form under a memory
// limit the dense projector would exceed.

#include "app/analysis/grasp.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "app/common/random.h"

namespace cot {
namespace {

Eigen::Matrix3d cross_matrix(const Vec3& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// The dense computation: G (6×3N) with its moment rows divided by the
// extent max |g_i − O|, the rank from its singular values at the relative
// threshold, and the projector I − V_r·V_rᵀ (3N×3N).
struct DenseGrasp {
  int rank = 0;
  Eigen::MatrixXd internal_projector;
};

DenseGrasp dense_grasp(const std::vector<Vec3>& grips, const Vec3& O) {
  const auto n = static_cast<Eigen::Index>(grips.size());
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(6, 3 * n);
  double extent = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    G.block<3, 3>(0, 3 * i).setIdentity();
    G.block<3, 3>(3, 3 * i) = cross_matrix(grips[i] - O);
    extent = std::max(extent, (grips[i] - O).norm());
  }
  if (extent > 0.0) G.bottomRows(3) /= extent;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(G, Eigen::ComputeThinV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  DenseGrasp dense;
  while (dense.rank < sigma.size() && sigma(dense.rank) > kGraspRankThreshold * sigma(0)) ++dense.rank;
  const Eigen::MatrixXd V = svd.matrixV().leftCols(dense.rank);
  dense.internal_projector = Eigen::MatrixXd::Identity(3 * n, 3 * n) - V * V.transpose();
  return dense;
}

Vec3 uniform_vec(Random& random, double scale) {
  return scale * Vec3(2.0 * random.uniform() - 1.0, 2.0 * random.uniform() - 1.0, 2.0 * random.uniform() - 1.0);
}

TEST(Grasp, AgreesWithTheDenseProjectorOnSmallTeams) {
  Random random({17, 3});
  std::vector<std::pair<std::string, std::vector<Vec3>>> teams;
  for (int n = 1; n <= 10; ++n) {
    std::vector<Vec3> grips;
    for (int i = 0; i < n; ++i) grips.push_back(uniform_vec(random, 0.8));
    teams.push_back({"random " + std::to_string(n), grips});
  }
  // On one line along an oblique direction (so d_i are off it by round-off),
  // in one plane, all at one point, and two robots.
  const Vec3 along = Vec3(0.3, -0.5, 0.8).normalized(), base(0.1, 0.2, -0.3);
  teams.push_back({"line", {base + 0.7 * along, base - 0.4 * along, base + 0.05 * along, base - 1.1 * along}});
  teams.push_back({"plane", {{0.6, 0.1, 0.2}, {-0.6, 0.3, 0.2}, {0.1, -0.4, 0.2}, {0.2, 0.4, 0.2}}});
  teams.push_back({"one point", {base, base, base}});
  teams.push_back({"two", {{0.6, 0.0, 0.1}, {-0.6, 0.2, 0.0}}});
  const int expected_rank[] = {3, 5, 6, 6, 6, 6, 6, 6, 6, 6, 5, 6, 3, 5};
  for (std::size_t t = 0; t < teams.size(); ++t) {
    const auto& [name, grips] = teams[t];
    SCOPED_TRACE(name);
    const Vec3 O = uniform_vec(random, 0.2);
    const Grasp grasp(grips, O);
    const DenseGrasp dense = dense_grasp(grips, O);
    EXPECT_EQ(grasp.rank(), expected_rank[t]);
    EXPECT_EQ(grasp.rank(), dense.rank);
    // Forces of order 1 N on grip points within 1 m: both are sums of a few
    // dozen products of such numbers through well-conditioned 3×3 and 6×6
    // factorizations, so they agree to round-off, 1e-12.
    for (int draw = 0; draw < 5; ++draw) {
      Eigen::VectorXd F(3 * static_cast<Eigen::Index>(grips.size()));
      for (Eigen::Index k = 0; k < F.size(); ++k) F(k) = 2.0 * random.uniform() - 1.0;
      EXPECT_LE((grasp.internal(F) - dense.internal_projector * F).norm(), 1e-12);
    }
  }
}

// Grip points spread over a sphere, 3,000 of them and 100,000: a rigid
// motion field plus a squeeze towards the centroid, F_i = a + ω × d_i − c·d_i,
// has F_int,i = −c·d_i exactly (the squeeze makes no force and no moment).
// Checked in a child process whose address space may grow by only 256 MB:
// the dense projector of 3,000 robots alone is 9,000² doubles, 648 MB.
bool large_team_in_closed_form(std::size_t n) {
  std::vector<Vec3> grips(n);
  Vec3 centroid = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    // A Fibonacci lattice: points near-uniform on a sphere of 0.5 m about (0.1, 0, 0).
    const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(n);
    const double phi = 2.399963229728653 * static_cast<double>(i);
    const double r = std::sqrt(1.0 - z * z);
    grips[i] = Vec3(0.1, 0.0, 0.0) + 0.5 * Vec3(r * std::cos(phi), r * std::sin(phi), z);
    centroid += grips[i];
  }
  centroid /= static_cast<double>(n);
  const Grasp grasp(grips, Vec3(0.0, 0.05, 0.0));
  if (grasp.rank() != 6) return false;
  const Vec3 a(0.3, -0.2, 0.1), w(0.05, 0.4, -0.3);
  const double c = 0.7;
  Eigen::VectorXd F(3 * static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = grips[i] - centroid;
    F.segment<3>(3 * static_cast<Eigen::Index>(i)) = a + w.cross(d) - c * d;
  }
  const Eigen::VectorXd internal = grasp.internal(F);
  // Forces below 1 N: each F_int,i is F_i less sums over n robots (the
  // mean force, and M⁺ of the summed moments), round-off about n·ε ≤ 1e-10.
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    worst = std::max(worst, (internal.segment<3>(3 * static_cast<Eigen::Index>(i)) + c * (grips[i] - centroid)).norm());
  return worst <= 1e-9;
}

void limit_address_space_growth(std::size_t bytes) {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0;
  statm >> pages;
  const rlim_t limit = pages * static_cast<std::size_t>(sysconf(_SC_PAGESIZE)) + bytes;
  const rlimit r{limit, limit};
  if (setrlimit(RLIMIT_AS, &r) != 0) std::_Exit(2);
}

TEST(Grasp, ThousandsOfRobotsInBoundedMemory) {
  EXPECT_EXIT(
      {
        limit_address_space_growth(256u << 20);
        std::_Exit(large_team_in_closed_form(3000) && large_team_in_closed_form(100000) ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace cot
