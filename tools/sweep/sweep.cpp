#include "tools/sweep/sweep.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <mutex>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "estimator/detail/yaml_reader.hpp"
#include "estimator/error.hpp"
#include "estimator/runner.hpp"
#include "estimator/text_io.hpp"
#include "tools/progress/progress.hpp"
#include "tools/sweep/dataset_cache.hpp"
#include "sim/rng.hpp"
#include "sim/scenario.hpp"

namespace mrio::sweep {

namespace fs = std::filesystem;

namespace {

std::string number(double v) {
  // 12 significant digits: grid points read as typed (0.9, not 0.9000000000000001), still exact in the CSV.
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

/// "a.b: v" as nested YAML.
std::string override_yaml(const std::string& path, const std::string& value) {
  const auto dot = path.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == path.size())
    throw Error("sweep: parameter '" + path + "' is not a config path 'section.key'");
  return path.substr(0, dot) + ":\n  " + path.substr(dot + 1) + ": " + value + "\n";
}

/// The value of `path` in the resolved config YAML (what a default cell ran with).
std::string effective_value(const PipelineConfig& c, const std::string& path) {
  const YAML::Node root = YAML::Load(pipeline_config_yaml(c));
  const auto dot = path.find('.');
  const YAML::Node n = root[path.substr(0, dot)][path.substr(dot + 1)];
  return n && n.IsScalar() ? n.Scalar() : "?";
}

const std::vector<std::string> kMetricColumns = {
    "precision",        "recall",           "f1",        "ghost_fraction", "matches_per_frame",
    "ate_trans_rmse_m", "ate_rot_rmse_deg", "drift_pct", "frames",         "runtime_s"};

std::string scenario_name(const std::string& path) {
  return fs::path(path).stem().string();
}

/// The spec's base config on top of `defaults` (a dataset's, in a cell: its rig and IMU noise come first,
/// so that the spec and the setting override them).
PipelineConfig base_config(const Spec& spec, const PipelineConfig& defaults = {}) {
  return spec.config.empty() ? defaults : read_pipeline_config(spec.config, defaults);
}

}  // namespace

Spec read_spec(const std::string& path) {
  detail::YamlReader y(path);
  const YAML::Node& root = y.root();
  Spec s;
  s.file = path;
  const fs::path dir = fs::path(path).parent_path();
  auto resolve = [&](const std::string& p) {
    return fs::path(p).is_absolute() ? p : (dir / p).lexically_normal().string();
  };
  y.check_keys(root, "",
               {"scenarios", "seeds", "variant", "sampling", "samples", "sampler_seed", "parameters", "config"});
  if (YAML::Node sc = y.child(root, "scenarios", "", true)) {
    if (!sc.IsSequence() || sc.size() == 0) y.error(sc, "scenarios", "expected a non-empty list of scenario files");
    for (const auto& n : sc.IsSequence() ? sc : YAML::Node(YAML::NodeType::Sequence)) {
      if (!n.IsScalar()) {
        y.error(n, "scenarios", "expected a scenario file name");
        continue;
      }
      const std::string p = resolve(n.Scalar());
      std::error_code ec;  // a name the OS refuses (too long) is a missing file, not a filesystem_error
      if (!fs::exists(p, ec)) y.error(n, "scenarios", "no such scenario file '" + p + "'");
      s.scenarios.push_back(p);
    }
  }
  if (YAML::Node sd = y.child(root, "seeds", "", false)) {
    if (!sd.IsSequence()) y.error(sd, "seeds", "expected a list of integers");
    for (const auto& n : sd.IsSequence() ? sd : YAML::Node(YAML::NodeType::Sequence)) {
      try {
        s.seeds.push_back(n.as<std::uint64_t>());
      } catch (const YAML::Exception&) {
        y.error(n, "seeds", (n.IsScalar() ? "'" + n.Scalar() + "'" : std::string("a list or mapping")) +
                                " is not a non-negative integer");
      }
    }
  }
  if (s.seeds.empty()) s.seeds = {0};  // 0: each scenario's own seed
  s.variant = y.get_string(root, "variant", "", s.variant);
  const std::string sampling = y.get_string(root, "sampling", "", "grid");
  if (sampling == "grid") {
    s.sampling = Sampling::kGrid;
  } else if (sampling == "random") {
    s.sampling = Sampling::kRandom;
  } else if (sampling == "lhs") {
    s.sampling = Sampling::kLatinHypercube;
  } else {
    y.error(detail::YamlReader::at(root, "sampling"), "sampling", "'" + sampling + "' is not one of grid, random, lhs");
  }
  const long long samples = y.get_int(root, "samples", "", 0, s.sampling != Sampling::kGrid);
  if (s.sampling != Sampling::kGrid && samples <= 0)
    y.error(detail::YamlReader::at(root, "samples"), "samples", "must be positive");
  if (samples > static_cast<long long>(kMaxSettings))
    y.error(detail::YamlReader::at(root, "samples"), "samples", "more than " + std::to_string(kMaxSettings));
  s.samples = static_cast<int>(std::clamp(samples, 0LL, static_cast<long long>(kMaxSettings)));
  s.sampler_seed = static_cast<std::uint64_t>(y.get_int(root, "sampler_seed", "", 1));
  const std::string cfg = y.get_string(root, "config", "", "");
  if (!cfg.empty()) s.config = resolve(cfg);
  if (YAML::Node ps = y.child(root, "parameters", "", true)) {
    if (!ps.IsMap() || ps.size() == 0) y.error(ps, "parameters", "expected a map of config paths to values or ranges");
    for (const auto& kv : ps.IsMap() ? ps : YAML::Node(YAML::NodeType::Map)) {
      Parameter p;
      const auto name = y.key_name(kv.first, "parameters");
      if (!name) continue;
      p.path = *name;
      const std::string where = "parameters." + p.path;
      const YAML::Node v = kv.second;
      if (v.IsSequence()) {
        for (const auto& e : v) {
          if (!e.IsScalar()) y.error(e, where, "expected a value, not a list or mapping");
          p.values.push_back(e.Scalar());
        }
        if (p.values.empty()) y.error(v, where, "empty list of values");
        if (p.values.size() > kMaxValuesPerParameter)
          y.error(v, where, "more than " + std::to_string(kMaxValuesPerParameter) + " values");
      } else if (v.IsMap()) {
        y.check_keys(v, where, {"min", "max", "steps"});
        p.is_range = true;
        p.min = y.get_double(v, "min", where, 0.0, true);
        p.max = y.get_double(v, "max", where, 0.0, true);
        p.steps = static_cast<int>(y.get_int(v, "steps", where, 0, s.sampling == Sampling::kGrid));
        if (y.ok() && p.max < p.min) y.error(v, where, "max is below min");
        if (y.ok() && s.sampling == Sampling::kGrid && p.steps < 1) y.error(v, where, "a grid range needs steps >= 1");
        if (p.steps > static_cast<int>(kMaxValuesPerParameter)) {
          y.error(v, where, "more than " + std::to_string(kMaxValuesPerParameter) + " steps");
          p.steps = 0;
        }
        if (p.steps >= 1) {
          for (int i = 0; i < p.steps; ++i)
            p.values.push_back(number(p.steps == 1 ? p.min : p.min + (p.max - p.min) * i / (p.steps - 1)));
        }
      } else {
        y.error(v, where, "expected a list of values or {min, max, steps}");
      }
      s.parameters.push_back(std::move(p));
    }
    if (s.sampling == Sampling::kGrid) {
      std::size_t grid = 1;  // saturating product of the value counts
      for (const auto& p : s.parameters) grid = p.values.empty() ? grid : std::min(grid * p.values.size(), kMaxSettings + 1);
      if (grid > kMaxSettings)
        y.error(ps, "parameters", "the grid has more than " + std::to_string(kMaxSettings) + " settings");
    }
  }
  y.finish();
  // Every path must be a real config key: try each value once now rather than fail mid-sweep.
  const PipelineConfig base = base_config(s);
  for (const auto& p : s.parameters) {
    const std::string v = p.values.empty() ? number(p.min) : p.values.front();
    try {
      read_pipeline_config_text(override_yaml(p.path, v), path + " (parameter " + p.path + ")", base);
    } catch (const Error& e) {
      throw Error(path + ": parameter '" + p.path + "' is not a pipeline config path or value: " + e.what());
    }
  }
  return s;
}

std::vector<Setting> settings(const Spec& spec) {
  std::vector<Setting> out = {Setting{}};  // the default
  const auto& ps = spec.parameters;
  if (spec.sampling == Sampling::kGrid) {
    std::vector<std::size_t> idx(ps.size(), 0);
    while (true) {
      Setting s;
      for (std::size_t k = 0; k < ps.size(); ++k) s.emplace_back(ps[k].path, ps[k].values[idx[k]]);
      out.push_back(std::move(s));
      std::size_t k = ps.size();
      while (k > 0) {
        --k;
        if (++idx[k] < ps[k].values.size()) break;
        idx[k] = 0;
        if (k == 0) return out;
      }
      if (ps.empty()) return out;
    }
  }
  sim::Rng rng(spec.sampler_seed);
  const auto n = static_cast<std::size_t>(spec.samples);
  // Latin hypercube: each parameter's range cut into n strata, one draw per stratum, strata shuffled.
  std::vector<std::vector<std::size_t>> strata(ps.size());
  for (auto& st : strata) {
    st.resize(n);
    std::iota(st.begin(), st.end(), 0);
    for (std::size_t i = n; i > 1; --i) std::swap(st[i - 1], st[rng.next() % i]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    Setting s;
    for (std::size_t k = 0; k < ps.size(); ++k) {
      const double u = spec.sampling == Sampling::kLatinHypercube
                           ? (static_cast<double>(strata[k][i]) + rng.uniform()) / static_cast<double>(n)
                           : rng.uniform();
      if (ps[k].is_range) {
        s.emplace_back(ps[k].path, number(ps[k].min + u * (ps[k].max - ps[k].min)));
      } else {
        const auto j = std::min(ps[k].values.size() - 1, static_cast<std::size_t>(u * ps[k].values.size()));
        s.emplace_back(ps[k].path, ps[k].values[j]);
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<Cell> cells(const Spec& spec, std::size_t n_settings) {
  std::vector<Cell> out;
  for (std::size_t st = 0; st < n_settings; ++st)
    for (std::size_t sc = 0; sc < spec.scenarios.size(); ++sc)
      for (std::uint64_t seed : spec.seeds) out.push_back({out.size(), st, sc, seed});
  return out;
}

PipelineConfig apply_setting(const PipelineConfig& base, const Setting& setting) {
  PipelineConfig c = base;  // one override at a time: two paths may share a section
  for (const auto& [path, value] : setting)
    c = read_pipeline_config_text(override_yaml(path, value), "setting " + path, c);
  return c;
}

std::string spec_fingerprint(const Spec& spec, const std::vector<Setting>& sets) {
  std::string text = spec.variant + "\n" + pipeline_config_yaml(base_config(spec));
  for (const auto& sc : spec.scenarios) text += sim::resolved_yaml(sim::load_scenario(sc)) + "\n";
  for (auto s : spec.seeds) text += std::to_string(s) + ",";
  for (const auto& st : sets) {
    for (const auto& [p, v] : st) text += p + "=" + v + ";";
    text += "\n";
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a64(text)));
  return buf;
}

std::string setting_value(const Spec& spec, const std::vector<Setting>& sets, std::size_t index,
                          const std::string& path) {
  if (index < sets.size()) {
    for (const auto& [p, v] : sets[index])
      if (p == path) return v;
  }
  return effective_value(base_config(spec), path);
}

std::string columns(const Spec& spec) {
  std::string c = "cell_id,setting,scenario,seed";
  for (const auto& p : spec.parameters) c += "," + p.path;
  for (const auto& m : kMetricColumns) c += "," + m;
  return c;
}

namespace {

std::string format_row(const CellResult& r, const Spec& spec, const Setting& setting, const PipelineConfig& cfg) {
  std::string row = std::to_string(r.cell.id) + "," + std::to_string(r.cell.setting) + "," +
                    scenario_name(spec.scenarios[r.cell.scenario]) + "," + std::to_string(r.cell.seed);
  for (const auto& p : spec.parameters) {
    std::string v;
    for (const auto& [path, value] : setting)
      if (path == p.path) v = value;
    row.push_back(',');
    row += v.empty() ? effective_value(cfg, p.path) : v;
  }
  for (double m : {r.precision, r.recall, r.f1, r.ghost_fraction, r.matches_per_frame, r.ate_trans_rmse_m,
                   r.ate_rot_rmse_deg, r.drift_pct}) {
    row.push_back(',');
    append_double(row, m);
  }
  row.push_back(',');
  row += std::to_string(r.frames);
  row.push_back(',');
  append_double(row, r.runtime_s);
  return row;
}

/// The row without its last column (runtime): what must agree between two runs of one cell.
std::string_view without_runtime(const std::string& row) {
  return std::string_view(row).substr(0, row.rfind(','));
}

}  // namespace

CellsFile read_cells(const std::string& path) {
  const std::string text = read_text_file(path);
  CellsFile out;
  const auto lines = split(text, '\n');
  const bool torn = !text.empty() && text.back() != '\n';
  if (lines.size() < 2 || lines[0].rfind("# mrio sweep fingerprint=", 0) != 0)
    throw ParseError(path, 1, "not a sweep cells file (expected '# mrio sweep fingerprint=...')");
  out.fingerprint = std::string(trim(lines[0].substr(25)));
  out.columns = std::string(lines[1]);
  const std::size_t ncols = split(out.columns, ',').size();
  const std::size_t n_metrics = kMetricColumns.size();
  if (ncols < 2 + n_metrics)  // cell_id, setting, ..., the metrics
    throw ParseError(path, 2,
                     "header has " + std::to_string(ncols) + " columns, a cells file has at least " +
                         std::to_string(2 + n_metrics) + " (cell_id, setting, ..., " + kMetricColumns.back() + ")");
  for (std::size_t i = 2; i < lines.size(); ++i) {
    if (trim(lines[i]).empty()) continue;
    if (torn && i + 1 == lines.size()) break;  // cut mid-write: that cell is simply run again
    const auto fields = split(lines[i], ',');
    const auto line = static_cast<std::int64_t>(i + 1);
    if (fields.size() != ncols)
      throw ParseError(path, line,
                       "expected " + std::to_string(ncols) + " fields, found " + std::to_string(fields.size()));
    CellResult r;
    std::int64_t id = 0, setting = 0, frames = 0;
    if (to_int64(fields[0], id) != NumberError::kNone || to_int64(fields[1], setting) != NumberError::kNone || id < 0 ||
        setting < 0)
      throw ParseError(path, line, "cell_id and setting must be non-negative integers");
    r.cell.id = static_cast<std::size_t>(id);
    r.cell.setting = static_cast<std::size_t>(setting);
    double m[8];
    const std::size_t first = ncols - n_metrics;
    for (int k = 0; k < 8; ++k) {
      if (to_double(fields[first + k], m[k]) != NumberError::kNone)
        throw ParseError(
            path, line, "column '" + kMetricColumns[k] + "': '" + std::string(fields[first + k]) + "' is not a number");
    }
    if (to_int64(fields[first + 8], frames) != NumberError::kNone ||
        to_double(fields[first + 9], r.runtime_s) != NumberError::kNone)
      throw ParseError(path, line, "frames / runtime_s not numbers");
    r.precision = m[0], r.recall = m[1], r.f1 = m[2], r.ghost_fraction = m[3], r.matches_per_frame = m[4];
    r.ate_trans_rmse_m = m[5], r.ate_rot_rmse_deg = m[6], r.drift_pct = m[7];
    r.frames = static_cast<std::size_t>(frames);
    r.row = std::string(lines[i]);
    out.rows.push_back(std::move(r));
  }
  return out;
}

void write_cells(const std::string& path, const CellsFile& file) {
  std::vector<const CellResult*> rows;
  for (const auto& r : file.rows) rows.push_back(&r);
  std::sort(rows.begin(), rows.end(), [](auto* a, auto* b) { return a->cell.id < b->cell.id; });
  std::string text = "# mrio sweep fingerprint=" + file.fingerprint + "\n" + file.columns + "\n";
  for (const auto* r : rows) text += r->row + "\n";
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!(f << text)) throw Error(path + ": cannot write");
}

CellsFile merge(const std::vector<std::string>& files) {
  if (files.empty()) throw Error("sweep-merge: no cells files given");
  CellsFile out;
  std::map<std::size_t, CellResult> by_id;
  for (const auto& path : files) {
    CellsFile f = read_cells(path);
    if (out.fingerprint.empty()) {
      out.fingerprint = f.fingerprint;
      out.columns = f.columns;
    } else if (f.fingerprint != out.fingerprint) {
      throw Error(path + ": fingerprint " + f.fingerprint + " is not the " + out.fingerprint + " of " + files.front() +
                  " (another spec or another version of the scenarios)");
    }
    for (auto& r : f.rows) {
      auto [it, fresh] = by_id.emplace(r.cell.id, r);
      if (!fresh && without_runtime(it->second.row) != without_runtime(r.row))
        throw Error(path + ": cell " + std::to_string(r.cell.id) + " differs from the same cell in an earlier file");
    }
  }
  for (auto& [id, r] : by_id) out.rows.push_back(std::move(r));
  return out;
}

std::vector<CellResult> run(const Spec& spec, const std::string& out_dir, const RunOptions& opt,
                            DatasetCounts* counts) {
  if (opt.shard_count < 1 || opt.shard_index < 0 || opt.shard_index >= opt.shard_count)
    throw Error("sweep: shard " + std::to_string(opt.shard_index + 1) + "/" + std::to_string(opt.shard_count) +
                " is not one of 1/N..N/N");
  fs::create_directories(out_dir);
  const std::vector<Setting> sets = settings(spec);
  const std::vector<Cell> all = cells(spec, sets.size());
  const std::string fp = spec_fingerprint(spec, sets);
  const std::string path = (fs::path(out_dir) / "cells.csv").string();
  CellsFile file{fp, columns(spec), {}};
  if (fs::exists(path)) {
    CellsFile old = read_cells(path);
    if (old.fingerprint != fp)
      throw Error(path + ": written by another spec (fingerprint " + old.fingerprint + ", this one " + fp +
                  "); use another --out or remove it");
    file.rows = std::move(old.rows);
  }
  write_cells(path, file);  // drops a torn last line before appending
  std::set<std::size_t> done;
  for (const auto& r : file.rows) done.insert(r.cell.id);
  std::vector<Cell> todo;
  for (const auto& c : all) {
    if (static_cast<int>(c.id % static_cast<std::size_t>(opt.shard_count)) == opt.shard_index && !done.count(c.id))
      todo.push_back(c);
  }
  const std::size_t resumed = done.size();
  const PipelineConfig base = base_config(spec);
  std::vector<sim::Scenario> scenarios;
  for (const auto& s : spec.scenarios) scenarios.push_back(sim::load_scenario(s));

  // Each (scenario, seed) is simulated once (or read from the cache) and shared by every setting.
  std::mutex mu;
  std::optional<DatasetCache> cache;
  if (!opt.cache_dir.empty()) cache.emplace(opt.cache_dir);
  DatasetCounts dataset_counts;
  std::map<std::pair<std::size_t, std::uint64_t>, std::shared_future<std::shared_ptr<const Dataset>>> datasets;
  auto dataset = [&](const Cell& c) {
    std::promise<std::shared_ptr<const Dataset>> p;
    std::shared_future<std::shared_ptr<const Dataset>> fut;
    bool mine = false;
    {
      std::lock_guard<std::mutex> lock(mu);
      auto it = datasets.find({c.scenario, c.seed});
      if (it == datasets.end()) {
        fut = p.get_future().share();
        datasets.emplace(std::make_pair(c.scenario, c.seed), fut);
        mine = true;
      } else {
        fut = it->second;
      }
    }
    if (mine) {
      try {
        std::optional<Dataset> ds;
        std::string key;
        if (cache) {
          key = DatasetCache::key(spec.scenarios[c.scenario], c.seed);
          ds = cache->load(key);
        }
        const bool hit = ds.has_value();
        if (!hit) {
          ds = sim::simulate(scenarios[c.scenario], 1, c.seed).dataset;
          if (cache) cache->store(key, *ds);
        }
        {
          std::lock_guard<std::mutex> lock(mu);
          ++(hit ? dataset_counts.from_cache : dataset_counts.simulated);
        }
        p.set_value(std::make_shared<const Dataset>(std::move(*ds)));
      } catch (...) {
        p.set_exception(std::current_exception());
      }
    }
    return fut.get();
  };

  std::FILE* out = std::fopen(path.c_str(), "ab");
  if (!out) throw Error(path + ": cannot open for appending");
  std::atomic<std::size_t> next{0}, finished{0};
  std::exception_ptr failure;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_print = t0;
  auto progress = [&](bool final) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::size_t f = finished, n = todo.size();
    const int width = 30;
    const int filled = n ? static_cast<int>(width * f / n) : width;
    const double eta = f ? el / static_cast<double>(f) * static_cast<double>(n - f) : 0.0;
    std::fprintf(stderr, "\rsweep [%s%s] %zu/%zu cells (%zu done before) elapsed %s ETA %s ",
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), f, n, resumed,
                 cli::format_duration(el).c_str(), f ? cli::format_duration(eta).c_str() : "?");
    if (final) std::fprintf(stderr, "\n");
  };
  auto worker = [&]() {
    while (true) {
      const std::size_t k = next++;
      if (k >= todo.size()) return;
      try {
        const Cell& c = todo[k];
        const auto ds = dataset(c);
        const PipelineConfig cfg =
            variant_config(spec.variant, apply_setting(base_config(spec, dataset_config(*ds)), sets[c.setting]));
        EvalConfig eval;
        eval.alignment = Alignment::kOrigin;
        const auto t = std::chrono::steady_clock::now();
        const RunResult rr = run_dataset(*ds, cfg, eval);
        CellResult r;
        r.cell = c;
        r.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
        r.precision = rr.association.precision;
        r.recall = rr.association.recall;
        r.f1 = r.precision + r.recall > 0 ? 2 * r.precision * r.recall / (r.precision + r.recall) : 0.0;
        r.ghost_fraction = rr.association.ghost_fraction;
        r.matches_per_frame = rr.association.matches_per_frame;
        r.ate_trans_rmse_m = rr.evaluated ? rr.eval.ate_trans_m.rmse : NAN;
        r.ate_rot_rmse_deg = rr.evaluated ? rr.eval.ate_rot_deg.rmse : NAN;
        r.drift_pct = rr.drift_pct;
        r.frames = rr.poses.size();
        r.row = format_row(r, spec, sets[c.setting], cfg);
        std::lock_guard<std::mutex> lock(mu);
        const std::string line = r.row + "\n";
        if (std::fwrite(line.data(), 1, line.size(), out) != line.size() || std::fflush(out) != 0)
          throw Error(path + ": write failed");
        file.rows.push_back(std::move(r));
        ++finished;
        const auto now = std::chrono::steady_clock::now();
        if (opt.progress && now - last_print > std::chrono::milliseconds(500)) {
          last_print = now;
          progress(false);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = std::current_exception();
        next = todo.size();
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, opt.jobs); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  std::fclose(out);
  if (opt.progress) progress(true);
  if (failure) std::rethrow_exception(failure);
  if (counts) *counts = dataset_counts;
  return file.rows;
}

std::string summary(const Spec& spec, const std::vector<Setting>& sets, const std::vector<CellResult>& rows) {
  const std::size_t per_setting = spec.scenarios.size() * spec.seeds.size();
  struct Acc {
    std::size_t n = 0;
    double p = 0, r = 0, f1 = 0, ghost = 0, mpf = 0, ate = 0, rot = 0, drift = 0;
  };
  std::vector<Acc> acc(sets.size());
  for (const auto& c : rows) {
    if (c.cell.setting >= sets.size()) continue;
    Acc& a = acc[c.cell.setting];
    ++a.n;
    a.p += c.precision, a.r += c.recall, a.f1 += c.f1, a.ghost += c.ghost_fraction, a.mpf += c.matches_per_frame;
    a.ate += c.ate_trans_rmse_m, a.rot += c.ate_rot_rmse_deg, a.drift += c.drift_pct;
  }
  std::ostringstream o;
  char buf[512];
  o << "# Sweep summary: " << spec.file << "\n\n"
    << sets.size() << " settings (setting 0 is the default) x " << spec.scenarios.size() << " scenarios x "
    << spec.seeds.size() << " seeds = " << sets.size() * per_setting << " cells; " << rows.size() << " done.\n\n"
    << "Means over the scenarios and seeds of each setting (variant " << spec.variant
    << ", ATE origin-aligned):\n\n| setting |";
  for (const auto& p : spec.parameters) o << " " << p.path << " |";
  o << " cells | precision | recall | F1 | ghosts accepted | matches/frame | ATE cm | rot deg | drift % |\n|---|";
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) o << "---|";
  o << "---|---|---|---|---|---|---|---|---|\n";
  std::optional<std::size_t> best;
  auto value_of = [&](std::size_t s, const std::string& path) { return setting_value(spec, sets, s, path); };
  for (std::size_t s = 0; s < sets.size(); ++s) {
    const Acc& a = acc[s];
    if (a.n == 0) continue;
    const double n = static_cast<double>(a.n);
    if (a.n == per_setting && (!best || a.ate < acc[*best].ate)) best = s;
    o << "| " << s << (s == 0 ? " (default)" : "") << " |";
    for (const auto& p : spec.parameters) o << " " << value_of(s, p.path) << " |";
    std::snprintf(buf, sizeof buf, " %zu | %.3f | %.3f | %.3f | %.3f | %.1f | %.1f | %.2f | %.2f |\n", a.n, a.p / n,
                  a.r / n, a.f1 / n, a.ghost / n, a.mpf / n, 100 * a.ate / n, a.rot / n, a.drift / n);
    o << buf;
  }
  o << "\n";
  if (best) {
    const double n = static_cast<double>(per_setting);
    o << "Best setting by mean ATE: **" << *best << "**";
    for (const auto& p : spec.parameters) o << ", " << p.path << " = " << value_of(*best, p.path);
    std::snprintf(buf, sizeof buf, ": %.1f cm, F1 %.3f", 100 * acc[*best].ate / n, acc[*best].f1 / n);
    o << buf;
    if (acc[0].n == per_setting) {
      std::snprintf(buf, sizeof buf,
                    "; the default: %.1f cm, F1 %.3f (%+.1f cm, %+.3f F1 from the default to the best)",
                    100 * acc[0].ate / n, acc[0].f1 / n, 100 * (acc[*best].ate - acc[0].ate) / n,
                    (acc[*best].f1 - acc[0].f1) / n);
      o << buf;
      std::string changes;
      for (const auto& p : spec.parameters) {
        const std::string a = value_of(0, p.path), b = value_of(*best, p.path);
        if (a != b) changes += (changes.empty() ? " " : "; ") + p.path + " " + a + " -> " + b;
      }
      o << ". Changes from the default:" << (changes.empty() ? " none (the default is the best)" : changes);
    }
    o << "\n";
  } else {
    o << "No setting has all its cells done yet.\n";
  }
  return o.str();
}

}  // namespace mrio::sweep
