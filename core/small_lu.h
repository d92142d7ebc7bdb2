// LU factorization with partial pivoting of a small dense matrix whose size is known at compile time.
//
// Why not Eigen::PartialPivLU: for the 11 x 11 and 5 x 5 Newton blocks of the integrator (core/simulation.cc)
// Eigen's solve goes through its general triangular solver (runtime sizes, blocked panels), which was a tenth of
// the paper's 3000 r/min drop; loops with compile-time bounds over a row-major array solve the same system in a
// fraction of that. The algorithm is the textbook one (Golub & Van Loan, Matrix Computations, Alg. 3.4.1, the
// row of the largest |pivot| swapped up, right-looking elimination, as LAPACK's dgetf2), so the factors are
// Eigen's up to rounding.
#ifndef TDB_CORE_SMALL_LU_H_
#define TDB_CORE_SMALL_LU_H_

#include <array>
#include <cmath>
#include <utility>

namespace tdb {

template <int N>
class SmallLu {
 public:
  // Factors P A = L U of the N x N matrix a (any type with a(i, j)). Returns false when a pivot is zero or not a
  // finite number: the matrix is singular to working precision (the solve would give infinities).
  template <typename Matrix>
  bool Compute(const Matrix& a) {
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i) lu_[j][i] = a(i, j);
    bool regular = true;
    for (int k = 0; k < N; ++k) {
      int pivot = k;
      double largest = std::abs(lu_[k][k]);
      for (int i = k + 1; i < N; ++i)
        if (std::abs(lu_[k][i]) > largest) largest = std::abs(lu_[k][i]), pivot = i;
      row_[k] = pivot;
      if (pivot != k)
        for (int j = 0; j < N; ++j) std::swap(lu_[j][k], lu_[j][pivot]);
      if (!(largest > 0) || !std::isfinite(largest)) {
        regular = false;
        inverse_pivot_[k] = 0;
        continue;
      }
      const double inverse = 1.0 / lu_[k][k];
      inverse_pivot_[k] = inverse;
      for (int i = k + 1; i < N; ++i) lu_[k][i] *= inverse;
      // right-looking update, column by column: the inner loop runs down a contiguous column
      for (int j = k + 1; j < N; ++j) {
        const double u = lu_[j][k];
        for (int i = k + 1; i < N; ++i) lu_[j][i] -= lu_[k][i] * u;
      }
    }
    return regular;
  }

  // Solves A x = b in place (b holds x on return), with the factors of the last Compute. Column-oriented
  // substitutions: once x_j is known it is taken out of all the rows below (above) it at once, so the updates are
  // independent of each other (a row-by-row dot product would chain every multiply-add of a row on the one before).
  void SolveInPlace(double* b) const {
    // in a local copy: through b every store could alias the factors, which would then be reloaded
    std::array<double, N> x;
    for (int i = 0; i < N; ++i) x[i] = b[i];
    for (int k = 0; k < N; ++k)
      if (row_[k] != k) std::swap(x[k], x[row_[k]]);
    for (int j = 0; j < N; ++j) {
      const double xj = x[j];
      for (int i = j + 1; i < N; ++i) x[i] -= lu_[j][i] * xj;
    }
    for (int j = N - 1; j >= 0; --j) {
      const double xj = x[j] * inverse_pivot_[j];
      x[j] = xj;
      for (int i = 0; i < j; ++i) x[i] -= lu_[j][i] * xj;
    }
    for (int i = 0; i < N; ++i) b[i] = x[i];
  }

 private:
  // column-major: lu_[j][i] is element (i, j); L below the diagonal (unit diagonal implied), U on and above
  std::array<std::array<double, N>, N> lu_{};
  std::array<double, N> inverse_pivot_{};  // 1 / U(k, k) (0 where the matrix is singular)
  std::array<int, N> row_{};               // row k was swapped with row_[k] at step k
};

}  // namespace tdb

#endif  // TDB_CORE_SMALL_LU_H_
