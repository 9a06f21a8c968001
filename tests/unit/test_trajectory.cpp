#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "estimator/error.hpp"
#include "estimator/geometry.hpp"
#include "estimator/trajectory.hpp"

namespace mrio {
namespace {

StampedPose pose(TimeNs t, Eigen::Vector3d p, Eigen::Vector3d rotvec) {
  StampedPose s;
  s.t = t;
  s.p_world = p;
  s.q_world_body = Eigen::Quaterniond(so3_exp(rotvec));
  return s;
}

TEST(Trajectory, InterpolatesLinearPositionAndSlerpRotation) {
  // GIVEN two poses 1 s apart, rotating 0.8 rad about z and moving 2 m along x
  Trajectory traj({pose(0, {0, 0, 0}, {0, 0, 0}), pose(kNsPerSecond, {2, 0, 0}, {0, 0, 0.8})});
  // WHEN interpolated at a quarter of the interval
  const auto mid = traj.interpolate(kNsPerSecond / 4);
  // THEN position is a quarter of the way and the rotation a quarter of the angle about the same axis
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->p_world.x(), 0.5, 1e-15);
  const Eigen::Vector3d w = so3_log(mid->q_world_body.toRotationMatrix());
  EXPECT_NEAR(w.z(), 0.2, 1e-12);
  EXPECT_NEAR(w.head<2>().norm(), 0.0, 1e-12);
}

TEST(Trajectory, InterpolationHitsKnotsExactlyAndRefusesOutside) {
  Trajectory traj(
      {pose(10, {1, 2, 3}, {0.1, 0, 0}), pose(20, {2, 2, 3}, {0.2, 0, 0}), pose(30, {3, 2, 3}, {0.3, 0, 0})});
  const auto knot = traj.interpolate(20);
  ASSERT_TRUE(knot);
  EXPECT_EQ(knot->p_world, Eigen::Vector3d(2, 2, 3));
  EXPECT_FALSE(traj.interpolate(9));
  EXPECT_FALSE(traj.interpolate(31));
  EXPECT_TRUE(traj.interpolate(30));
  EXPECT_FALSE(Trajectory().interpolate(0));
}

TEST(Trajectory, PathLength) {
  Trajectory traj({pose(0, {0, 0, 0}, Eigen::Vector3d::Zero()), pose(1, {3, 4, 0}, Eigen::Vector3d::Zero()),
                   pose(2, {3, 4, 2}, Eigen::Vector3d::Zero())});
  EXPECT_DOUBLE_EQ(traj.path_length(), 7.0);
}

TEST(Trajectory, RejectsTimeNotIncreasing) {
  Trajectory traj;
  traj.push_back(pose(5, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()));
  EXPECT_THROW(traj.push_back(pose(5, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero())), Error);
  EXPECT_THROW(traj.push_back(pose(4, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero())), Error);
}

TEST(Tum, RoundTripsExactly) {
  Trajectory traj;
  for (int i = 0; i < 50; ++i) {
    traj.push_back(pose(1403636580838555527LL + i * 12345679LL, {0.1 * i, std::sin(i * 0.3), 1.0 / 3.0},
                        {0.01 * i, -0.02 * i, 0.3}));
  }
  std::stringstream ss;
  write_tum(ss, traj);
  const Trajectory back = read_tum(ss, "mem.tum");
  ASSERT_EQ(back.size(), traj.size());
  for (std::size_t i = 0; i < traj.size(); ++i) {
    EXPECT_EQ(back[i].t, traj[i].t);
    EXPECT_EQ(back[i].p_world, traj[i].p_world);
    EXPECT_EQ(back[i].q_world_body.coeffs(), traj[i].q_world_body.coeffs());
  }
}

TEST(Tum, ReadsCommentsBlankLinesAndTabs) {
  std::stringstream ss("# header\n\n1.0 0 0 0 0 0 0 1\n2.5\t1\t2\t3\t0\t0\t0.7071067811865476\t0.7071067811865476\r\n");
  const Trajectory t = read_tum(ss, "x.tum");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[1].t, 2500000000LL);
  EXPECT_EQ(t[1].p_world, Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(rotation_angle(t[1].q_world_body.toRotationMatrix()), M_PI / 2, 1e-12);
}

TEST(Tum, NormalisesSlightlyOffUnitQuaternions) {
  std::stringstream ss("0 0 0 0 0 0 0 1.0001\n");
  const Trajectory t = read_tum(ss, "x.tum");
  EXPECT_NEAR(t[0].q_world_body.norm(), 1.0, 1e-15);
}

// Each bad input gives its own message naming file and line.
struct BadTum {
  const char* name;
  const char* text;
  const char* expected;
};

class TumErrors : public ::testing::TestWithParam<BadTum> {};

TEST_P(TumErrors, NamesFileLineAndProblem) {
  std::stringstream ss(GetParam().text);
  try {
    read_tum(ss, "bad.tum");
    FAIL() << "no error for: " << GetParam().text;
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), "bad.tum");
    EXPECT_NE(std::string(e.what()).find(GetParam().expected), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, TumErrors,
    ::testing::Values(
        BadTum{"short_row", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n", "bad.tum:2: expected 8 fields"},
        BadTum{"long_row", "1 0 0 0 0 0 0 1 9\n",
               "bad.tum:1: expected 8 fields 'timestamp tx ty tz qx qy qz qw', found 9"},
        BadTum{"not_a_number", "# c\n1 0 abc 0 0 0 0 1\n", "bad.tum:2: column 'ty': 'abc' is not a number"},
        BadTum{"nan", "1 0 0 nan 0 0 0 1\n", "bad.tum:1: column 'tz': non-finite value 'nan'"},
        BadTum{"inf", "1 0 0 0 0 0 0 inf\n", "bad.tum:1: column 'qw': non-finite value"},
        BadTum{"bad_time", "x1 0 0 0 0 0 0 1\n", "bad.tum:1: column 'timestamp': 'x1' is not a finite time"},
        BadTum{"quaternion_norm", "1 0 0 0 0 0 0 2\n", "bad.tum:1: quaternion has norm 2"},
        BadTum{"backwards", "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", "bad.tum:2: time 1.000000000 s is not after"},
        BadTum{"repeated_time", "1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", "bad.tum:2: time 1.000000000 s is not after"}),
    [](const ::testing::TestParamInfo<BadTum>& p) { return std::string(p.param.name); });

TEST(Tum, MissingFileIsReported) {
  try {
    read_tum("/nonexistent/dir/x.tum");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.tum: cannot open file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mrio
