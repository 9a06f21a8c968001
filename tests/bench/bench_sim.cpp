// Simulator speed on one core: radar frames per second in the lab scene, and what bounds it (each stage's
// milliseconds a frame, from RadarSimTimings; Embree's rate on the primary fan).
//   build/bin/bench_sim [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "estimator/radar_config.hpp"
#include "sim/radar_sim.hpp"
#include "sim/raycaster.hpp"
#include "sim/scenario.hpp"
#include "sim/scene.hpp"

namespace {

using namespace mrio;
using namespace mrio::sim;

struct Lab {
  Scenario scenario = load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/default_fast.yaml");
  Scene scene = load_scene(scenario.scene_file);
  RadarConfig cfg = read_radar_cfg(scenario.radar_config_file);
  RayCaster caster{scene};
  MotionTrajectory motion{scenario.motion};
};

Lab& lab() {
  static Lab l;
  return l;
}

// `baseline`: the frame code for the baseline x86-64, where the CPU would take its AVX2 path (the same bytes).
void run_frames(benchmark::State& state, const RadarSimConfig& rc, bool baseline = false) {
  Lab& l = lab();
  RadarSimulator radar(l.scene, l.caster, l.cfg, rc, 1);
  radar.force_baseline_isa(baseline);
  state.counters["avx2"] = radar.uses_avx2() ? 1 : 0;
  const double period = 0.05;
  const int n = static_cast<int>(l.motion.duration_s() / period);
  std::int64_t k = 0, points = 0, secondary = 0;
  RadarSimTimings t;
  for (auto _ : state) {
    const int i = static_cast<int>(k % n);
    const MotionState st = l.motion.state(i * period);
    const Eigen::Isometry3d T_wr = st.T_world_body * l.scenario.rig.T_body_radar;
    const Eigen::Vector3d v = T_wr.linear().transpose() * st.v_world;
    const RadarFrame f = radar.simulate(0, static_cast<std::uint64_t>(i + 1), T_wr, v, static_cast<std::uint64_t>(k),
                                        nullptr, nullptr, &t);
    points += static_cast<std::int64_t>(f.scan.detections.size());
    secondary += f.secondary_rays;
    benchmark::DoNotOptimize(f);
    ++k;
  }
  state.SetItemsProcessed(k);
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(k), benchmark::Counter::kIsRate);
  state.counters["realtime_x"] = benchmark::Counter(static_cast<double>(k) * period, benchmark::Counter::kIsRate);
  state.counters["rays_per_frame"] = radar.rays_per_frame();
  state.counters["points_per_frame"] = static_cast<double>(points) / static_cast<double>(k);
  state.counters["secondary_rays_per_frame"] = static_cast<double>(secondary) / static_cast<double>(k);
  // What bounds it: each stage's share of a frame, and how fast Embree takes the primary fan.
  const double per = 1e3 / std::max(t.frames, 1);
  state.counters["ms_fan_cast"] = t.primary_cast_s * per;
  state.counters["ms_primary"] = t.primary_s * per;
  state.counters["ms_bounce_cast"] = t.bounce_cast_s * per;
  state.counters["ms_bounce"] = t.bounce_s * per;
  state.counters["ms_three_leg"] = t.three_leg_s * per;
  state.counters["ms_scatterers"] = t.scatterers_s * per;
  state.counters["ms_accumulate"] = t.accumulate_s * per;
  state.counters["ms_noise"] = t.noise_s * per;
  state.counters["ms_detection"] = t.detection_s * per;
  state.counters["ms_staged"] = t.total_s() * per;  // the stages' sum: near 1000 / frames_per_s
  state.counters["returns_per_frame"] = static_cast<double>(t.returns) / std::max(t.frames, 1);
  state.counters["cells_per_frame"] = static_cast<double>(t.cells) / std::max(t.frames, 1);
  state.counters["fan_Mrays_per_s"] = radar.rays_per_frame() * t.frames * 1e-6 / std::max(t.primary_cast_s, 1e-12);
}

void BM_RadarFrame_Lab(benchmark::State& state) {
  run_frames(state, lab().scenario.radar);
}
BENCHMARK(BM_RadarFrame_Lab)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_RadarFrame_Lab_NoMultipath(benchmark::State& state) {
  RadarSimConfig rc = lab().scenario.radar;
  rc.phenomena.multipath = false;
  run_frames(state, rc);
}
BENCHMARK(BM_RadarFrame_Lab_NoMultipath)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_RadarFrame_Lab_GeometricSpeckle(benchmark::State& state) {
  RadarSimConfig rc = lab().scenario.radar;
  rc.speckle = Speckle::kGeometric;
  run_frames(state, rc);
}
BENCHMARK(BM_RadarFrame_Lab_GeometricSpeckle)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_RadarFrame_Lab_AsymmetricMultipath(benchmark::State& state) {
  RadarSimConfig rc = lab().scenario.radar;
  rc.phenomena.asymmetric_multipath = true;
  run_frames(state, rc);
}
BENCHMARK(BM_RadarFrame_Lab_AsymmetricMultipath)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Every phenomenon on, in its most realistic model: geometric speckle, receiver-noise false alarms at the
// .cfg's CFAR (15 dB: about no candidate cells), the near field, the 3-leg multipath paths.
RadarSimConfig all_realistic() {
  RadarSimConfig rc = lab().scenario.radar;
  rc.speckle = Speckle::kGeometric;
  rc.false_alarm_model = FalseAlarmModel::kCfar;
  rc.phenomena.near_field = true;
  rc.phenomena.asymmetric_multipath = true;
  return rc;
}
void BM_RadarFrame_Lab_AllRealistic(benchmark::State& state) {
  run_frames(state, all_realistic());
}
BENCHMARK(BM_RadarFrame_Lab_AllRealistic)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The same on the baseline x86-64's code path: what the AVX2 path gains, measured in one run.
void BM_RadarFrame_Lab_AllRealistic_Baseline(benchmark::State& state) {
  run_frames(state, all_realistic(), true);
}
BENCHMARK(BM_RadarFrame_Lab_AllRealistic_Baseline)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The same on the 1.2 x 2.4 deg ray grid a sweep may choose (radar.ray_step_*): 2% fewer points and +0.6 dB of
// SNR in the lab, no change in the offices (docs/simulator.md).
void BM_RadarFrame_Lab_AllRealistic_Grid12x24(benchmark::State& state) {
  RadarSimConfig rc = all_realistic();
  rc.ray_step_az_deg = 1.2;
  rc.ray_step_el_deg = 2.4;
  run_frames(state, rc);
}
BENCHMARK(BM_RadarFrame_Lab_AllRealistic_Grid12x24)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Raw Embree throughput on this machine: one fan of primary rays of the default radar setup.
void BM_EmbreeFan_Lab(benchmark::State& state) {
  Lab& l = lab();
  std::vector<Eigen::Vector3f> dirs;
  for (double el = -19.5; el < 20; el += 1.0)
    for (double az = -59.75; az < 60; az += 0.5)
      dirs.emplace_back(std::cos(el * M_PI / 180) * std::cos(az * M_PI / 180),
                        std::cos(el * M_PI / 180) * std::sin(az * M_PI / 180), std::sin(el * M_PI / 180));
  std::vector<RayHit> hits(dirs.size());
  std::int64_t rays = 0;
  for (auto _ : state) {
    l.caster.cast_fan(Eigen::Vector3f(2.0f, 2.0f, 0.7f), dirs.data(), static_cast<int>(dirs.size()), 25.0f,
                      hits.data());
    benchmark::DoNotOptimize(hits.data());
    rays += static_cast<std::int64_t>(dirs.size());
  }
  state.counters["Mrays_per_s"] = benchmark::Counter(static_cast<double>(rays) * 1e-6, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EmbreeFan_Lab)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
