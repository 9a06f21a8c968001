#include "tools/plot/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include "estimator/error.hpp"
#include "estimator/evaluation.hpp"
#include "estimator/point_cloud_io.hpp"
#include "estimator/text_io.hpp"
#include "estimator/trajectory.hpp"
#include "tools/plot/chart.hpp"

namespace mrio::plot {

namespace fs = std::filesystem;

namespace {

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  if (!(f << text)) throw Error(p.string() + ": cannot write");
}

/// Rows of a CSV we wrote (header skipped), split into fields; a bad number is an Error at file:line.
std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  LineReader r(p.string());
  std::string line;
  std::vector<std::vector<std::string>> rows;
  if (!r.next(line)) return rows;
  while (r.next(line)) {
    if (trim(line).empty()) continue;
    std::vector<std::string> f;
    for (auto v : split(line, ',')) f.emplace_back(trim(v));
    rows.push_back(std::move(f));
  }
  return rows;
}

double num(const std::string& s, const fs::path& p) {
  double v = 0;
  if (to_double(s, v) != NumberError::kNone) throw Error(p.string() + ": '" + s + "' is not a number");
  return v;
}

/// Draws a figure once per format (figure_paths(base)) and lists the files written.
template <class Draw>
void in_every_format(const std::string& base, std::vector<std::string>& written, Draw draw) {
  for (const auto& p : figure_paths(base)) {
    draw(p);
    written.push_back(p);
  }
}

std::vector<std::string> variants_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && fs::exists(e.path() / "estimate.tum")) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

void write_run_extras(const std::string& variant_dir, const Dataset& ds, const RunResult& run) {
  const fs::path dir(variant_dir);
  std::map<TimeNs, const RadarScan*> by_time;
  for (const auto& s : ds.radar) by_time[s.t] = &s;
  const Eigen::Isometry3d& T_br = run.config.rig.T_body_radar;
  std::string pts = "x,y,z,snr_db\n";
  std::vector<CloudPoint> cloud;
  std::size_t best = 0, best_matches = 0;
  for (std::size_t k = 0; k < run.poses.size(); ++k) {
    const auto& p = run.poses[k];
    auto it = by_time.find(p.t);
    if (it == by_time.end()) continue;
    const Eigen::Isometry3d T_wr = p.T_world_body * T_br;
    for (const auto& d : it->second->detections) {
      if (!d.p_radar.allFinite()) continue;
      const Eigen::Vector3d w = T_wr * d.p_radar;
      for (int i = 0; i < 3; ++i) append_double(pts, w[i]), pts.push_back(',');
      append_double(pts, d.snr_db);
      pts.push_back('\n');
      cloud.push_back({w, d.snr_db});
    }
    if (k > 0 && p.matches.size() > best_matches) best = k, best_matches = p.matches.size();
  }
  write_file(dir / "registered_points.csv", pts);
  // The same map for point-cloud tools (intensity: SNR [dB]).
  write_pcd((dir / "map.pcd").string(), cloud);
  write_ply((dir / "map.ply").string(), cloud);
  std::string a = "role,index,x,y,z,snr_db,source,match\n";
  if (best > 0) {
    const auto cur = by_time.find(run.poses[best].t), prev = by_time.find(run.poses[best - 1].t);
    if (cur != by_time.end() && prev != by_time.end()) {
      std::map<int, int> match_of;
      for (const auto& m : run.poses[best].matches) match_of[m.current] = m.previous;
      for (const auto& [role, scan] : {std::pair{"previous", prev->second}, std::pair{"current", cur->second}}) {
        for (std::size_t i = 0; i < scan->detections.size(); ++i) {
          const auto& d = scan->detections[i];
          a += std::string(role) + "," + std::to_string(i);
          for (int j = 0; j < 3; ++j) a.push_back(','), append_double(a, d.p_radar[j]);
          a.push_back(',');
          append_double(a, d.snr_db);
          a += "," + std::string(d.truth ? to_string(d.truth->source) : "unknown") + ",";
          const auto m = match_of.find(static_cast<int>(i));
          a += std::string(role) == "current" && m != match_of.end() ? std::to_string(m->second) : "-1";
          a.push_back('\n');
        }
      }
    }
  }
  write_file(dir / "association_frame.csv", a);
}

std::vector<std::string> write_run_figures(const std::string& run_dir, const std::string& main_variant) {
  const fs::path dir(run_dir);
  const std::vector<std::string> variants = variants_in(dir);
  if (variants.empty()) throw Error(run_dir + ": no <variant>/estimate.tum to draw (is this a mrio run folder?)");
  std::optional<Trajectory> gt;
  if (fs::exists(dir / "groundtruth.tum")) gt = read_tum((dir / "groundtruth.tum").string());
  const std::string main =
      std::find(variants.begin(), variants.end(), main_variant) != variants.end() ? main_variant : variants.front();
  std::vector<std::string> written;

  // Top view: map points of the main variant, ground truth, every estimate (origin-aligned onto the truth).
  Chart top("Top view: ground truth and estimates (origin-aligned)", "x [m]", "y [m]");
  top.equal_aspect();
  const fs::path reg = dir / main / "registered_points.csv";
  if (fs::exists(reg)) {
    Series m;
    m.label = "map points (" + main + ")";
    m.color = {185, 185, 185};
    m.line = false;
    m.marker = Marker::kDot;
    m.marker_radius = 1.5;
    for (const auto& r : read_csv(reg)) {
      if (r.size() < 2) continue;
      m.x.push_back(num(r[0], reg));
      m.y.push_back(num(r[1], reg));
    }
    top.add(std::move(m));
  }
  Chart et("Translational error over time (origin-aligned)", "time [s]", "error [cm]");
  Chart er("Rotational error over time (origin-aligned)", "time [s]", "error [deg]");
  struct ErrorCurves {
    std::string variant;
    Series trans, rot;
    double max_m;
  };
  std::vector<ErrorCurves> errors;
  if (gt) {
    Series g;
    g.label = "ground truth";
    g.color = kBlack;
    g.line_width = 3;
    for (const auto& p : *gt) g.x.push_back(p.p_world.x()), g.y.push_back(p.p_world.y());
    top.add(std::move(g));
  }
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  auto frame = [&](const Series& s) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      lo = lo.cwiseMin(Eigen::Vector2d(s.x[i], s.y[i]));
      hi = hi.cwiseMax(Eigen::Vector2d(s.x[i], s.y[i]));
    }
  };
  if (gt) {
    for (const auto& p : *gt) {
      lo = lo.cwiseMin(p.p_world.head<2>());
      hi = hi.cwiseMax(p.p_world.head<2>());
    }
  }
  for (std::size_t k = 0; k < variants.size(); ++k) {
    const Trajectory est = read_tum((dir / variants[k] / "estimate.tum").string());
    Series s;
    s.label = variants[k];
    s.color = palette(k);
    if (gt && est.size() >= 2) {
      EvalConfig ec;
      ec.alignment = Alignment::kOrigin;
      ec.rpe_segments_m = {};
      EvalResult r;
      try {
        r = evaluate(*gt, est, ec);
      } catch (const Error&) {
        continue;  // no overlap with the truth: nothing to draw for this one
      }
      Series t = s, q = s;
      const double t0 = ns_to_seconds(gt->poses().front().t);
      for (std::size_t i = 0; i < r.times.size(); ++i) {
        t.x.push_back(ns_to_seconds(r.times[i]) - t0);
        t.y.push_back(100.0 * r.trans_errors_m[i]);
        q.x.push_back(ns_to_seconds(r.times[i]) - t0);
        q.y.push_back(r.rot_errors_deg[i]);
      }
      const AlignmentResult& A = r.T_ref_est;
      for (const auto& p : est) {
        const Eigen::Vector3d w = A.scale * (A.R * p.p_world) + A.t;
        s.x.push_back(w.x()), s.y.push_back(w.y());
      }
      errors.push_back({variants[k], std::move(t), std::move(q), r.ate_trans_m.max});
      // An estimate that ran off the map (IMU only, say) stays out of the top view, framed on the truth.
      if (r.ate_trans_m.max > 5.0 * std::max(0.5, gt->path_length())) continue;
    } else {
      for (const auto& p : est) s.x.push_back(p.p_world.x()), s.y.push_back(p.p_world.y());
    }
    frame(s);
    top.add(std::move(s));
  }
  // Frame the trajectories (with 2 m around them), not the far ghosts of the map.
  if (std::isfinite(lo.x())) top.x_range(lo.x() - 2.0, hi.x() + 2.0).y_range(lo.y() - 2.0, hi.y() + 2.0);
  in_every_format((dir / "topview").string(), written, [&](const std::string& p) { top.save(p, 900, 800); });
  // A curve far above the others (over 4x the median of the others' maxima: IMU only, typically) would
  // flatten them onto the bottom of the axis; it is left out and named instead.
  std::string left_out;
  for (auto& e : errors) {
    std::vector<double> others;
    for (const auto& o : errors)
      if (&o != &e) others.push_back(o.max_m);
    if (!others.empty() && e.max_m > 4.0 * median_of(others)) {
      left_out += (left_out.empty() ? "" : ", ") + e.variant + " (max " + std::to_string(std::lround(100 * e.max_m)) + " cm)";
      continue;
    }
    et.add(std::move(e.trans));
    er.add(std::move(e.rot));
  }
  if (!left_out.empty()) et.subtitle("left out, its error would flatten the others: " + left_out);
  if (!errors.empty()) {
    in_every_format((dir / "errors").string(), written,
                    [&](const std::string& p) { save_stacked({&et, &er}, p, 1000, 380); });
  }

  // Association picture of one frame, radar frame seen from above.
  const fs::path af = dir / main / "association_frame.csv";
  if (fs::exists(af)) {
    const auto rows = read_csv(af);
    if (!rows.empty()) {
      Chart c("Association, " + main + ": previous (blue) and current (red) scan, radar frame", "x forward [m]",
              "y left [m]");
      c.equal_aspect();
      c.subtitle(
          "marker size by SNR; dark lines and rings: accepted matches; black crosses: ghost or noise points "
          "(simulation truth)");
      std::map<int, Eigen::Vector2d> prev;
      Series ps, cs, gs;
      ps.label = "previous scan", ps.color = kBlue, ps.line = false, ps.marker = Marker::kDot;
      cs.label = "current scan", cs.color = kRed, cs.line = false, cs.marker = Marker::kDot;
      gs.label = "ghost / noise", gs.color = kBlack, gs.line = false, gs.marker = Marker::kCross;
      Series ms;  // rings around matched current points: matches are short at 20 fps
      ms.label = "matched (ring)", ms.color = {40, 40, 40}, ms.line = false, ms.marker = Marker::kCircle;
      std::size_t matches = 0;
      for (const auto& r : rows) {
        if (r.size() < 8) throw Error(af.string() + ": expected 8 columns");
        const double x = num(r[2], af), y = num(r[3], af), snr = num(r[5], af);
        const double size = std::clamp(1.0 + snr / 6.0, 1.5, 9.0);
        Series& s = r[0] == "previous" ? ps : cs;
        s.x.push_back(x), s.y.push_back(y), s.marker_size.push_back(size);
        if (r[6] != "direct" && r[6] != "unknown")
          gs.x.push_back(x), gs.y.push_back(y), gs.marker_size.push_back(size + 2);
        if (r[0] == "previous") prev[static_cast<int>(num(r[1], af))] = {x, y};
        if (r[0] == "current" && r[7] != "-1") {
          const auto it = prev.find(static_cast<int>(num(r[7], af)));
          if (it != prev.end()) {
            c.add(Segment{it->second.x(), it->second.y(), x, y, {60, 60, 60}, 2});
            ms.x.push_back(x), ms.y.push_back(y), ms.marker_size.push_back(size + 4);
            ++matches;
          }
        }
      }
      cs.label += " (" + std::to_string(matches) + " matches)";
      c.add(std::move(ps)).add(std::move(cs)).add(std::move(ms));
      if (!gs.x.empty()) c.add(std::move(gs));
      in_every_format((dir / "association").string(), written, [&](const std::string& p) { c.save(p, 900, 800); });
    }
  }
  return written;
}

std::vector<std::string> write_simulation_topview(const std::string& base, const std::string& scene_name,
                                                  const std::vector<std::array<Eigen::Vector2d, 2>>& outline,
                                                  const Dataset& ds, const std::vector<int>& frames,
                                                  const std::vector<std::vector<Eigen::Vector2d>>& walker_paths) {
  Chart top(scene_name + ": top view", "x [m]", "y [m]");
  top.equal_aspect().subtitle("scene below 2 m (grey), ground truth (black), " +
                              std::string(walker_paths.empty() ? "" : "the walkers' paths (brown), ") +
                              std::to_string(frames.size()) +
                              " radar frames: the radar (black) and its points by their true source");
  for (const auto& e : outline) top.add(Segment{e[0].x(), e[0].y(), e[1].x(), e[1].y(), kGray, 1});
  if (ds.groundtruth) {
    Series g;
    g.label = "ground truth";
    g.color = kBlack;
    g.line_width = 3;
    for (const auto& p : *ds.groundtruth) g.x.push_back(p.p_world.x()), g.y.push_back(p.p_world.y());
    top.add(std::move(g));
  }
  for (std::size_t w = 0; w < walker_paths.size(); ++w) {
    Series path;
    if (w == 0) path.label = "walkers' paths";
    path.color = palette(5);
    path.line_width = 1;
    for (const auto& p : walker_paths[w]) path.x.push_back(p.x()), path.y.push_back(p.y());
    top.add(std::move(path));
  }
  // One series per source kind (the legend's markers are the points'), and the radar's positions.
  // Indexed by SourceKind.
  const char* kinds[6] = {"direct", "multipath", "sidelobe", "noise", "near field", "walker"};
  std::array<Series, 6> points;
  for (std::size_t k = 0; k < points.size(); ++k) {
    points[k].label = kinds[k];
    // green, red, orange, blue, purple, brown
    points[k].color = palette(k == 0 ? 2 : k == 1 ? 3 : k == 2 ? 1 : k == 3 ? 0 : k == 4 ? 4 : 5);
    points[k].line = false;
    points[k].marker = Marker::kDot;
    points[k].marker_radius = 2.5;
  }
  Series radar;
  radar.label = "radar";
  radar.line = false;
  radar.marker = Marker::kCircle;
  radar.marker_radius = 5.0;
  for (int f : frames) {
    if (f < 0 || f >= static_cast<int>(ds.radar.size()) || !ds.groundtruth) continue;
    const RadarScan& scan = ds.radar[static_cast<std::size_t>(f)];
    const auto pose = ds.groundtruth->interpolate(scan.t);
    if (!pose) continue;
    const Eigen::Isometry3d T_wr = pose->T_world_body() * ds.info.rig.T_body_radar;
    radar.x.push_back(T_wr.translation().x());
    radar.y.push_back(T_wr.translation().y());
    for (const auto& d : scan.detections) {
      const Eigen::Vector3d p = T_wr * d.p_radar;
      Series& s = points[d.truth ? static_cast<std::size_t>(d.truth->source) : 0];
      s.x.push_back(p.x());
      s.y.push_back(p.y());
    }
  }
  // Framed on the scene and every point drawn (ghosts lie behind walls), with a margin.
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  auto grow = [&](double x, double y) {
    lo = lo.cwiseMin(Eigen::Vector2d(x, y));
    hi = hi.cwiseMax(Eigen::Vector2d(x, y));
  };
  for (const auto& e : outline) grow(e[0].x(), e[0].y()), grow(e[1].x(), e[1].y());
  for (const auto& s : points)
    for (std::size_t i = 0; i < s.x.size(); ++i) grow(s.x[i], s.y[i]);
  if (std::isfinite(lo.x())) top.x_range(lo.x() - 0.5, hi.x() + 0.5).y_range(lo.y() - 0.5, hi.y() + 0.5);
  for (auto& s : points)
    if (!s.x.empty()) top.add(std::move(s));
  if (!radar.x.empty()) top.add(std::move(radar));
  std::vector<std::string> written;
  in_every_format(base, written, [&](const std::string& p) { top.save(p, 900, 800); });
  return written;
}

double metric_of(const sweep::CellResult& r, const std::string& m) {
  if (m == "precision") return r.precision;
  if (m == "recall") return r.recall;
  if (m == "f1") return r.f1;
  if (m == "ghost_fraction") return r.ghost_fraction;
  if (m == "matches_per_frame") return r.matches_per_frame;
  if (m == "ate_trans_rmse_m") return r.ate_trans_rmse_m;
  if (m == "ate_rot_rmse_deg") return r.ate_rot_rmse_deg;
  if (m == "drift_pct") return r.drift_pct;
  if (m == "runtime_s") return r.runtime_s;
  throw Error("unknown metric '" + m +
              "' (known: precision, recall, f1, ghost_fraction, matches_per_frame, ate_trans_rmse_m, "
              "ate_rot_rmse_deg, drift_pct, runtime_s)");
}

namespace {

/// Sorts value strings numerically when they all are numbers.
void sort_values(std::vector<std::string>& v) {
  std::sort(v.begin(), v.end(), [](const std::string& a, const std::string& b) {
    double x = 0, y = 0;
    if (to_double(a, x) == NumberError::kNone && to_double(b, y) == NumberError::kNone) return x < y;
    return a < b;
  });
}

}  // namespace

void write_sweep_heatmap(const std::string& path, const sweep::Spec& spec, const std::vector<sweep::Setting>& sets,
                         const std::vector<sweep::CellResult>& rows, const std::string& xp, const std::string& yp,
                         const std::string& metric) {
  for (const auto& p : {xp, yp}) {
    if (std::none_of(spec.parameters.begin(), spec.parameters.end(), [&](const auto& q) { return q.path == p; }))
      throw Error(path + ": '" + p + "' is not a parameter of " + spec.file);
  }
  std::vector<std::string> xs, ys;
  std::vector<std::pair<std::string, std::string>> at(sets.size());
  for (std::size_t s = 0; s < sets.size(); ++s) {
    at[s] = {sweep::setting_value(spec, sets, s, xp), sweep::setting_value(spec, sets, s, yp)};
    if (std::find(xs.begin(), xs.end(), at[s].first) == xs.end()) xs.push_back(at[s].first);
    if (std::find(ys.begin(), ys.end(), at[s].second) == ys.end()) ys.push_back(at[s].second);
  }
  sort_values(xs);
  sort_values(ys);
  std::vector<std::vector<double>> sum(ys.size(), std::vector<double>(xs.size(), 0.0)), n = sum;
  for (const auto& r : rows) {
    if (r.cell.setting >= sets.size()) continue;
    const double v = metric_of(r, metric);
    if (!std::isfinite(v)) continue;
    const auto xi = static_cast<std::size_t>(std::find(xs.begin(), xs.end(), at[r.cell.setting].first) - xs.begin());
    const auto yi = static_cast<std::size_t>(std::find(ys.begin(), ys.end(), at[r.cell.setting].second) - ys.begin());
    sum[yi][xi] += v;
    n[yi][xi] += 1.0;
  }
  for (std::size_t i = 0; i < ys.size(); ++i)
    for (std::size_t j = 0; j < xs.size(); ++j)
      sum[i][j] = n[i][j] > 0 ? sum[i][j] / n[i][j] : std::numeric_limits<double>::quiet_NaN();
  save_heatmap(path, metric + " (mean over scenarios, seeds and other parameters)", xp, xs, yp, ys, sum, metric);
}

void write_sweep_pareto(const std::string& path, const sweep::Spec& spec, const std::vector<sweep::Setting>& sets,
                        const std::vector<sweep::CellResult>& rows) {
  (void)spec;
  std::vector<double> p(sets.size(), 0.0), a(sets.size(), 0.0), n(sets.size(), 0.0);
  for (const auto& r : rows) {
    if (r.cell.setting >= sets.size() || !std::isfinite(r.ate_trans_rmse_m)) continue;
    p[r.cell.setting] += r.precision, a[r.cell.setting] += 100.0 * r.ate_trans_rmse_m, n[r.cell.setting] += 1.0;
  }
  Series all, front, def;
  all.label = "settings (mean over scenarios and seeds)", all.color = kBlue, all.line = false,
  all.marker = Marker::kDot;
  all.marker_radius = 4;
  front.label = "Pareto front (higher precision, lower ATE)", front.color = kRed, front.line_width = 2;
  front.marker = Marker::kCircle, front.marker_radius = 7;
  def.label = "default (setting 0)", def.color = kBlack, def.line = false, def.marker = Marker::kCross;
  def.marker_radius = 8;
  std::vector<std::pair<double, double>> pts;
  for (std::size_t s = 0; s < sets.size(); ++s) {
    if (n[s] == 0) continue;
    p[s] /= n[s], a[s] /= n[s];
    all.x.push_back(p[s]), all.y.push_back(a[s]);
    pts.emplace_back(p[s], a[s]);
    if (s == 0) def.x.push_back(p[s]), def.y.push_back(a[s]);
  }
  if (pts.empty()) throw Error(path + ": no finished cell to draw");
  // Front: sorted by precision descending, keep points whose ATE is below every more precise one.
  std::sort(pts.begin(), pts.end(),
            [](auto& u, auto& v) { return u.first > v.first || (u.first == v.first && u.second < v.second); });
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [x, y] : pts) {
    if (y < best) {
      front.x.push_back(x), front.y.push_back(y);
      best = y;
    }
  }
  Chart c("Association precision vs trajectory error, one point per setting", "association precision",
          "ATE trans RMSE [cm]");
  c.add(std::move(all)).add(std::move(front));
  if (!def.x.empty()) c.add(std::move(def));
  c.save(path, 900, 650);
}

std::vector<std::string> write_sweep_figures(const std::string& dir, const sweep::Spec& spec,
                                             const std::vector<sweep::Setting>& sets,
                                             const std::vector<sweep::CellResult>& rows) {
  std::vector<std::string> out;
  if (rows.empty()) return out;
  if (spec.parameters.size() >= 2) {
    for (const char* m : {"ghost_fraction", "matches_per_frame", "f1", "ate_trans_rmse_m"}) {
      in_every_format((fs::path(dir) / (std::string("heatmap_") + m)).string(), out, [&](const std::string& p) {
        write_sweep_heatmap(p, spec, sets, rows, spec.parameters[0].path, spec.parameters[1].path, m);
      });
    }
  }
  in_every_format((fs::path(dir) / "pareto").string(), out,
                  [&](const std::string& p) { write_sweep_pareto(p, spec, sets, rows); });
  return out;
}

}  // namespace mrio::plot
