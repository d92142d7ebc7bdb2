// The C1 cubic smooth sign of every Coulomb law (core/smooth_sign.h).
#include "core/smooth_sign.h"

#include <cmath>

#include <gtest/gtest.h>

namespace tdb {
namespace {

constexpr double kWidth = 1e-3;  // [m/s] the default friction regularization half-width

TEST(SmoothSign, IsExactCoulombOutsideTheBand) {
  for (double v : {kWidth, 1.0000001 * kWidth, 2 * kWidth, 1.0, 1e6}) {
    EXPECT_EQ(SmoothSign(v, kWidth), 1.0) << v;
    EXPECT_EQ(SmoothSign(-v, kWidth), -1.0) << v;
    EXPECT_EQ(SmoothSignDerivative(v, kWidth), 0.0) << v;
  }
}

TEST(SmoothSign, IsOddZeroAtZeroAndHasSlopeOnePointFiveOverWidth) {
  EXPECT_EQ(SmoothSign(0.0, kWidth), 0.0);
  for (double u : {0.1, 0.37, 0.5, 0.99}) EXPECT_DOUBLE_EQ(SmoothSign(-u * kWidth, kWidth), -SmoothSign(u * kWidth, kWidth));
  EXPECT_DOUBLE_EQ(SmoothSignDerivative(0.0, kWidth), 1.5 / kWidth);
  // hand value: u = 1/2 gives (1/2)(3 - 1/4)/2 = 11/16
  EXPECT_DOUBLE_EQ(SmoothSign(0.5 * kWidth, kWidth), 11.0 / 16.0);
}

TEST(SmoothSign, IsContinuousWithContinuousSlopeAtTheBandEdges) {
  const double h = 1e-9 * kWidth;
  for (double edge : {kWidth, -kWidth}) {
    EXPECT_NEAR(SmoothSign(edge - h, kWidth), SmoothSign(edge + h, kWidth), 1e-8);
    EXPECT_NEAR(SmoothSignDerivative(edge - h, kWidth), 0.0, 1e-5 / kWidth);
  }
}

TEST(SmoothSign, DerivativeMatchesCentralDifferences) {
  // central differences have error ~h^2 s''' / 6 = h^2 / w^3, plus rounding ~1e-16 / h
  const double h = 1e-6 * kWidth;
  for (double u = -0.995; u < 1.0; u += 0.0371) {
    const double v = u * kWidth;
    const double numeric = (SmoothSign(v + h, kWidth) - SmoothSign(v - h, kWidth)) / (2 * h);
    EXPECT_NEAR(SmoothSignDerivative(v, kWidth), numeric, 1e-6 / kWidth) << u;
  }
}

TEST(SmoothSign, IsMonotone) {
  double previous = -1.0;
  for (double u = -1.2; u <= 1.2; u += 0.001) {
    const double s = SmoothSign(u * kWidth, kWidth);
    EXPECT_GE(s, previous);
    EXPECT_LE(std::abs(s), 1.0);
    previous = s;
  }
}

}  // namespace
}  // namespace tdb
