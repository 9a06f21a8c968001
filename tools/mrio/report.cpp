#include "tools/mrio/report.hpp"

#include <cstdio>

namespace mrio::cli {

nlohmann::json stats_json(const ErrorStats& s) {
  if (s.count == 0)  // nothing to measure (e.g. an RPE segment longer than the run): no numbers, not zeros
    return {{"count", 0},        {"rmse", nullptr}, {"mean", nullptr}, {"median", nullptr},
            {"std", nullptr},    {"min", nullptr},  {"max", nullptr}};
  return {{"count", s.count}, {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median},
          {"std", s.std},     {"min", s.min},   {"max", s.max}};
}

nlohmann::json eval_json(const EvalResult& r) {
  nlohmann::json rpe = nlohmann::json::array();
  for (const auto& seg : r.rpe) {
    rpe.push_back({{"segment_m", seg.segment_m},
                   {"trans_pct", stats_json(seg.trans_pct)},
                   {"rot_deg_per_m", stats_json(seg.rot_deg_per_m)}});
  }
  const Eigen::Matrix3d& R = r.T_ref_est.R;
  return {{"matched", r.matched},
          {"reference_poses", r.reference_poses},
          {"estimate_poses", r.estimate_poses},
          {"alignment", std::string(to_string(r.alignment))},
          {"max_dt_s", ns_to_seconds(r.max_dt)},
          {"reference_length_m", r.reference_length_m},
          // the last matched pose's translational error after the alignment (the end-point drift)
          {"end_error_m", r.trans_errors_m.empty() ? 0.0 : r.trans_errors_m.back()},
          {"ate_trans_m", stats_json(r.ate_trans_m)},
          {"ate_rot_deg", stats_json(r.ate_rot_deg)},
          {"ate_vertical_m", stats_json(r.ate_vertical_m)},
          {"rpe", rpe},
          {"alignment_transform",
           {{"rotation", {{R(0, 0), R(0, 1), R(0, 2)}, {R(1, 0), R(1, 1), R(1, 2)}, {R(2, 0), R(2, 1), R(2, 2)}}},
            {"translation", {r.T_ref_est.t.x(), r.T_ref_est.t.y(), r.T_ref_est.t.z()}},
            {"scale", r.T_ref_est.scale}}}};
}

namespace {

std::string row(const char* label, const ErrorStats& s, double factor) {
  char buf[256];
  if (s.count == 0) {  // e.g. an RPE segment longer than the reference: nothing measured, not zero error
    std::snprintf(buf, sizeof buf, "%-24s %9s %9s %9s %9s %9s %9s %7d\n", label, "-", "-", "-", "-", "-", "-", 0);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%-24s %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f %7zu\n", label, s.rmse * factor,
                s.mean * factor, s.median * factor, s.std * factor, s.min * factor, s.max * factor, s.count);
  return buf;
}

}  // namespace

std::string eval_table(const EvalResult& r) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "matched %zu poses (reference %zu, estimate %zu; max dt %.3f s; alignment %s)\n",
                r.matched, r.reference_poses, r.estimate_poses, ns_to_seconds(r.max_dt),
                std::string(to_string(r.alignment)).c_str());
  out += buf;
  std::snprintf(buf, sizeof buf, "reference path length %.3f m\n\n", r.reference_length_m);
  out += buf;
  std::snprintf(buf, sizeof buf, "%-24s %9s %9s %9s %9s %9s %9s %7s\n", "", "rmse", "mean", "median", "std", "min",
                "max", "n");
  out += buf;
  out += row("ATE translation [cm]", r.ate_trans_m, 100.0);
  out += row("ATE rotation [deg]", r.ate_rot_deg, 1.0);
  for (const auto& seg : r.rpe) {
    char label[64];
    std::snprintf(label, sizeof label, "RPE %g m trans [%%]", seg.segment_m);
    out += row(label, seg.trans_pct, 1.0);
    std::snprintf(label, sizeof label, "RPE %g m rot [deg/m]", seg.segment_m);
    out += row(label, seg.rot_deg_per_m, 1.0);
  }
  return out;
}

}  // namespace mrio::cli
