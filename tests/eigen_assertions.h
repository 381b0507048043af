#pragma once
// Eigen values compared in GoogleTest with the numbers printed on failure.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <sstream>

namespace cot::test {

// Passes when every entry of `actual` is within `tolerance` of `expected`.
inline ::testing::AssertionResult near(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected,
                                       double tolerance) {
  const double diff = (actual - expected).cwiseAbs().maxCoeff();
  if (diff <= tolerance) return ::testing::AssertionSuccess();
  std::ostringstream out;
  out << "max |diff| = " << diff << " > tolerance " << tolerance << "\nactual:\n"
      << actual << "\nexpected:\n"
      << expected;
  return ::testing::AssertionFailure() << out.str();
}

}  // namespace cot::test
