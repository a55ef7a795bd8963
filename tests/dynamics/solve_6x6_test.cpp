// The base's 6x6 solve (forward dynamics, floating-base inverse dynamics) and inverse (H^-1):
// against Eigen's LLT on random symmetric positive definite matrices of spread conditioning,
// and their refusals.
#include "spart/dynamics/solve_6x6.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace spart {
namespace {

Matrix6<double> random_positive_definite(std::mt19937& rng, double condition) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix6<double> M;
  for (int i = 0; i < 36; ++i) M(i) = u(rng);
  const Eigen::HouseholderQR<Matrix6<double>> qr(M);
  const Matrix6<double> Q = qr.householderQ();
  Vector6<double> eig;
  for (int i = 0; i < 6; ++i) eig(i) = std::pow(condition, i / 5.0);  // 1 .. condition
  return Q * eig.asDiagonal() * Q.transpose();
}

TEST(Solve6x6, AgreesWithEigensCholesky) {
  // Both are backward stable: their solutions differ by at most about eps * cond(A) relative
  // (2.2e-16 * 1e6 = 2.2e-10 at the worst conditioning drawn here); the bound is 10 * eps * cond.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double condition : {1.0, 1e2, 1e4, 1e6}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Matrix6<double> A = random_positive_definite(rng, condition);
      Vector6<double> b;
      for (int i = 0; i < 6; ++i) b(i) = u(rng);
      Vector6<double> x;
      ASSERT_TRUE(detail::solve_positive_definite_6x6(A, b, x));
      const Vector6<double> expected = A.llt().solve(b);
      EXPECT_LE((x - expected).norm(), 10 * 2.2e-16 * condition * expected.norm()) << "cond " << condition;
      EXPECT_LE((A * x - b).norm(), 1e-14 * condition * b.norm());
    }
  }
}

TEST(Solve6x6, ReadsOnlyTheLowerTriangle) {
  std::mt19937 rng(6);
  const Matrix6<double> A = random_positive_definite(rng, 10.0);
  Matrix6<double> lower = A;
  lower.triangularView<Eigen::StrictlyUpper>().setConstant(std::numeric_limits<double>::quiet_NaN());
  const Vector6<double> b = Vector6<double>::Ones();
  Vector6<double> x, y;
  ASSERT_TRUE(detail::solve_positive_definite_6x6(A, b, x));
  ASSERT_TRUE(detail::solve_positive_definite_6x6(lower, b, y));
  EXPECT_EQ(x, y);
}

TEST(Solve6x6, RefusesWhatIsNotPositiveDefinite) {
  Vector6<double> x;
  const Vector6<double> b = Vector6<double>::Ones();
  Matrix6<double> A = Matrix6<double>::Identity();
  A(4, 4) = 0.0;  // singular
  EXPECT_FALSE(detail::solve_positive_definite_6x6(A, b, x));
  A(4, 4) = -1.0;  // indefinite
  EXPECT_FALSE(detail::solve_positive_definite_6x6(A, b, x));
  A(4, 4) = 1.0;
  A(5, 0) = A(0, 5) = 2.0;  // symmetric, indefinite: the last pivot is 1 - 4 < 0
  EXPECT_FALSE(detail::solve_positive_definite_6x6(A, b, x));
  A = Matrix6<double>::Identity();
  A(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(detail::solve_positive_definite_6x6(A, b, x));
  A = Matrix6<double>::Identity() * 3.0;
  EXPECT_TRUE(detail::solve_positive_definite_6x6(A, b, x));
  EXPECT_EQ(x, (b / 3.0).eval());
}

TEST(Solve6x6, InverseAgreesWithEigensCholesky) {
  // The inverse from one L D L^T, against LLT's solve of the identity: the same eps * cond(A)
  // relative bound as the solve (10 * eps * cond), and exactly symmetric. A wrong entry of L^-1
  // or a missing pivot is off by O(1).
  std::mt19937 rng(7);
  for (double condition : {1.0, 1e2, 1e4, 1e6}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Matrix6<double> A = random_positive_definite(rng, condition);
      Matrix6<double> W;
      ASSERT_TRUE(detail::invert_positive_definite_6x6(A, W));
      const Matrix6<double> expected = A.llt().solve(Matrix6<double>::Identity());
      EXPECT_LE((W - expected).norm(), 10 * 2.2e-16 * condition * expected.norm()) << "cond " << condition;
      EXPECT_TRUE(W == W.transpose());
    }
  }
  Matrix6<double> A = Matrix6<double>::Identity(), W;
  A(4, 4) = 0.0;
  EXPECT_FALSE(detail::invert_positive_definite_6x6(A, W));
  A(4, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(detail::invert_positive_definite_6x6(A, W));
}

}  // namespace
}  // namespace spart
