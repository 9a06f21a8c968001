#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "estimator/error.hpp"
#include "estimator/geometry.hpp"
#include "sim/motion.hpp"
#include "sim/scenario.hpp"
#include "sim/scene.hpp"

namespace mrio::sim {
namespace {

MotionConfig mixed_motion() {
  MotionConfig c;
  c.start_xy = {1.0, 2.0};
  c.start_yaw_rad = 0.3;
  c.speed_mps = 0.5;
  c.turn_rate_rad_s = 0.4;
  c.segments = {{MotionSegment::Type::kStraight, 2.0},
                {MotionSegment::Type::kArc, 0.0, 1.2, 1.5},
                {MotionSegment::Type::kTurn, 0.0, 0.0, -1.2},
                {MotionSegment::Type::kPause, 0.0, 0.0, 0.0, 0.7},
                {MotionSegment::Type::kStraight, 1.0, 0.0, 0.0, 0.0, 0.6}};
  c.vibration = {0.3, 0.002, 2.0};
  return c;
}

TEST(Motion, DerivativesMatchFiniteDifferences) {
  // GIVEN a motion mixing every primitive and vibration
  const MotionTrajectory m(mixed_motion());
  const double h = 1e-5;
  for (double t = 0.05; t < m.duration_s() - 0.05; t += 0.137) {
    const MotionState s = m.state(t), sp = m.state(t + h), sm = m.state(t - h);
    // THEN velocity and acceleration are the derivatives of position and velocity
    const Eigen::Vector3d v_num = (sp.T_world_body.translation() - sm.T_world_body.translation()) / (2 * h);
    EXPECT_LT((v_num - s.v_world).norm(), 1e-6) << "t=" << t;
    const Eigen::Vector3d a_num = (sp.v_world - sm.v_world) / (2 * h);
    EXPECT_LT((a_num - s.a_world).norm(), 1e-4) << "t=" << t;
    // AND the body rates are the derivative of the rotation: R(t+h) ~ R(t) exp(omega h)
    const Eigen::Vector3d w_num = so3_log(sm.T_world_body.linear().transpose() * sp.T_world_body.linear()) / (2 * h);
    EXPECT_LT((w_num - s.omega_body).norm(), 1e-6) << "t=" << t;
    const Eigen::Vector3d alpha_num = (sp.omega_body - sm.omega_body) / (2 * h);
    EXPECT_LT((alpha_num - s.alpha_body).norm(), 1e-4) << "t=" << t;
  }
}

TEST(Motion, AWindowedVibrationFadesInAndOutWithExactDerivatives) {
  // GIVEN the mixed motion whose sway (2 deg, 2 cm) runs from 1.5 s to 4 s, fading over 0.6 s each way
  MotionConfig c = mixed_motion();
  c.vibration = {2.0, 0.02, 1.8};
  c.vibration.start_s = 1.5;
  c.vibration.end_s = 4.0;
  c.vibration.fade_s = 0.6;
  const MotionTrajectory m(c);
  MotionConfig calm = c;
  calm.vibration = {};
  const MotionTrajectory still(calm);
  const double h = 1e-5;
  double max_sway_inside = 0.0;
  for (double t = 0.05; t < m.duration_s() - 0.05; t += 0.0371) {
    const MotionState s = m.state(t), sp = m.state(t + h), sm = m.state(t - h);
    // THEN velocity, acceleration and body rates are still the derivatives of what they should be (the
    // envelope's terms included, in the fades too)
    const Eigen::Vector3d v_num = (sp.T_world_body.translation() - sm.T_world_body.translation()) / (2 * h);
    EXPECT_LT((v_num - s.v_world).norm(), 1e-6) << "t=" << t;
    EXPECT_LT(((sp.v_world - sm.v_world) / (2 * h) - s.a_world).norm(), 1e-4) << "t=" << t;
    const Eigen::Vector3d w_num = so3_log(sm.T_world_body.linear().transpose() * sp.T_world_body.linear()) / (2 * h);
    EXPECT_LT((w_num - s.omega_body).norm(), 1e-6) << "t=" << t;
    EXPECT_LT(((sp.omega_body - sm.omega_body) / (2 * h) - s.alpha_body).norm(), 1e-4) << "t=" << t;
    // AND outside the window the pose is the calm motion's, inside it sways
    const double sway = so3_log(still.state(t).T_world_body.linear().transpose() * s.T_world_body.linear()).norm();
    if (t < 1.5 || t > 4.0) {
      EXPECT_LT(sway, 1e-12) << "t=" << t;
    }
    if (t > 2.1 && t < 3.4) max_sway_inside = std::max(max_sway_inside, sway);
  }
  EXPECT_GT(max_sway_inside, 1.5 * M_PI / 180);
  // AND the envelope itself rises from 0 to 1 through the fade, with its derivatives at the ends zero
  const Envelope in = vibration_envelope(c.vibration, 1.8, m.duration_s());
  EXPECT_NEAR(in.e, 0.5, 1e-12);  // the smoothstep's midpoint
  EXPECT_NEAR(in.de, 30.0 / 16.0 / 0.6, 1e-9);
  const Envelope full = vibration_envelope(c.vibration, 2.5, m.duration_s());
  EXPECT_EQ(full.e, 1.0);
  EXPECT_EQ(full.de, 0.0);
}

TEST(Motion, ARampClimbsWithThePathAndPitchesTheBodyAlongIt) {
  // GIVEN a level straight, a 6% ramp up of 10 m, a level straight, then down an arc at 4%
  MotionConfig c;
  c.height_m = 0.5;
  c.speed_mps = 0.6;
  MotionSegment up{MotionSegment::Type::kStraight, 10.0};
  up.grade = 0.06;
  MotionSegment down{MotionSegment::Type::kArc, 0.0, 3.0, M_PI};
  down.grade = -0.04;
  c.segments = {{MotionSegment::Type::kStraight, 3.0}, up, {MotionSegment::Type::kStraight, 3.0}, down};
  const MotionTrajectory m(c);
  // THEN the end height is the climbs summed (10 m x 0.06 - 3 pi m x 0.04), the path length is the planar one
  EXPECT_NEAR(m.state(m.duration_s()).T_world_body.translation().z(), 0.5 + 0.6 - 3 * M_PI * 0.04, 0.01);
  EXPECT_NEAR(m.path_length_m(), 16.0 + 3 * M_PI, 0.05);
  // AND on the ramp the velocity climbs at the grade and the body's x axis points along it (nose up)
  bool on_ramp = false;
  for (double t = 0; t < m.duration_s(); t += 0.05) {
    const MotionState s = m.state(t);
    const double z = s.T_world_body.translation().z();
    if (z < 0.6 || z > 1.0 || s.v_world.z() <= 0.0 || s.v_world.head<2>().norm() < 0.1) continue;  // mid-ramp, going up
    on_ramp = true;
    EXPECT_NEAR(s.v_world.z() / s.v_world.head<2>().norm(), 0.06, 1e-3) << t;
    const Eigen::Vector3d x_axis = s.T_world_body.linear().col(0);
    EXPECT_NEAR(x_axis.z() / x_axis.head<2>().norm(), 0.06, 1e-3) << t;
  }
  EXPECT_TRUE(on_ramp);
  // AND the derivatives stay exact through the ramp's ends (velocity, acceleration, body rates)
  const double h = 1e-5;
  for (double t = 0.05; t < m.duration_s() - 0.05; t += 0.113) {
    const MotionState s = m.state(t), sp = m.state(t + h), sm = m.state(t - h);
    EXPECT_LT(((sp.T_world_body.translation() - sm.T_world_body.translation()) / (2 * h) - s.v_world).norm(), 1e-6);
    EXPECT_LT(((sp.v_world - sm.v_world) / (2 * h) - s.a_world).norm(), 1e-4);
    const Eigen::Vector3d w_num = so3_log(sm.T_world_body.linear().transpose() * sp.T_world_body.linear()) / (2 * h);
    EXPECT_LT((w_num - s.omega_body).norm(), 1e-6) << "t=" << t;
    EXPECT_LT(((sp.omega_body - sm.omega_body) / (2 * h) - s.alpha_body).norm(), 1e-4) << "t=" << t;
  }
  // AND a turn cannot climb, nor can anything steeper than 0.3
  MotionSegment turn{MotionSegment::Type::kTurn, 0.0, 0.0, 1.0};
  turn.grade = 0.1;
  c.segments = {turn};
  EXPECT_THROW(MotionTrajectory{c}, Error);
  up.grade = 0.31;
  c.segments = {up};
  EXPECT_THROW(MotionTrajectory{c}, Error);
}

TEST(Motion, IsC2AcrossKnots) {
  const MotionTrajectory m(mixed_motion());
  const double dt = m.config().knot_interval_s;
  for (int k = 1; k * dt < m.duration_s(); ++k) {
    const double t = k * dt;
    const MotionState a = m.state(t - 1e-9), b = m.state(t + 1e-9);
    EXPECT_LT((a.v_world - b.v_world).norm(), 1e-6);
    EXPECT_LT((a.a_world - b.a_world).norm(), 1e-5);
    EXPECT_LT((a.omega_body - b.omega_body).norm(), 1e-6);
  }
}

TEST(Motion, StartsAndEndsAtRestAndRespectsLimits) {
  const MotionConfig c = mixed_motion();
  const MotionTrajectory m(c);
  for (double t : {0.0, m.duration_s()}) {
    EXPECT_LT(m.state(t).v_world.head<2>().norm(), 1e-9);
  }
  EXPECT_NEAR(m.state(0).T_world_body.translation().x(), 1.0, 1e-9);
  double max_speed = 0, max_yaw_rate = 0;
  for (double t = 0; t < m.duration_s(); t += 0.01) {
    const MotionState s = m.state(t);
    max_speed = std::max(max_speed, s.v_world.head<2>().norm());
    max_yaw_rate = std::max(max_yaw_rate, std::fabs(s.omega_body.z()));
  }
  EXPECT_LE(max_speed, 0.6 + 1e-6);           // the fastest segment's cruise speed
  EXPECT_GT(max_speed, 0.55);                 // and it is reached
  EXPECT_LE(max_yaw_rate, 0.5 / 1.2 + 0.05);  // arcs at v / r, turns at 0.4 rad/s (vibration adds a little)
}

TEST(Motion, StraightLineLengthAndArcHeading) {
  MotionConfig c;
  c.segments = {{MotionSegment::Type::kStraight, 3.0}};
  const MotionTrajectory line(c);
  EXPECT_NEAR(line.path_length_m(), 3.0, 0.01);
  EXPECT_NEAR(line.state(line.duration_s()).T_world_body.translation().x(), 3.0, 0.01);
  c.segments = {{MotionSegment::Type::kArc, 0.0, 1.0, M_PI / 2}};
  const MotionTrajectory arc(c);
  const Eigen::Vector3d end = arc.state(arc.duration_s()).T_world_body.translation();
  EXPECT_NEAR(end.x(), 1.0, 0.02);
  EXPECT_NEAR(end.y(), 1.0, 0.02);
  const Eigen::Matrix3d R = arc.state(arc.duration_s()).T_world_body.linear();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), M_PI / 2, 1e-3);
}

TEST(Motion, RejectsImpossiblePrimitives) {
  MotionConfig c;
  c.segments = {{MotionSegment::Type::kArc, 0.0, 0.0, 1.0}};
  EXPECT_THROW(MotionTrajectory{c}, Error);
  c.segments = {{MotionSegment::Type::kStraight, -1.0}};
  EXPECT_THROW(MotionTrajectory{c}, Error);
}

TEST(Motion, RefusesMotionsWithoutBoundInsteadOfPlanningThem) {
  // Found by hand: each of these once ran the planner without bound (killed at 60 s / 4 GB) or converted a
  // double beyond int's range. Each must fail at once with a message.
  const auto refused = [](const MotionConfig& c, const std::string& words) {
    try {
      MotionTrajectory t{c};
      ADD_FAILURE() << "planned: " << words;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  MotionConfig c;
  c.segments = {{MotionSegment::Type::kStraight, 1e9}};
  refused(c, "motion segment 1 makes the motion last more than 14400 s");
  c.segments = {{MotionSegment::Type::kPause, 0.0, 0.0, 0.0, 1e300}};
  refused(c, "motion segment 1 (pause) makes the motion last more than");
  c.segments = {{MotionSegment::Type::kStraight, 1.0}};
  c.rest_s = 1e300;
  refused(c, "the rest makes the motion last more than");
  c.rest_s = 1.0;
  c.knot_interval_s = 1e-9;
  refused(c, "knot interval must be at least");
}

// Every scenario of the suite, the tuning set and the generalisation set keeps the platform inside its scene's
// walls (a radar inside a wall sees nothing a user could): sampled every 0.1 s, at least 0.3 m from the box
// the walls span. The tuning set's runs are the long ones: 50 m or more.
TEST(ScenarioFiles, EveryPathStaysInsideItsScenesWallsAndTheTuningRunsAreLong) {
  namespace fs = std::filesystem;
  int checked = 0;
  for (const char* dir : {"", "tuning/", "generalisation/"}) {
    for (const auto& e : fs::directory_iterator(std::string(MRIO_SOURCE_DIR) + "/scenarios/" + dir)) {
      if (e.path().extension() != ".yaml") continue;
      const Scenario s = load_scenario(e.path().string());
      const Scene scene = load_scene(s.scene_file);
      Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = Eigen::Vector2d::Constant(-1e9);
      for (std::size_t t = 0; t < scene.triangles.size(); ++t) {
        if (scene.objects[static_cast<std::size_t>(scene.triangle_object[t])].type != "wall") continue;
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector2d v = scene.vertices[static_cast<std::size_t>(scene.triangles[t][k])].head<2>().cast<double>();
          lo = lo.cwiseMin(v);
          hi = hi.cwiseMax(v);
        }
      }
      if (lo.x() > hi.x()) continue;  // no walls: an open scene
      const MotionTrajectory m(s.motion);
      for (double t = 0.0; t <= m.duration_s(); t += 0.1) {
        const Eigen::Vector2d p = m.state(t).T_world_body.translation().head<2>();
        ASSERT_TRUE((p.array() > lo.array() + 0.3).all() && (p.array() < hi.array() - 0.3).all())
            << e.path() << " at t = " << t << " s: " << p.transpose() << " outside " << lo.transpose() << " .. "
            << hi.transpose();
      }
      if (std::string(dir) == "tuning/") {
        EXPECT_GE(m.path_length_m(), 50.0) << e.path();
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);
}

}  // namespace
}  // namespace mrio::sim
