// Per-frame latency of the full pipeline (milli-rio variant) on one core, on a ~10 m and a ~100 m run,
// to show the cost does not grow with run length (bounded map), with the revisits and without them.
//   build/bin/bench_pipeline
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>

#include "estimator/lstm_motion.hpp"
#include "estimator/runner.hpp"
#include "sim/scenario.hpp"

namespace {

using namespace mrio;

// The long-loops scenario with its loops repeated: n_loops = 2 gives ~26 m, 8 gives ~100 m.
const Dataset& dataset(int repeats) {
  static std::map<int, Dataset> cache;
  auto it = cache.find(repeats);
  if (it != cache.end()) return it->second;
  sim::Scenario s = sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/l1_lab_long_loops.yaml");
  const auto one_lap = std::vector<sim::MotionSegment>(s.motion.segments.begin(), s.motion.segments.begin() + 4);
  s.motion.segments.clear();
  for (int i = 0; i < repeats; ++i) s.motion.segments.insert(s.motion.segments.end(), one_lap.begin(), one_lap.end());
  return cache.emplace(repeats, sim::simulate(s, 2).dataset).first->second;
}

void BM_PipelineLatency(benchmark::State& state) {
  const Dataset& ds = dataset(static_cast<int>(state.range(0)));
  RunResult r;
  for (auto _ : state) {
    PipelineConfig c = config_for(ds, "milli-rio");
    if (state.range(1) == 0) c.matcher.revisit_radius_m = 0.0;  // the window alone, as before the revisits
    r = run_dataset(ds, c);
    benchmark::DoNotOptimize(r);
  }
  state.counters["path_m"] = ds.groundtruth->path_length();
  state.counters["frames"] = static_cast<double>(r.poses.size());
  state.counters["p50_ms"] = r.latency_p50_ms;
  state.counters["p99_ms"] = r.latency_p99_ms;
  state.counters["max_ms"] = r.latency_max_ms;
  // Late frames only: the last 10% of the run, where a growing map would show.
  std::vector<double> late;
  for (std::size_t i = r.poses.size() * 9 / 10; i < r.poses.size(); ++i) late.push_back(r.poses[i].seconds * 1e3);
  std::sort(late.begin(), late.end());
  if (!late.empty()) state.counters["late_p99_ms"] = late[late.size() * 99 / 100];
}
// 1 lap ~ 12 m, 8 laps ~ 100 m; the second argument 1: archived keyframes near the pose join the map (the
// default; every lap revisits the first), 0: the window of the latest keyframes alone.
BENCHMARK(BM_PipelineLatency)->Args({1, 1})->Args({8, 0})->Args({8, 1})->Unit(benchmark::kMillisecond)->Iterations(1);

// One prediction of the learned motion model (bi-LSTM over 20 IMU samples) at a given size, Eigen on one
// core: the double reference (LstmMotionNet::predict) and the float inference the pipeline runs
// (LstmInference). The weights are random: the cost does not depend on their values.
LstmMotionNet random_net(int H) {
  LstmMotionNet n;
  n.hidden = H;
  for (auto* d : {&n.forward, &n.backward}) {
    d->w_ih = Eigen::MatrixXd::Random(4 * H, 6) * 0.1;
    d->w_hh = Eigen::MatrixXd::Random(4 * H, H) * 0.1;
    d->b = Eigen::VectorXd::Zero(4 * H);
  }
  n.bn_mean = Eigen::VectorXd::Zero(2 * H), n.bn_var = n.bn_gamma = Eigen::VectorXd::Ones(2 * H);
  n.bn_beta = Eigen::VectorXd::Zero(2 * H);
  n.head_w = Eigen::MatrixXd::Random(6, 2 * H + 3), n.head_b = Eigen::VectorXd::Zero(6);
  n.in_mean = Eigen::VectorXd::Zero(6), n.in_std = Eigen::VectorXd::Ones(6);
  n.extra_mean = Eigen::VectorXd::Zero(3), n.extra_std = Eigen::VectorXd::Ones(3);
  n.out_mean = Eigen::VectorXd::Zero(6), n.out_std = Eigen::VectorXd::Ones(6);
  return n;
}

void BM_LstmPredict(benchmark::State& state) {
  const LstmMotionNet n = random_net(static_cast<int>(state.range(0)));
  std::vector<Eigen::VectorXd> w(20, Eigen::VectorXd::Random(6));
  const Eigen::VectorXd v = Eigen::Vector3d(0.5, 0, 0);
  for (auto _ : state) benchmark::DoNotOptimize(n.predict(w, v));
  state.counters["parameters"] = static_cast<double>(n.parameters());
}
BENCHMARK(BM_LstmPredict)->Arg(32)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMicrosecond);

void BM_LstmInference(benchmark::State& state) {
  const LstmMotionNet n = random_net(static_cast<int>(state.range(0)));
  const LstmInference inference(n);
  std::vector<Eigen::VectorXd> w(20, Eigen::VectorXd::Random(6));
  const Eigen::VectorXd v = Eigen::Vector3d(0.5, 0, 0);
  for (auto _ : state) benchmark::DoNotOptimize(inference.predict(w, v));
  state.counters["parameters"] = static_cast<double>(n.parameters());
}
BENCHMARK(BM_LstmInference)->Arg(32)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
