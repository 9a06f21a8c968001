// Walking people in the simulator: their geometry and gait from the definitions in sim/walkers.hpp, their
// paths in free floor, and what the radar makes of them (own Doppler, occlusion, labels).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "estimator/radar_config.hpp"
#include "sim/radar_sim.hpp"
#include "sim/raycaster.hpp"
#include "sim/scenario.hpp"
#include "sim/walkers.hpp"

namespace mrio::sim {
namespace {

const std::string kSource = MRIO_SOURCE_DIR;

WalkerPose walker_at(double x, double y, double speed, const Eigen::Vector3d& heading = Eigen::Vector3d::UnitY()) {
  WalkerPose w;
  w.feet = Eigen::Vector3d(x, y, 0.0);
  w.heading = heading;
  w.speed_mps = speed;
  w.gait_rate_rad_s = speed > 0 ? 2.0 * M_PI * speed / 1.4 : 0.0;
  return w;
}

TEST(Walkers, BodyIsAStandingCylinderSeenFromTheSide) {
  const WalkerPose w = walker_at(3.0, 0.0, 0.0);
  float t;
  Eigen::Vector3f n;
  // A ray at chest height straight at the body meets its near side, normal facing back.
  ASSERT_TRUE(w.intersect(Eigen::Vector3f(0, 0, 1.2f), Eigen::Vector3f::UnitX(), 10.0f, &t, &n));
  EXPECT_NEAR(t, 3.0 - w.radius_m, 1e-5);
  EXPECT_NEAR(n.x(), -1.0f, 1e-5);
  // Not past the max distance (something nearer is in front), not over the head, not beside the body.
  EXPECT_FALSE(w.intersect(Eigen::Vector3f(0, 0, 1.2f), Eigen::Vector3f::UnitX(), 2.5f, &t, &n));
  EXPECT_FALSE(w.intersect(Eigen::Vector3f(0, 0, 1.9f), Eigen::Vector3f::UnitX(), 10.0f, &t, &n));
  EXPECT_FALSE(w.intersect(Eigen::Vector3f(0, 0.3f, 1.2f), Eigen::Vector3f::UnitX(), 10.0f, &t, &n));
  EXPECT_FALSE(w.intersect(Eigen::Vector3f(0, 0, 1.2f), -Eigen::Vector3f::UnitX(), 10.0f, &t, &n));
}

TEST(Walkers, TorsoMovesWithTheWalkLegsAndArmsSwingAgainstEachOther) {
  WalkerPose w = walker_at(0.0, 0.0, 1.2);
  w.gait_phase_rad = 0.0;  // the left leg swinging forward fastest, the right one back
  const Eigen::Vector3d walk = w.speed_mps * w.heading;
  // Torso (chest height, on the axis): the walk alone.
  EXPECT_TRUE(w.surface_velocity(Eigen::Vector3d(0.0, 0.0, 1.2)).isApprox(walk));
  // Knees: left ahead of the walk, right behind it, by the swing rate times the distance under the hip.
  const double hip = 0.5 * w.height_m, knee = 0.45;
  const double swing = (hip - knee) * w.leg_swing_rad * w.gait_rate_rad_s;
  const Eigen::Vector3d left_knee = w.surface_velocity(Eigen::Vector3d(-0.1, 0.0, knee));  // left of +y is -x
  const Eigen::Vector3d right_knee = w.surface_velocity(Eigen::Vector3d(0.1, 0.0, knee));
  EXPECT_NEAR(left_knee.y(), 1.2 + swing, 1e-9);
  EXPECT_NEAR(right_knee.y(), 1.2 - swing, 1e-9);
  // Arms (at the sides, between hip and shoulder) swing against their own leg.
  EXPECT_LT(w.surface_velocity(Eigen::Vector3d(-0.15, 0.0, 1.1)).y(), 1.2);
  EXPECT_GT(w.surface_velocity(Eigen::Vector3d(0.15, 0.0, 1.1)).y(), 1.2);
  // Standing still, nothing moves.
  EXPECT_TRUE(walker_at(0, 0, 0).surface_velocity(Eigen::Vector3d(0.1, 0.0, 0.3)).isZero());
}

TEST(Walkers, PathsKeepToTheFreeFloorAtWalkingSpeed) {
  // GIVEN five walkers planned for 60 s in the cluttered office
  const Scene scene = load_scene(kSource + "/scenes/cluttered_office.yaml");
  const RayCaster caster(scene);
  WalkerConfig config;
  config.count = 5;
  const WalkerPaths paths(scene, caster, config, 60.0, 9);
  ASSERT_EQ(paths.size(), 5u);
  std::vector<WalkerPose> before = paths.at(0.0);
  double walked = 0.0;
  for (double t = 0.1; t <= 60.0; t += 0.1) {
    const std::vector<WalkerPose> now = paths.at(t);
    for (std::size_t w = 0; w < now.size(); ++w) {
      const WalkerPose& p = now[w];
      // THEN each stands on the floor inside the scene, nothing within its body (16 directions) at ankle, knee or
      // chest height
      EXPECT_NEAR(p.feet.z(), 0.0, 1e-3);
      EXPECT_GE(p.feet.x(), scene.bounds_min.x());
      EXPECT_LE(p.feet.x(), scene.bounds_max.x());
      for (double h : {0.1, 0.45, 1.2})
        for (int k = 0; k < 16; ++k) {
          const Eigen::Vector3f dir(static_cast<float>(std::cos(k * M_PI / 8)), static_cast<float>(std::sin(k * M_PI / 8)), 0);
          EXPECT_FALSE(caster.cast((p.feet + Eigen::Vector3d(0, 0, h)).cast<float>(), dir, static_cast<float>(p.radius_m)).hit)
              << "walker " << w << " at t " << t;
        }
      // AND moves at its own speed (within +-20% of 1.2 m/s) or stands
      const double step = (p.feet - before[w].feet).norm() / 0.1;
      EXPECT_LE(step, 1.2 * 1.2 + 1e-6);
      walked += step * 0.1;
    }
    before = now;
  }
  EXPECT_GT(walked, 5 * 60.0 * 0.5) << "they walk most of the time";
  // AND the same seed plans the same paths; another seed others
  const WalkerPaths again(scene, caster, config, 60.0, 9), other(scene, caster, config, 60.0, 10);
  EXPECT_EQ(again.at(31.3)[2].feet, paths.at(31.3)[2].feet);
  EXPECT_NE(other.at(31.3)[2].feet, paths.at(31.3)[2].feet);
}

TEST(Walkers, TheRadarSeesThemWithTheirOwnDopplerAndNotWhatTheyHide) {
  // GIVEN the lab, a still radar at 0.9 m looking along +x, and one person 2.5 m ahead walking towards it
  const Scenario s = load_scenario(kSource + "/scenarios/default_fast.yaml");
  const Scene scene = load_scene(s.scene_file);
  const RayCaster caster(scene);
  const RadarConfig cfg = read_radar_cfg(s.radar_config_file);
  RadarSimConfig rc = s.radar;
  rc.phenomena.false_alarms = false;
  const RadarSimulator radar(scene, caster, cfg, rc, 5);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(1.0, 2.5, 0.9);
  const std::vector<WalkerPose> walking = {walker_at(3.5, 2.5, 1.2, -Eigen::Vector3d::UnitX())};
  const std::vector<WalkerPose> nobody;
  std::size_t actor = 0, hidden_with = 0, hidden_without = 0;
  std::vector<double> torso, legs;  // Doppler of the points on each [m/s]
  for (std::uint64_t k = 0; k < 40; ++k) {
    const RadarFrame with = radar.simulate(0, k, T, Eigen::Vector3d::Zero(), k, nullptr, &walking);
    const RadarFrame without = radar.simulate(0, k, T, Eigen::Vector3d::Zero(), k, nullptr, &nobody);
    for (std::size_t i = 0; i < with.scan.detections.size(); ++i) {
      const RadarDetection& d = with.scan.detections[i];
      if (d.truth->source == SourceKind::kActor) {
        // THEN its points are labelled with its index and lie on its body
        ++actor;
        EXPECT_EQ(d.truth->surface_id, 0);
        const Eigen::Vector3d p_world = T * with.p_true_radar[i];
        EXPECT_NEAR((p_world - walking[0].feet).head<2>().norm(), walking[0].radius_m, 0.01);
        if (p_world.z() > 0.9 && std::abs(p_world.y() - 2.5) < 0.1) torso.push_back(d.doppler_mps);
        if (p_world.z() < 0.8) legs.push_back(d.doppler_mps);
      }
    }
    // AND the wall straight behind it (x > 3.7 within +-3 deg of boresight) is hidden
    auto behind = [](const RadarFrame& f) {
      std::size_t n = 0;
      for (std::size_t i = 0; i < f.scan.detections.size(); ++i) {
        const Eigen::Vector3d& p = f.p_true_radar[i];
        if (f.scan.detections[i].truth->source == SourceKind::kDirect && p.x() > 2.7 && std::abs(p.y()) < 0.05 * p.x() &&
            std::abs(p.z()) < 0.3)
          ++n;
      }
      return n;
    };
    hidden_with += behind(with);
    hidden_without += behind(without);
  }
  EXPECT_GT(actor, 40u);
  // AND the torso approaches at the walk's 1.2 m/s (the still scene's Doppler is zero), within a Doppler bin
  ASSERT_GT(torso.size(), 10u);
  for (double v : torso) EXPECT_NEAR(v, -1.2, 0.3);
  // AND the legs swing about it, one ahead and one behind (micro-Doppler): their spread is a metre a second
  ASSERT_GT(legs.size(), 10u);
  EXPECT_GT(*std::max_element(legs.begin(), legs.end()) - *std::min_element(legs.begin(), legs.end()), 1.0);
  EXPECT_GT(hidden_without, 20u);
  EXPECT_EQ(hidden_with, 0u);
}

}  // namespace
}  // namespace mrio::sim
