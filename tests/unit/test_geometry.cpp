#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimator/geometry.hpp"

namespace mrio {
namespace {

Eigen::Vector3d random_vector(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return {n(rng), n(rng), n(rng)};
}

TEST(Geometry, ExpMatchesEigenAngleAxis) {
  std::mt19937 rng(1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d w = random_vector(rng, 1.0);
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    EXPECT_LT((so3_exp(w) - expected).norm(), 1e-12);
  }
}

TEST(Geometry, LogInvertsExpFromTinyToNearPi) {
  std::mt19937 rng(2);
  for (double scale : {1e-9, 1e-5, 0.1, 1.0}) {
    for (int i = 0; i < 100; ++i) {
      Eigen::Vector3d w = random_vector(rng, scale);
      if (w.norm() > 3.1) w *= 3.1 / w.norm();
      EXPECT_LT((so3_log(so3_exp(w)) - w).norm(), 1e-12 + 1e-10 * w.norm()) << w.transpose();
    }
  }
}

TEST(Geometry, RotationAngleIsAccurateForTinyAngles) {
  // acos((tr R - 1) / 2) loses everything below ~1e-8 rad; the atan2 form does not.
  for (double angle : {1e-10, 1e-7, 1e-3, 0.5, 3.0}) {
    const Eigen::Matrix3d R = so3_exp(Eigen::Vector3d(0.3, -0.5, 0.8).normalized() * angle);
    EXPECT_NEAR(rotation_angle(R), angle, 1e-12 * std::max(1.0, angle) + angle * 1e-9);
  }
  EXPECT_NEAR(rotation_angle(so3_exp(Eigen::Vector3d(0, 0, M_PI))), M_PI, 1e-12);
}

TEST(Geometry, SkewIsCrossProduct) {
  const Eigen::Vector3d a(1, 2, 3), b(-4, 0.5, 2);
  EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-15);
}

TEST(Geometry, ProjectToSo3FindsTheRotation) {
  const Eigen::Matrix3d R = so3_exp(Eigen::Vector3d(0.2, 0.4, -0.1));
  Eigen::Matrix3d noisy = R;
  noisy(0, 1) += 1e-4;
  const Eigen::Matrix3d P = project_to_so3(noisy);
  EXPECT_NEAR(P.determinant(), 1.0, 1e-12);
  EXPECT_LT((P.transpose() * P - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT((P - R).norm(), 1e-4);
}

TEST(Geometry, Degrees) {
  EXPECT_DOUBLE_EQ(rad_to_deg(M_PI), 180.0);
  EXPECT_DOUBLE_EQ(deg_to_rad(90.0), M_PI / 2);
}

}  // namespace
}  // namespace mrio
