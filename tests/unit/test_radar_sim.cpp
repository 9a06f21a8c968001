// Realism of the simulated radar, one property per test, on the shipped scenarios.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "estimator/cloud_stats.hpp"
#include "estimator/dataset.hpp"
#include "estimator/error.hpp"
#include "sim/scenario.hpp"
#include "tests/support/scenario_cache.hpp"

namespace mrio::sim {
namespace {

namespace fs = std::filesystem;
const std::string kScenarios = std::string(MRIO_SOURCE_DIR) + "/scenarios/";

std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(kScenarios)) {
    if (e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The first `seconds` of a scenario, simulated (the realism properties do not need whole runs).
struct SimRun {
  Scenario scenario;
  SimulationResult result;
  RadarDerived radar;
};
SimRun simulate_head(const std::string& name, double seconds, void (*edit)(Scenario&) = nullptr) {
  SimRun r{load_scenario(kScenarios + name + ".yaml"), {}, {}};
  r.scenario.duration_s = seconds;
  if (edit) edit(r.scenario);
  r.result = simulate(r.scenario, 2);
  r.radar = derive(read_radar_cfg(r.scenario.radar_config_file));
  return r;
}

// The first `seconds` of shipped scenario `name`: the frames a simulation of that length has, taken from the
// whole scenario's simulation, which tests/support/scenario_cache keeps for the regression suite too (a
// scenario without walkers renders its first seconds alike at any length; walkers walk paths drawn for it).
SimRun shipped_head(const std::string& name, double seconds) {
  const std::string file = kScenarios + name + ".yaml";
  SimRun r{load_scenario(file), mrio::test::cached_simulation(file), {}};
  r.radar = derive(read_radar_cfg(r.scenario.radar_config_file));
  const std::size_t frames = std::min(r.result.frames.size(),
                                      static_cast<std::size_t>(std::floor(seconds * r.radar.frame_rate_hz + 1e-9)) + 1);
  r.scenario.duration_s = std::min(r.scenario.duration_s, seconds);
  r.result.frames.resize(frames);
  r.result.dataset.radar.resize(frames);
  return r;
}

bool is_ghost(const RadarDetection& d) {
  return d.truth->source == SourceKind::kMultipath || d.truth->source == SourceKind::kSidelobe;
}

// Every property of a shipped scenario is read on the same first 12 s of its one cached simulation.
constexpr double kShippedHead_s = 12.0;

class ShippedScenario : public ::testing::TestWithParam<std::string> {
 protected:
  static void SetUpTestSuite() {}
};

TEST_P(ShippedScenario, LooksLikeAnAwr1843Cloud) {
  const SimRun run = shipped_head(GetParam(), kShippedHead_s);
  const auto& scans = run.result.dataset.radar;
  ASSERT_GT(scans.size(), 100u);
  double sum = 0, sum_sq = 0;
  std::size_t points = 0, ghosts = 0;
  for (const auto& s : scans) {
    const double n = static_cast<double>(s.detections.size());
    sum += n;
    sum_sq += n * n;
    for (const auto& d : s.detections) {
      ++points;
      ghosts += is_ghost(d) ? 1 : 0;
    }
  }
  const double frames = static_cast<double>(scans.size());
  const double mean = sum / frames, stdev = std::sqrt(sum_sq / frames - mean * mean);
  // Mean points per frame between 15 and 63, varying from frame to frame.
  EXPECT_GE(mean, 15.0);
  EXPECT_LE(mean, 63.0);
  EXPECT_GT(stdev, 1.0);
  // Ghosts (multipath + sidelobe) between 5% and 40% with every phenomenon on.
  const double ghost_fraction = static_cast<double>(ghosts) / static_cast<double>(points);
  EXPECT_GE(ghost_fraction, 0.05);
  EXPECT_LE(ghost_fraction, 0.40);
  RecordProperty("points_per_frame", std::to_string(mean));
  RecordProperty("ghost_fraction", std::to_string(ghost_fraction));
}

TEST_P(ShippedScenario, NoPointOutsideFieldOfViewOrMaxRange) {
  const SimRun run = shipped_head(GetParam(), kShippedHead_s);
  const RadarSummary summary = run.result.dataset.info.radar;
  const RadarConfig cfg = read_radar_cfg(run.scenario.radar_config_file);
  for (const auto& s : run.result.dataset.radar) {
    for (const auto& d : s.detections) {
      const Eigen::Vector3d& p = d.p_radar;
      EXPECT_LE(p.norm(), summary.max_range_m + 1e-9);
      EXPECT_GT(p.x(), 0.0);
      const double az = std::atan2(p.y(), p.x()) * 180 / M_PI;
      const double el = std::atan2(p.z(), p.head<2>().norm()) * 180 / M_PI;
      EXPECT_LE(std::fabs(az), std::min(cfg.aoa_az_max_deg, run.scenario.radar.fov_az_deg / 2) + 1e-6);
      EXPECT_GE(el, cfg.aoa_el_min_deg - 1e-6);
      EXPECT_LE(el, cfg.aoa_el_max_deg + 1e-6);
      EXPECT_LE(std::fabs(d.doppler_mps), run.radar.max_radial_velocity_mps + 1e-9);
    }
  }
}

TEST_P(ShippedScenario, DirectDopplerIsMinusRadarVelocityAlongTheLineOfSight) {
  // The radar's full velocity (body velocity plus omega x lever arm), at each frame's true time.
  const SimRun run = shipped_head(GetParam(), kShippedHead_s);
  const MotionTrajectory motion(run.scenario.motion);
  const Eigen::Isometry3d& T_br = run.scenario.rig.T_body_radar;
  const double period = 1.0 / run.radar.frame_rate_hz;
  std::size_t checked = 0, outside = 0;
  for (const auto& s : run.result.dataset.radar) {
    const MotionState st = motion.state(static_cast<double>(s.frame - 1) * period);
    const Eigen::Vector3d v_world = st.v_world + st.T_world_body.linear() * st.omega_body.cross(T_br.translation());
    const Eigen::Vector3d v_radar = (st.T_world_body.linear() * T_br.linear()).transpose() * v_world;
    for (const auto& d : s.detections) {
      if (d.truth->source != SourceKind::kDirect) continue;
      const double expected = -v_radar.dot(d.p_radar.normalized());
      ++checked;
      if (std::fabs(d.doppler_mps - expected) > run.radar.radial_velocity_resolution_mps) ++outside;
    }
  }
  ASSERT_GT(checked, 500u);
  // The reported direction carries the angle error of a low-SNR point; all but a handful agree.
  EXPECT_LE(static_cast<double>(outside), 0.005 * static_cast<double>(checked)) << outside << " of " << checked;
}

TEST_P(ShippedScenario, DirectRangeWithinOneResolutionAtHighSnr) {
  const SimRun run = shipped_head(GetParam(), kShippedHead_s);
  std::size_t checked = 0;
  for (std::size_t k = 0; k < run.result.frames.size(); ++k) {
    const RadarFrame& f = run.result.frames[k];
    for (std::size_t i = 0; i < f.scan.detections.size(); ++i) {
      const RadarDetection& d = f.scan.detections[i];
      if (d.truth->source != SourceKind::kDirect || d.snr_db < 25.0) continue;
      ++checked;
      EXPECT_LE(std::fabs(d.p_radar.norm() - f.range_true_m[i]), run.radar.range_resolution_m)
          << "frame " << f.scan.frame << " snr " << d.snr_db;
    }
  }
  EXPECT_GT(checked, 100u);
}

TEST_P(ShippedScenario, PositionNoiseGrowsAsSnrFalls) {
  // Angle noise comes from the receiver noise on the antennas, so weak direct points scatter more.
  // Over the first 8 s (the frames an 8 s simulation has; a scenario without walkers renders them alike).
  const SimRun run = shipped_head(GetParam(), kShippedHead_s);
  const double period = 1.0 / run.radar.frame_rate_hz;
  const std::size_t frames = static_cast<std::size_t>(std::floor(8.0 / period + 1e-9)) + 1;
  ASSERT_GT(run.result.frames.size(), frames);
  double err_weak = 0, err_strong = 0;
  int n_weak = 0, n_strong = 0;
  for (std::size_t k = 0; k < frames; ++k) {
    const RadarFrame& f = run.result.frames[k];
    for (std::size_t i = 0; i < f.scan.detections.size(); ++i) {
      const RadarDetection& d = f.scan.detections[i];
      if (d.truth->source != SourceKind::kDirect) continue;
      // Cross-range error: the angle part (range is quantised separately).
      const Eigen::Vector3d u = f.p_true_radar[i].normalized();
      const Eigen::Vector3d e = d.p_radar - f.p_true_radar[i];
      const double cross = (e - e.dot(u) * u).norm();
      if (d.snr_db < 20.0) {
        err_weak += cross;
        ++n_weak;
      } else if (d.snr_db > 30.0) {
        err_strong += cross;
        ++n_strong;
      }
    }
  }
  ASSERT_GT(n_weak, 50);
  ASSERT_GT(n_strong, 50);
  EXPECT_GT(err_weak / n_weak, 1.2 * err_strong / n_strong)
      << "weak " << err_weak / n_weak << " m, strong " << err_strong / n_strong << " m";
}

INSTANTIATE_TEST_SUITE_P(Shipped, ShippedScenario, ::testing::ValuesIn(shipped_scenarios()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(RadarPhenomena, NoGhostsOrNoiseWhenSwitchedOff) {
  const SimRun run = simulate_head("default_fast", 8.0, [](Scenario& s) {
    s.radar.phenomena.multipath = false;
    s.radar.phenomena.sidelobes = false;
    s.radar.phenomena.false_alarms = false;
  });
  std::size_t points = 0;
  for (const auto& s : run.result.dataset.radar) {
    for (const auto& d : s.detections) {
      ++points;
      EXPECT_EQ(d.truth->source, SourceKind::kDirect);
    }
  }
  EXPECT_GT(points, 1000u);
}

TEST(RadarPhenomena, NearFieldReturnsSitUnderHalfAMetreAtZeroDopplerWhateverTheMotion) {
  // GIVEN the lab circle (always moving) with the near field on, and the same run with it off
  const SimRun on = simulate_head("t1_lab_circle", 6.0, [](Scenario& s) { s.radar.phenomena.near_field = true; });
  const SimRun off = simulate_head("t1_lab_circle", 6.0);
  const RadarConfig cfg = read_radar_cfg(on.scenario.radar_config_file);
  std::size_t near = 0, moving_frames = 0;
  for (std::size_t k = 0; k < on.result.dataset.radar.size(); ++k) {
    const auto& scan = on.result.dataset.radar[k];
    bool moving = false;
    for (const auto& d : scan.detections) {
      moving = moving || std::abs(d.doppler_mps) > 0.2;
      if (d.truth->source != SourceKind::kNearField) continue;
      ++near;
      // THEN every near-field point is fixed to the radar: zero Doppler while the platform moves, under
      // half a metre (plus a range bin), and not inside the .cfg's cfarFovCfg range limit (0.25 m)
      EXPECT_EQ(d.doppler_mps, 0.0);
      EXPECT_LT(d.p_radar.norm(), 0.5 + on.radar.range_resolution_m);
      EXPECT_GE(d.p_radar.norm(), cfg.cfar_range_min_m - 1e-9);
      EXPECT_EQ(d.truth->surface_id, -1);
    }
    moving_frames += moving;
  }
  EXPECT_GT(moving_frames, on.result.dataset.radar.size() / 2);
  EXPECT_GT(near, on.result.dataset.radar.size() / 2) << "the near field shows in most frames";
  for (const auto& scan : off.result.dataset.radar)
    for (const auto& d : scan.detections) EXPECT_NE(d.truth->source, SourceKind::kNearField);
  // AND the label survives the dataset files
  const std::string dir = std::string(MRIO_BINARY_DIR) + "/near_field_dataset";
  fs::remove_all(dir);
  write_dataset(dir, on.result.dataset);
  std::size_t back = 0;
  for (const auto& scan : read_dataset(dir).radar)
    for (const auto& d : scan.detections) back += d.truth->source == SourceKind::kNearField;
  EXPECT_EQ(back, near);
}

// Persistence: the share of a frame's points with a point of the next frame within `radius` (radar frame).
double persistence_within(const SimRun& r, double radius) {
  std::size_t kept = 0, total = 0;
  const auto& scans = r.result.dataset.radar;
  for (std::size_t k = 1; k < scans.size(); ++k) {
    for (const auto& d : scans[k - 1].detections) {
      ++total;
      for (const auto& e : scans[k].detections) {
        if ((e.p_radar - d.p_radar).norm() < radius) {
          ++kept;
          break;
        }
      }
    }
  }
  return total ? static_cast<double>(kept) / static_cast<double>(total) : 0.0;
}
// As `mrio stats` defines it (docs/simulator.md): within 0.15 m.
double persistence_15cm(const SimRun& r) { return persistence_within(r, 0.15); }

TEST(RadarPhenomena, WeakPointsComeAndGoOnlyWithFluctuation) {
  // A radar at rest sees the same cloud every frame without fluctuation, and a changing one with it.
  auto still = [](Scenario& s) {
    s.motion.segments = {{MotionSegment::Type::kPause, 0.0, 0.0, 0.0, 3.0}};
    s.motion.vibration = {};
    s.radar.phenomena.false_alarms = false;
  };
  auto still_steady = [](Scenario& s) {
    s.motion.segments = {{MotionSegment::Type::kPause, 0.0, 0.0, 0.0, 3.0}};
    s.motion.vibration = {};
    s.radar.phenomena.false_alarms = false;
    s.radar.phenomena.fluctuation = false;
  };
  // Persistence within 30 cm: angle bins are ~12 cm wide at 4 m.
  auto persistence = [](const SimRun& r) { return persistence_within(r, 0.3); };
  const double steady = persistence(simulate_head("default_fast", 3.0, still_steady));
  const double fluctuating = persistence(simulate_head("default_fast", 3.0, still));
  std::printf("persistence: steady %.3f, fluctuating %.3f\n", steady, fluctuating);
  // Receiver noise alone still flips points at the threshold now and then.
  EXPECT_GT(steady, 0.7);
  EXPECT_LT(fluctuating, steady - 0.1);
}

void stand_still(Scenario& s) {
  s.motion.segments = {{MotionSegment::Type::kPause, 0.0, 0.0, 0.0, 4.0}};
  s.motion.vibration = {};
}

TEST(RadarPhenomena, GeometricSpeckleFreezesAStillCloudAndDecorrelatesAMovingOne) {
  // GIVEN a radar standing still (no vibration) in the lab, with speckle redrawn per frame or tied to the surfaces
  const SimRun per_frame = simulate_head("default_fast", 4.0, [](Scenario& s) { stand_still(s); });
  const SimRun geometric = simulate_head("default_fast", 4.0, [](Scenario& s) {
    stand_still(s);
    s.radar.speckle = Speckle::kGeometric;
  });
  // AND the same radar turning on the spot at 20 deg/s, and driving the default line at 0.5 m/s
  const SimRun turning = simulate_head("default_fast", 4.0, [](Scenario& s) {
    s.motion.segments = {{MotionSegment::Type::kTurn, 0.0, 0.0, 70.0 * M_PI / 180, 0.0, 0.0, 20.0 * M_PI / 180}};
    s.motion.vibration = {};
    s.radar.speckle = Speckle::kGeometric;
  });
  const SimRun driving = simulate_head("default_fast", 3.0, [](Scenario& s) {
    s.motion.vibration = {};
    s.radar.speckle = Speckle::kGeometric;
  });
  const double p_frame = persistence_15cm(per_frame), p_geo = persistence_15cm(geometric);
  std::printf("persistence (0.15 m): still per-frame %.3f, still geometric %.3f, turning %.3f, driving %.3f\n", p_frame,
              p_geo, persistence_15cm(turning), persistence_15cm(driving));
  // THEN standing still the geometric cloud holds (the real chip: 0.74) where the per-frame one flickers
  EXPECT_GT(p_geo, 0.75);
  EXPECT_LT(p_frame, 0.55);
  // AND moving decorrelates it again
  EXPECT_LT(persistence_15cm(driving), p_geo - 0.2);
  // AND the draws are the run's: same seed, same cloud; another seed, another
  const SimRun again = simulate_head("default_fast", 4.0, [](Scenario& s) {
    stand_still(s);
    s.radar.speckle = Speckle::kGeometric;
  });
  ASSERT_EQ(again.result.dataset.radar.size(), geometric.result.dataset.radar.size());
  for (std::size_t k = 0; k < again.result.dataset.radar.size(); ++k) {
    const auto &a = again.result.dataset.radar[k].detections, &b = geometric.result.dataset.radar[k].detections;
    ASSERT_EQ(a.size(), b.size()) << k;
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].p_radar, b[i].p_radar) << k;
  }
}

TEST(RadarPhenomena, ThreeLegMultipathGivesGhostsWhoseDopplerFitsNoDirection) {
  // GIVEN the lab, a radar moving forward and sideways (0.5, 0.5) m/s, with and without the 3-leg paths
  const Scenario s = load_scenario(kScenarios + "default_fast.yaml");
  const Scene scene = load_scene(s.scene_file);
  const RayCaster caster(scene);
  const RadarConfig cfg = read_radar_cfg(s.radar_config_file);
  auto inconsistent_share = [&](bool asymmetric, std::size_t* ghosts) {
    RadarSimConfig rc = s.radar;
    rc.phenomena.false_alarms = false;
    rc.phenomena.sidelobes = false;
    rc.phenomena.asymmetric_multipath = asymmetric;
    const RadarSimulator radar(scene, caster, cfg, rc, 3);
    const Eigen::Vector3d v(0.5, 0.5, 0.0);
    std::size_t off = 0;
    *ghosts = 0;
    for (std::uint64_t k = 0; k < 60; ++k) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = Eigen::Vector3d(1.0 + 0.025 * k, 1.5 + 0.025 * k, 0.7);
      const RadarFrame f = radar.simulate(0, k, T, v, k);
      for (const RadarDetection& d : f.scan.detections) {
        if (d.truth->source != SourceKind::kMultipath) continue;
        ++*ghosts;
        // THEN (with them) more ghosts' Doppler is off what a static point in their direction would give, by
        // more than `mrio stats`' outlier cut (0.2 m/s; the Doppler bin is 0.29 m/s)
        off += std::abs(d.doppler_mps + v.dot(d.p_radar.normalized())) > 0.2;
      }
    }
    return *ghosts ? static_cast<double>(off) / static_cast<double>(*ghosts) : 0.0;
  };
  std::size_t ghosts_on = 0, ghosts_off = 0;
  const double on = inconsistent_share(true, &ghosts_on), off = inconsistent_share(false, &ghosts_off);
  std::printf("multipath ghosts Doppler-inconsistent: %.3f of %zu with 3-leg paths, %.3f of %zu mirror images only\n",
              on, ghosts_on, off, ghosts_off);
  ASSERT_GT(ghosts_off, 50u);
  // (mirror images behave as static points behind the wall: Doppler-consistent). Most 3-leg paths are
  // consistent too at walking speed (the floor bounce's two legs share an azimuth): 4% are not.
  EXPECT_LT(off, 0.01);
  EXPECT_GT(on, 0.02);
  EXPECT_GT(on, 3.0 * off);
  // AND they add ghosts rather than replace the mirror images
  EXPECT_GT(ghosts_on, ghosts_off);
}

TEST(RadarSimTimings, RecordsEveryStageAndChangesNoFrame) {
  // GIVEN the lab with every phenomenon on, each frame simulated with and without a timing record
  const Scenario s = load_scenario(kScenarios + "default_fast.yaml");
  const Scene scene = load_scene(s.scene_file);
  const RayCaster caster(scene);
  RadarSimConfig rc = s.radar;
  rc.phenomena.asymmetric_multipath = true;
  rc.phenomena.near_field = true;
  const RadarSimulator radar(scene, caster, read_radar_cfg(s.radar_config_file), rc, 5);
  RadarSimTimings t;
  long hits = 0;
  for (std::uint64_t k = 0; k < 5; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(1.0 + 0.1 * static_cast<double>(k), 1.5, 0.7);
    const Eigen::Vector3d v(0.4, 0.1, 0.0);
    const RadarFrame timed = radar.simulate(0, k, T, v, k, nullptr, nullptr, &t);
    const RadarFrame plain = radar.simulate(0, k, T, v, k);
    // THEN the frame is the same to the bit
    ASSERT_EQ(timed.scan.detections.size(), plain.scan.detections.size()) << k;
    for (std::size_t i = 0; i < plain.scan.detections.size(); ++i) {
      EXPECT_EQ(timed.scan.detections[i].p_radar, plain.scan.detections[i].p_radar) << k;
      EXPECT_EQ(timed.scan.detections[i].snr_db, plain.scan.detections[i].snr_db) << k;
    }
    hits += static_cast<long>(plain.scan.detections.size());
  }
  // AND every stage that ran took time, and the record counts frames, returns and cells
  EXPECT_EQ(t.frames, 5);
  for (double stage : {t.primary_cast_s, t.primary_s, t.bounce_cast_s, t.bounce_s, t.three_leg_s, t.scatterers_s,
                       t.accumulate_s, t.noise_s, t.detection_s})
    EXPECT_GT(stage, 0.0);
  EXPECT_GT(t.returns, 5 * 4000);  // ~5,000 primary rays a frame, most of them returns
  EXPECT_GT(t.cells, 5 * 100);
  EXPECT_LT(t.cells, t.returns);
  EXPECT_GT(hits, 5 * 10);
}

TEST(RadarSimIsa, TheAvx2PathGivesTheBaselinesBytes) {
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "this CPU has no AVX2: only the baseline path runs here";
  // GIVEN three set-ups that take every branch of the frame code: the lab's BOOST with every phenomenon on
  // (geometric speckle, CFAR false alarms, near field, 3-leg multipath), the same with speckle drawn per frame,
  // and the office with walkers, each along its own trajectory; and the AOP of the bag's realism set-up
  struct Case {
    const char* scenario;
    bool geometric;
  };
  for (const Case& c : {Case{"default_fast", true}, Case{"default_fast", false}, Case{"w1_office_walkers", true},
                        Case{"realism/r1_bag_handheld", true}}) {
    const Scenario s = load_scenario(kScenarios + c.scenario + ".yaml");
    const Scene scene = load_scene(s.scene_file);
    const RayCaster caster(scene);
    const RadarConfig cfg = read_radar_cfg(s.radar_config_file);
    RadarSimConfig rc = s.radar;
    rc.speckle = c.geometric ? Speckle::kGeometric : Speckle::kPerFrame;
    rc.false_alarm_model = FalseAlarmModel::kCfar;
    rc.phenomena.near_field = true;
    rc.phenomena.asymmetric_multipath = true;
    const RadarSimulator avx2(scene, caster, cfg, rc, 11);
    RadarSimulator baseline(scene, caster, cfg, rc, 11);
    baseline.force_baseline_isa(true);
    ASSERT_TRUE(avx2.uses_avx2());
    ASSERT_FALSE(baseline.uses_avx2());
    const MotionTrajectory motion(s.motion);
    const WalkerPaths paths(scene, caster, s.walkers, motion.duration_s(), s.walkers.seed);
    std::size_t points = 0;
    for (std::uint64_t k = 0; k < 12; ++k) {
      const double t = motion.duration_s() * static_cast<double>(k) / 12.0;
      const MotionState st = motion.state(t);
      const Eigen::Isometry3d T = st.T_world_body * s.rig.T_body_radar;
      const Eigen::Vector3d v = T.linear().transpose() * st.v_world;
      const std::vector<WalkerPose> people = paths.at(t);
      ZeroDopplerProfile za, zb;
      const RadarFrame a = avx2.simulate(0, k, T, v, k, &za, &people);
      const RadarFrame b = baseline.simulate(0, k, T, v, k, &zb, &people);
      // WHEN both paths simulate the frame THEN every detection, its truth and the cube's zero-Doppler column
      // are the same to the bit
      ASSERT_EQ(a.scan.detections.size(), b.scan.detections.size()) << c.scenario << " frame " << k;
      for (std::size_t i = 0; i < a.scan.detections.size(); ++i) {
        const RadarDetection &da = a.scan.detections[i], &db = b.scan.detections[i];
        EXPECT_EQ(da.p_radar, db.p_radar) << c.scenario << " frame " << k << " point " << i;
        EXPECT_EQ(da.doppler_mps, db.doppler_mps);
        EXPECT_EQ(da.snr_db, db.snr_db);
        EXPECT_EQ(da.noise_db, db.noise_db);
        EXPECT_EQ(da.truth->source, db.truth->source);
        EXPECT_EQ(da.truth->surface_id, db.truth->surface_id);
        EXPECT_EQ(a.p_true_radar[i], b.p_true_radar[i]);
      }
      EXPECT_EQ(a.secondary_rays, b.secondary_rays);
      EXPECT_EQ(za.range_bin, zb.range_bin);
      EXPECT_EQ(za.antennas, zb.antennas);
      points += a.scan.detections.size();
    }
    EXPECT_GT(points, 12u * 5u) << c.scenario;  // frames with points, not empty ones compared
  }
}

// A copy of the shipped 20 fps .cfg with edited lines (matched by their first words), in the build tree.
std::string edited_cfg(const std::string& name, const std::vector<std::pair<std::string, std::string>>& lines) {
  std::ifstream in(std::string(MRIO_SOURCE_DIR) + "/hardware/configs/awr1843_milli_rio_20fps.cfg");
  const fs::path out = fs::path(MRIO_BINARY_DIR) / (name + ".cfg");
  std::ofstream o(out);
  for (std::string line; std::getline(in, line);) {
    for (const auto& [prefix, replacement] : lines)
      if (line.rfind(prefix, 0) == 0) line = replacement;
    o << line << "\n";
  }
  return out.string();
}

TEST(RadarPhenomena, ReceiverNoiseFalseAlarmsComeAtTheRateTheCfarThresholdAllows) {
  // GIVEN a still radar with receiver-noise false alarms, at the shipped 15 dB thresholds and at 6 and 4 dB
  auto run_at = [](int threshold_db) {
    const std::string cfg = edited_cfg("cfar_" + std::to_string(threshold_db) + "db",
                                       {{"cfarCfg -1 0", "cfarCfg -1 0 2 8 4 3 0 " + std::to_string(threshold_db) + " 1"},
                                        {"cfarCfg -1 1", "cfarCfg -1 1 0 4 2 3 1 " + std::to_string(threshold_db) + " 1"}});
    SimRun r{load_scenario(kScenarios + "default_fast.yaml"), {}, {}};
    r.scenario.duration_s = 4.0;
    r.scenario.radar_config_file = cfg;
    stand_still(r.scenario);
    r.scenario.radar.false_alarm_model = FalseAlarmModel::kCfar;
    r.scenario.radar.max_points = 500;
    r.result = simulate(r.scenario, 2);
    r.radar = derive(read_radar_cfg(cfg));
    return r;
  };
  auto noise_points = [](const SimRun& r, std::size_t* off_zero) {
    std::size_t n = 0;
    for (const auto& scan : r.result.dataset.radar)
      for (const auto& d : scan.detections) {
        if (d.truth->source != SourceKind::kNoise) continue;
        ++n;
        EXPECT_EQ(d.truth->surface_id, -1);
        if (off_zero) *off_zero += std::abs(d.doppler_mps) > 2.5 * r.radar.radial_velocity_resolution_mps;
      }
    return n;
  };
  const SimRun shipped = run_at(15), six = run_at(6), four = run_at(4);
  std::size_t off_zero = 0;
  const std::size_t n15 = noise_points(shipped, nullptr), n6 = noise_points(six, nullptr),
                    n4 = noise_points(four, &off_zero);
  const double frames = static_cast<double>(four.result.dataset.radar.size());
  std::printf("noise points a frame: 15 dB %.3f (cells near it %.3g), 6 dB %.3f (%.3g), 4 dB %.3f (%.3g)\n",
              n15 / frames, shipped.result.noise_candidates_per_frame, n6 / frames,
              six.result.noise_candidates_per_frame, n4 / frames, four.result.noise_candidates_per_frame);
  // THEN at 15 dB receiver noise never crosses (the chip's 0 of 7,896 off zero standing still), while the uniform
  // model puts one a frame anywhere
  EXPECT_EQ(n15, 0u);
  EXPECT_LT(shipped.result.noise_candidates_per_frame, 1e-6);
  // AND lowering the threshold lets noise through, steeply: under one in ten frames at 6 dB, several a frame at 4
  EXPECT_LT(n6 / frames, 0.1);
  EXPECT_GT(n4 / frames, 1.0);
  EXPECT_GT(six.result.noise_candidates_per_frame, 10.0 * shipped.result.noise_candidates_per_frame);
  // AND noise has no Doppler of its own: spread over the bins, most of it off zero though nothing moves
  EXPECT_GT(off_zero, n4 / 2);
}

TEST(RadarPhenomena, PeakGroupingIsPerPassAsEachCfarCfgLineSays) {
  // GIVEN the default drive with the shipped .cfg (peakGroupingEn 1 on both passes), with the range pass's off, and
  // with the Doppler pass's off
  auto run = [](const std::string& cfg) {
    SimRun r{load_scenario(kScenarios + "default_fast.yaml"), {}, {}};
    r.scenario.duration_s = 4.0;
    if (!cfg.empty()) r.scenario.radar_config_file = cfg;
    r.scenario.radar.max_points = 500;
    r.scenario.radar.phenomena.false_alarms = false;  // the uniform model's points pass no CFAR
    r.result = simulate(r.scenario, 2);
    r.radar = derive(read_radar_cfg(r.scenario.radar_config_file));
    return r;
  };
  const SimRun both = run("");
  const SimRun no_range = run(edited_cfg("no_range_grouping", {{"cfarCfg -1 0", "cfarCfg -1 0 2 8 4 3 0 15 0"}}));
  const SimRun no_doppler = run(edited_cfg("no_doppler_grouping", {{"cfarCfg -1 1", "cfarCfg -1 1 0 4 2 3 1 15 0"}}));
  // Points with a partner in the same frame one bin off along one axis and in the same bin along the other.
  auto neighbours = [](const SimRun& r, bool along_range) {
    const double dr = r.radar.range_resolution_m, dv = r.radar.radial_velocity_resolution_mps;
    std::size_t n = 0, all = 0;
    for (const auto& scan : r.result.dataset.radar)
      for (const auto& a : scan.detections) {
        ++all;
        for (const auto& b : scan.detections) {
          const double range_bins = std::abs(a.p_radar.norm() - b.p_radar.norm()) / dr;
          const double doppler_bins = std::abs(a.doppler_mps - b.doppler_mps) / dv;
          const double along = along_range ? range_bins : doppler_bins,
                       across = along_range ? doppler_bins : range_bins;
          if (std::abs(along - 1.0) < 0.25 && across < 0.25) {
            ++n;
            break;
          }
        }
      }
    return static_cast<double>(n) / static_cast<double>(std::max<std::size_t>(all, 1));
  };
  const double both_r = neighbours(both, true), both_d = neighbours(both, false);
  const double off_r = neighbours(no_range, true), off_d = neighbours(no_doppler, false);
  std::printf(
      "points with a neighbour one range bin off: %.3f grouped, %.3f without range grouping; one Doppler bin "
      "off: %.3f grouped, %.3f without Doppler grouping\n",
      both_r, off_r, both_d, off_d);
  // THEN grouped on both passes, no two detections are neighbours along either axis
  EXPECT_EQ(both_r, 0.0);
  EXPECT_EQ(both_d, 0.0);
  // AND without the range pass's grouping, a return split between two range bins is reported in both (the real
  // handheld bag: 0.61 of its points); the Doppler pass still groups
  EXPECT_GT(off_r, 0.2);
  EXPECT_EQ(neighbours(no_range, false), 0.0);
  // AND without the Doppler pass's, returns in neighbouring Doppler bins are reported side by side
  EXPECT_GT(off_d, 0.03);
  EXPECT_EQ(neighbours(no_doppler, true), 0.0);
  // AND the cloud statistics read the range pairs off the data alone, the range step as the .cfg derives it
  Dataset ds = no_range.result.dataset;
  ds.info.radar.range_resolution_m = 0.0;
  const CloudStats stats = compute_cloud_stats(ds);
  EXPECT_TRUE(stats.range_step_inferred);
  EXPECT_NEAR(stats.range_step_m, no_range.radar.range_resolution_m, 1e-4);
  EXPECT_GT(stats.range_pair_share, 0.5 * off_r);
  EXPECT_EQ(compute_cloud_stats(both.result.dataset).range_pair_share, 0.0);
}

TEST(RadarPhenomena, ClutterRemovalTakesOutWhatDoesNotMoveAsTheChipDoes) {
  // GIVEN the .cfg with clutterRemoval on, a still radar with its near field, and the default drive
  const std::string cfg = edited_cfg("clutter_removal", {{"clutterRemoval", "clutterRemoval -1 1"}});
  auto run = [&](bool still, bool removal) {
    SimRun r{load_scenario(kScenarios + "default_fast.yaml"), {}, {}};
    r.scenario.duration_s = 4.0;
    if (removal) r.scenario.radar_config_file = cfg;
    if (still) stand_still(r.scenario);
    r.scenario.radar.phenomena.near_field = true;
    r.scenario.radar.phenomena.false_alarms = false;
    r.result = simulate(r.scenario, 2);
    r.radar = derive(read_radar_cfg(r.scenario.radar_config_file));
    return r;
  };
  auto zero_doppler = [](const SimRun& r, std::size_t* all) {
    std::size_t n = 0;
    for (const auto& scan : r.result.dataset.radar)
      for (const auto& d : scan.detections) ++*all, n += d.doppler_mps == 0.0;
    return n;
  };
  std::size_t still_points = 0, kept_still = 0, moving = 0, moving_kept = 0;
  zero_doppler(run(true, true), &still_points);
  zero_doppler(run(true, false), &kept_still);
  const std::size_t zero_kept = zero_doppler(run(false, false), &moving_kept);
  const std::size_t zero_removed = zero_doppler(run(false, true), &moving);
  std::printf("still: %zu points with removal, %zu without; moving: %zu of %zu at zero Doppler with removal, %zu of %zu "
              "without\n",
              still_points, kept_still, zero_removed, moving, zero_kept, moving_kept);
  // THEN standing still, nothing is left: every return (walls, the near field) is static
  EXPECT_GT(kept_still, 1000u);
  EXPECT_EQ(still_points, 0u);
  // AND moving, the cloud stays but loses what sits at zero Doppler (broadside, and the radar's own near field)
  EXPECT_GT(moving, moving_kept / 2);
  EXPECT_LT(zero_removed * 5, zero_kept);
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Determinism, SameSeedSameBytesAtAnyThreadCountOtherSeedOtherBytes) {
  Scenario s = load_scenario(kScenarios + "default_fast.yaml");
  s.duration_s = 5.0;
  const fs::path base = fs::path(MRIO_BINARY_DIR) / "test_determinism";
  fs::remove_all(base);
  write_dataset((base / "a").string(), simulate(s, 1).dataset);
  write_dataset((base / "b").string(), simulate(s, 2).dataset);
  write_dataset((base / "c").string(), simulate(s, 2, s.seed + 1).dataset);
  for (const char* f : {"dataset.yaml", "imu.csv", "radar_frames.csv", "radar.csv", "groundtruth.tum"}) {
    EXPECT_EQ(read_all(base / "a" / f), read_all(base / "b" / f)) << f;
  }
  EXPECT_NE(read_all(base / "a" / "radar.csv"), read_all(base / "c" / "radar.csv"));
  EXPECT_NE(read_all(base / "a" / "imu.csv"), read_all(base / "c" / "imu.csv"));
}

TEST(Scenario, ResolvedYamlReadsBackToTheSameScenario) {
  for (const char* name :
       {"t3_lab_s_curves", "w1_office_walkers", "generalisation/g7_garage_ramp", "realism/r1_bag_handheld"}) {
    Scenario s = load_scenario(kScenarios + name + ".yaml");
    s.radar.speckle = Speckle::kGeometric;
    s.radar.speckle_cell_m = 0.035;
    s.radar.false_alarm_model = FalseAlarmModel::kCfar;
    const fs::path f = fs::path(MRIO_BINARY_DIR) / "test_resolved.yaml";
    std::ofstream(f) << resolved_yaml(s);
    const Scenario back = load_scenario(f.string());
    EXPECT_EQ(resolved_yaml(back), resolved_yaml(s)) << name;
    EXPECT_EQ(back.motion.segments.size(), s.motion.segments.size());
    for (std::size_t k = 0; k < s.motion.segments.size(); ++k)
      EXPECT_EQ(back.motion.segments[k].grade, s.motion.segments[k].grade) << name << " segment " << k;
    EXPECT_EQ(back.walkers.count, s.walkers.count);
    EXPECT_EQ(back.walkers.seed, s.walkers.seed);
    EXPECT_NEAR(back.walkers.leg_swing_rad, s.walkers.leg_swing_rad, 1e-12);
    EXPECT_EQ(back.radar.speckle, Speckle::kGeometric);
    EXPECT_EQ(back.radar.false_alarm_model, FalseAlarmModel::kCfar);
    EXPECT_EQ(back.radar.array, s.radar.array);
    EXPECT_EQ(back.motion.vibration.start_s, s.motion.vibration.start_s);
    EXPECT_EQ(back.motion.vibration.fade_s, s.motion.vibration.fade_s);
  }
  EXPECT_EQ(load_scenario(kScenarios + "realism/r1_bag_handheld.yaml").radar.array, ArrayBoard::kIwr6843Aop);
}

struct BadScenario {
  const char* name;
  const char* text;
  const char* expected;
};

class ScenarioErrors : public ::testing::TestWithParam<BadScenario> {};

TEST_P(ScenarioErrors, NameFileLineAndKey) {
  const fs::path dir = fs::path(MRIO_SOURCE_DIR) / "scenarios";  // so the relative paths below resolve
  const fs::path f = fs::path(MRIO_BINARY_DIR) / (std::string("bad_scenario_") + GetParam().name + ".yaml");
  std::string text = GetParam().text;
  for (std::string::size_type at; (at = text.find("@S")) != std::string::npos;) text.replace(at, 2, dir.string());
  std::ofstream(f) << text;
  try {
    load_scenario(f.string());
    FAIL() << "accepted " << GetParam().name;
  } catch (const Error& e) {
    const std::string want = f.string() + GetParam().expected;
    EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what() << "\nwanted: " << want;
  }
}

#define HEAD                                                                    \
  "name: bad\nscene: @S/../scenes/mocap_lab.yaml\n"                             \
  "radar_config: @S/../hardware/configs/awr1843_milli_rio_20fps.cfg\n"          \
  "rig: {T_body_radar: {translation: [0, 0, 0], rotation_xyzw: [0, 0, 0, 1]}, " \
  "T_body_imu: {translation: [0, 0, 0], rotation_xyzw: [0, 0, 0, 1]}}\n"

INSTANTIATE_TEST_SUITE_P(
    Cases, ScenarioErrors,
    ::testing::Values(
        BadScenario{"no_trajectory", HEAD, ":1: 'trajectory': missing required key"},
        BadScenario{"segment_type", HEAD "trajectory: {start: [1, 1], segments: [{type: hop}]}\n",
                    ":5: 'trajectory.segments[0].type': unknown segment type 'hop'"},
        BadScenario{"grade",
                    HEAD "trajectory:\n  start: [1, 1]\n  segments:\n    - {type: straight, length: 2, grade: 0.5}\n",
                    ":8: 'trajectory.segments[0].grade': must be within -0.3..0.3"},
        BadScenario{"array",
                    HEAD
                    "trajectory: {start: [1, 1], segments: [{type: straight, length: 1}]}\nradar: {array: boost}\n",
                    ":6: 'radar.array': 'boost' is not one of awr1843boost, iwr6843aop"},
        BadScenario{"vibration_end",
                    HEAD "trajectory:\n  start: [1, 1]\n  segments: [{type: straight, length: 1}]\n"
                         "  vibration: {roll_pitch_deg: 1, start: 2, end: 2.5, fade: 1}\n",
                    ":8: 'trajectory.vibration.end': must be 0 (to the end) or at least start + 2 fade"},
        BadScenario{"grade_on_a_turn",
                    HEAD "trajectory:\n  start: [1, 1]\n  segments:\n    - {type: turn, angle_deg: 90, grade: 0.1}\n",
                    ":8: 'trajectory.segments[0].grade': unknown key"},
        BadScenario{"arc_radius",
                    HEAD "trajectory:\n  start: [1, 1]\n  segments:\n    - {type: arc, radius: -1, angle_deg: 90}\n",
                    ":8: 'trajectory.segments[0].radius': must be > 0"},
        BadScenario{"unknown_key",
                    HEAD "trajectory: {start: [1, 1], segments: [{type: pause, duration: 1}]}\nrader: {}\n",
                    ":6: 'rader': unknown key"},
        BadScenario{
            "phenomena",
            HEAD "trajectory: {start: [1, 1], segments: [{type: pause, duration: 1}]}\nphenomena: {multipath: maybe}\n",
            ":6: 'phenomena.multipath': expected true or false"},
        BadScenario{"speckle",
                    HEAD
                    "trajectory: {start: [1, 1], segments: [{type: pause, duration: 1}]}\nradar: {speckle: swirl}\n",
                    ":6: 'radar.speckle': 'swirl' is not one of per_frame, geometric"},
        BadScenario{"false_alarm_model",
                    HEAD
                    "trajectory: {start: [1, 1], segments: [{type: pause, duration: 1}]}\nradar: {false_alarm_model: "
                    "thermal}\n",
                    ":6: 'radar.false_alarm_model': 'thermal' is not one of uniform, cfar"},
        BadScenario{"walkers",
                    HEAD "trajectory: {start: [1, 1], segments: [{type: pause, duration: 1}]}\nwalkers: {count: 3, "
                         "speed: 0}\n",
                    ":6: 'walkers.speed': must be > 0"},
        BadScenario{"walkers_count",
                    HEAD "trajectory: {start: [1, 1], segments: [{type: pause, duration: 1}]}\nwalkers: {speed: 1}\n",
                    ":6: 'walkers.count': missing required key"},
        BadScenario{"speckle_cell",
                    HEAD
                    "trajectory: {start: [1, 1], segments: [{type: pause, duration: 1}]}\nradar: {speckle_cell: 0}\n",
                    ":6: 'radar.speckle_cell': must be in 0.001..1 m"},
        BadScenario{"max_points",
                    HEAD
                    "trajectory: {start: [1, 1], segments: [{type: pause, duration: 1}]}\nradar: {max_points: 900}\n",
                    ":6: 'radar.max_points': must be in 1..500"},
        BadScenario{"missing_scene",
                    "name: bad\nscene: nowhere.yaml\nradar_config: @S/../hardware/configs/awr1843_milli_rio_20fps.cfg\n"
                    "rig: {T_body_radar: {translation: [0, 0, 0], rotation_xyzw: [0, 0, 0, 1]}, "
                    "T_body_imu: {translation: [0, 0, 0], rotation_xyzw: [0, 0, 0, 1]}}\n"
                    "trajectory: {start: [1, 1], segments: [{type: pause, duration: 1}]}\n",
                    ": referenced file"},
        BadScenario{"quaternion",
                    "name: bad\nscene: @S/../scenes/mocap_lab.yaml\n"
                    "radar_config: @S/../hardware/configs/awr1843_milli_rio_20fps.cfg\n"
                    "rig:\n  T_body_radar: {translation: [0, 0, 0], rotation_xyzw: [0, 0, 0, 2]}\n"
                    "  T_body_imu: {translation: [0, 0, 0], rotation_xyzw: [0, 0, 0, 1]}\n"
                    "trajectory: {start: [1, 1], segments: [{type: pause, duration: 1}]}\n",
                    ":5: 'rig.T_body_radar.rotation_xyzw': quaternion norm 2 is not 1"}),
    [](const ::testing::TestParamInfo<BadScenario>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace mrio::sim
