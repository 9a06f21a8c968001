#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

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

// Writes `text` to a file in the build tree and returns its path.
std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = std::string(MRIO_BINARY_DIR) + "/trajectory_formats_" + name;
  std::ofstream(path) << text;
  return path;
}

// The header of EuRoC's state_groundtruth_estimate0/data.csv, verbatim: w comes first in the quaternion.
constexpr const char* kEurocHeader =
    "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
    "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], "
    "b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n";

TEST(Euroc, ColumnsAreTheHeadersNanosecondsPositionAndWFirstQuaternion) {
  // GIVEN two rows laid out as the header says (17 columns; velocity and biases ignored)
  const std::string path = write_file(
      "gt.csv", std::string(kEurocHeader) +
                    "1403636579758555392,4.688319,-1.786938,0.783338,0.534108,-0.153029,-0.827383,-0.082152,"
                    "-0.027876,0.033207,0.800006,-0.003172,0.021267,0.078502,-0.025266,0.136696,0.075593\n"
                    "1403636579763555584, 4.688177, -1.786770, 0.787350, 0.534640, -0.152990, -0.826976, -0.082863,"
                    " 0,0,0,0,0,0,0,0,0\n");
  const Trajectory traj = read_euroc(path);
  ASSERT_EQ(traj.size(), 2u);
  // THEN the time is the integer nanoseconds exactly, the position columns 2-4, and q = (w, x, y, z) of 5-8
  EXPECT_EQ(traj[0].t, 1403636579758555392);
  EXPECT_EQ(traj[1].t, 1403636579763555584);
  EXPECT_EQ(traj[0].p_world, Eigen::Vector3d(4.688319, -1.786938, 0.783338));
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.534108, -0.153029, -0.827383, -0.082152).normalized();
  EXPECT_LT(traj[0].q_world_body.angularDistance(q), 1e-12);
  // AND the detected format is EuRoC, read_trajectory gives the same
  EXPECT_EQ(detect_trajectory_format(path), TrajectoryFormat::kEuroc);
  EXPECT_EQ(read_trajectory(path, TrajectoryFormat::kAuto)[1].p_world, traj[1].p_world);
}

TEST(Kitti, RowsAreTheMatrixRowByRowOfTheCameraPose) {
  // GIVEN KITTI's first pose (identity) and a 90 degree turn about z with a translation (1, 2, 3): the row
  // is [R | t] row by row, R taking the pose's frame into the world
  const std::string path = write_file("poses.txt",
                                      "1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 "
                                      "1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 "
                                      "1.000000e+00 0.000000e+00\n"
                                      "0 -1 0 1  1 0 0 2  0 0 1 3\n");
  const Trajectory traj = read_kitti(path);
  ASSERT_EQ(traj.size(), 2u);
  EXPECT_EQ(traj[0].p_world, Eigen::Vector3d::Zero());
  EXPECT_LT(traj[0].q_world_body.angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
  EXPECT_EQ(traj[1].p_world, Eigen::Vector3d(1, 2, 3));
  // the body x axis points along world y
  EXPECT_LT((traj[1].q_world_body * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  // THEN without times.txt pose i is at i seconds; with it, at its line's time
  EXPECT_EQ(traj[1].t, kNsPerSecond);
  const Trajectory timed = read_kitti(path, write_file("times.txt", "0.000000e+00\n1.036700e-01\n"));
  EXPECT_EQ(timed[1].t, 103670000);
  EXPECT_EQ(detect_trajectory_format(path), TrajectoryFormat::kKitti);
}

// The same cases' shape as the TUM ones; `expected` follows the file's path.
class TrajectoryFormatErrors : public ::testing::TestWithParam<BadTum> {};

TEST_P(TrajectoryFormatErrors, NameFileLineAndProblem) {
  const std::string path = write_file(GetParam().name, GetParam().text);
  try {
    (void)read_trajectory(path, TrajectoryFormat::kAuto);
    FAIL() << "no error for: " << GetParam().text;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + GetParam().expected), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, TrajectoryFormatErrors,
    ::testing::Values(
        BadTum{"euroc_short", "#t\n1,0,0,0,1,0,0,0\n2,0,0,0,1,0,0\n", ":3: expected at least 8 comma-separated fields"},
        BadTum{"euroc_float_time", "1.5,0,0,0,1,0,0,0\n", ":1: column 'timestamp'"},
        BadTum{"euroc_backwards", "2,0,0,0,1,0,0,0\n1,0,0,0,1,0,0,0\n", ":2: time 0.000000001 s is not after"},
        BadTum{"euroc_norm", "1,0,0,0,2,0,0,0\n", ":1: quaternion has norm 2"},
        BadTum{"kitti_11", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n", ":2: expected 12 fields"},
        BadTum{"kitti_not_rotation", "2 0 0 0 0 1 0 0 0 0 1 0\n", ":1: the 3x3 part is not a rotation"},
        BadTum{"kitti_reflection", "-1 0 0 0 0 1 0 0 0 0 1 0\n", ":1: the 3x3 part is not a rotation"},
        BadTum{"kitti_nan", "1 0 0 nan 0 1 0 0 0 0 1 0\n", ":1: column 'r14': non-finite value"},
        BadTum{"unknown", "# c\n1 2 3 4 5\n", ":2: cannot tell the trajectory format: 5 whitespace-separated fields"},
        BadTum{"empty", "# only a comment\n", ": no poses"}),
    [](const ::testing::TestParamInfo<BadTum>& p) { return std::string(p.param.name); });

TEST(Kitti, TimesFileMustHoldOneTimePerPose) {
  const std::string poses = write_file("two_poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n");
  const std::string one = write_file("one_time.txt", "0.0\n");
  const std::string three = write_file("three_times.txt", "0.0\n0.1\n0.2\n");
  try {
    (void)read_kitti(poses, one);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(poses + ":2: pose 2 has no timestamp: " + one + " holds 1"),
              std::string::npos)
        << e.what();
  }
  try {
    (void)read_kitti(poses, three);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(three + ": holds 3 timestamps, " + poses + " 2 poses"), std::string::npos)
        << e.what();
  }
  // and a times file with a TUM trajectory is a mistake, not ignored
  EXPECT_THROW((void)read_trajectory(write_file("tum.txt", "0 0 0 0 0 0 0 1\n"), TrajectoryFormat::kAuto, one), Error);
}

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
