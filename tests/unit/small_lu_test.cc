// SmallLu (core/small_lu.h), the factorization behind the integrator's Newton solves: the same solutions as
// Eigen's partial-pivoting LU, the row exchanges it needs, and singular matrices reported rather than solved.
#include "core/small_lu.h"

#include <limits>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace tdb {
namespace {

template <int N>
void ExpectSolvesLikeEigen(unsigned seed) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal;
  Eigen::Matrix<double, N, N> a;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) a(i, j) = normal(generator);
  Eigen::Matrix<double, N, 1> b;
  for (int i = 0; i < N; ++i) b[i] = normal(generator);
  SmallLu<N> lu;
  ASSERT_TRUE(lu.Compute(a));
  Eigen::Matrix<double, N, 1> x = b;
  lu.SolveInPlace(x.data());
  // backward stable: the residual is of the order of the rounding of A x, whatever the condition of A
  const double scale = a.norm() * x.norm() + b.norm();
  EXPECT_LT((a * x - b).norm(), 1e-13 * scale) << "N = " << N << ", seed " << seed;
  const Eigen::Matrix<double, N, 1> reference = a.partialPivLu().solve(b);
  const double condition = a.norm() * a.inverse().norm();
  EXPECT_LT((x - reference).norm(), 1e-14 * condition * reference.norm()) << "N = " << N << ", seed " << seed;
}

TEST(SmallLuTest, SolvesRandomSystemsOfTheIntegratorsSizesLikeEigen) {
  for (unsigned seed = 1; seed <= 50; ++seed) {
    ExpectSolvesLikeEigen<11>(seed);
    ExpectSolvesLikeEigen<5>(seed);
  }
}

TEST(SmallLuTest, ExchangesRowsWhereTheDiagonalIsZero) {
  // a permutation matrix: no elimination without row exchanges
  Eigen::Matrix3d a;
  a << 0, 0, 2, 3, 0, 0, 0, 4, 0;
  SmallLu<3> lu;
  ASSERT_TRUE(lu.Compute(a));
  double b[3] = {2, 6, 12};
  lu.SolveInPlace(b);
  EXPECT_NEAR(b[0], 2.0, 1e-15);
  EXPECT_NEAR(b[1], 3.0, 1e-15);
  EXPECT_NEAR(b[2], 1.0, 1e-15);
}

TEST(SmallLuTest, ReportsSingularAndNonFiniteMatrices) {
  Eigen::Matrix3d a;
  a << 1, 2, 3, 2, 4, 6, 0, 1, 1;  // row 2 = 2 row 1
  SmallLu<3> lu;
  EXPECT_FALSE(lu.Compute(a));
  a << 1, 0, 0, 0, std::numeric_limits<double>::quiet_NaN(), 0, 0, 0, 1;
  EXPECT_FALSE(lu.Compute(a));
  EXPECT_TRUE(lu.Compute(Eigen::Matrix3d::Identity()));
}

}  // namespace
}  // namespace tdb
