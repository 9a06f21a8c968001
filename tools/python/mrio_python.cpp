// The Python module `mrio` (pybind11, numpy arrays): simulate a scenario, read and write datasets and
// trajectories, stream a dataset through the pipeline scan by scan, evaluate as `mrio eval` does.
// Arrays are copied in and out (float64, int64 nanoseconds for time); errors raise mrio.Error (a
// ValueError) with the library's message. See docs/python.md.
#include <dlfcn.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "estimator/data_files.hpp"
#include "estimator/dataset.hpp"
#include "estimator/error.hpp"
#include "estimator/evaluation.hpp"
#include "estimator/pipeline.hpp"
#include "estimator/runner.hpp"
#include "estimator/trajectory.hpp"
#include "sim/scenario.hpp"

namespace py = pybind11;
using namespace mrio;

namespace {

using I64 = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;
using F64 = py::array_t<double, py::array::c_style | py::array::forcecast>;

// ---- arrays in and out ----

// An (n, cols) view of a float64 array, or ValueError naming the argument and the shape it has.
py::detail::unchecked_reference<double, 2> rows(const F64& a, py::ssize_t cols, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != cols) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    throw py::value_error(std::string(what) + " must have shape (n, " + std::to_string(cols) + "), not " +
                          shape + (a.ndim() == 1 ? ",)" : ")"));
  }
  return a.unchecked<2>();
}

py::ssize_t length(const py::array& a, const char* what) {
  if (a.ndim() != 1) throw py::value_error(std::string(what) + " must be one-dimensional");
  return a.shape(0);
}

void same_length(py::ssize_t n, py::ssize_t m, const char* what) {
  if (n != m) {
    throw py::value_error(std::string(what) + " has " + std::to_string(m) + " rows where the times have " +
                          std::to_string(n));
  }
}

// An (n, size of the vector) float64 array whose row i is row(i) (an Eigen vector).
template <typename Row>
F64 rows_of(std::size_t n, Row row) {
  using Vector = decltype(row(std::size_t{0}));
  const auto cols = static_cast<py::ssize_t>(Vector::RowsAtCompileTime);
  F64 out({static_cast<py::ssize_t>(n), cols});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < n; ++i) {
    const Vector v = row(i);
    for (py::ssize_t k = 0; k < cols; ++k) o(static_cast<py::ssize_t>(i), k) = v[k];
  }
  return out;
}

// ---- trajectories ----

// One T per row of (t_ns[i], a[i, :], b[i, :]), the shapes checked first (ValueError naming the argument).
template <typename T, typename Fill>
std::vector<T> timed_rows(const I64& t_ns, const F64& a, py::ssize_t a_cols, const char* a_name, const F64& b,
                          py::ssize_t b_cols, const char* b_name, Fill fill) {
  const py::ssize_t n = length(t_ns, "t_ns");
  auto ra = rows(a, a_cols, a_name);
  auto rb = rows(b, b_cols, b_name);
  same_length(n, a.shape(0), a_name);
  same_length(n, b.shape(0), b_name);
  auto t = t_ns.unchecked<1>();
  std::vector<T> out(static_cast<std::size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) fill(out[static_cast<std::size_t>(i)], i, t(i), ra.data(i, 0), rb.data(i, 0));
  return out;
}

Trajectory make_trajectory(const I64& t_ns, const F64& xyz, const F64& quat_xyzw) {
  auto poses = timed_rows<StampedPose>(
      t_ns, xyz, 3, "xyz", quat_xyzw, 4, "quat_xyzw",
      [](StampedPose& s, py::ssize_t i, std::int64_t t, const double* p, const double* q) {
        s.t = t;
        s.p_world = {p[0], p[1], p[2]};
        s.q_world_body = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
        const double norm = s.q_world_body.norm();
        if (!(std::abs(norm - 1.0) <= 0.01)) {
          throw Error("quat_xyzw row " + std::to_string(i) + " has norm " + std::to_string(norm) +
                      ", not 1 (within 1%)");
        }
        s.q_world_body.normalize();
      });
  return Trajectory(std::move(poses));
}

I64 trajectory_times(const Trajectory& tr) {
  I64 out(static_cast<py::ssize_t>(tr.size()));
  auto o = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < tr.size(); ++i) o(static_cast<py::ssize_t>(i)) = tr[i].t;
  return out;
}

F64 trajectory_xyz(const Trajectory& tr) {
  return rows_of(tr.size(), [&](std::size_t i) -> Eigen::Vector3d { return tr[i].p_world; });
}

F64 trajectory_quat(const Trajectory& tr) {
  // Eigen's coeffs() are x, y, z, w
  return rows_of(tr.size(), [&](std::size_t i) -> Eigen::Vector4d { return tr[i].q_world_body.coeffs(); });
}

F64 trajectory_matrices(const Trajectory& tr) {
  F64 out({static_cast<py::ssize_t>(tr.size()), py::ssize_t{4}, py::ssize_t{4}});
  auto o = out.mutable_unchecked<3>();
  for (std::size_t i = 0; i < tr.size(); ++i) {
    const Eigen::Matrix4d m = tr[i].T_world_body().matrix();
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) o(static_cast<py::ssize_t>(i), r, c) = m(r, c);
    }
  }
  return out;
}

// ---- radar scans ----

RadarScan make_scan(std::int64_t t_ns, std::uint64_t frame, const F64& points, const F64& doppler_mps,
                    std::optional<F64> snr_db, std::optional<F64> noise_db) {
  auto p = rows(points, 3, "points");
  const py::ssize_t n = points.shape(0);
  auto column = [n](const F64& a, const char* what) {
    if (length(a, what) != n) {
      throw py::value_error(std::string(what) + " has " + std::to_string(a.shape(0)) + " values for " +
                            std::to_string(n) + " points");
    }
    return a.unchecked<1>();
  };
  auto d = column(doppler_mps, "doppler_mps");
  RadarScan s;
  s.t = t_ns;
  s.frame = frame;
  s.detections.resize(static_cast<std::size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) {
    RadarDetection& det = s.detections[static_cast<std::size_t>(i)];
    det.p_radar = {p(i, 0), p(i, 1), p(i, 2)};
    det.doppler_mps = d(i);
  }
  if (snr_db) {
    auto v = column(*snr_db, "snr_db");
    for (py::ssize_t i = 0; i < n; ++i) s.detections[static_cast<std::size_t>(i)].snr_db = v(i);
  }
  if (noise_db) {
    auto v = column(*noise_db, "noise_db");
    for (py::ssize_t i = 0; i < n; ++i) s.detections[static_cast<std::size_t>(i)].noise_db = v(i);
  }
  return s;
}

template <typename Get>
F64 detection_column(const RadarScan& s, Get get) {
  F64 out(static_cast<py::ssize_t>(s.detections.size()));
  auto o = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < s.detections.size(); ++i) o(static_cast<py::ssize_t>(i)) = get(s.detections[i]);
  return out;
}

F64 scan_points(const RadarScan& s) {
  return rows_of(s.detections.size(), [&](std::size_t i) -> Eigen::Vector3d { return s.detections[i].p_radar; });
}

// Per-point truth of a simulated scan (None for recordings): the source names and surface ids.
py::object scan_truth(const RadarScan& s) {
  if (s.detections.empty() || !s.detections.front().truth) return py::none();
  py::list source;
  py::array_t<std::int32_t> surface(static_cast<py::ssize_t>(s.detections.size()));
  auto o = surface.mutable_unchecked<1>();
  for (std::size_t i = 0; i < s.detections.size(); ++i) {
    const auto& t = s.detections[i].truth;
    source.append(t ? std::string(to_string(t->source)) : std::string());
    o(static_cast<py::ssize_t>(i)) = t ? t->surface_id : -1;
  }
  py::dict d;
  d["source"] = source;
  d["surface_id"] = surface;
  return d;
}

// ---- IMU ----

std::vector<ImuSample> make_imu(const I64& t_ns, const F64& gyro, const F64& accel) {
  return timed_rows<ImuSample>(t_ns, gyro, 3, "gyro", accel, 3, "accel",
                               [](ImuSample& s, py::ssize_t, std::int64_t t, const double* g, const double* a) {
                                 s.t = t;
                                 s.gyro = {g[0], g[1], g[2]};
                                 s.accel = {a[0], a[1], a[2]};
                               });
}

template <typename Get>
F64 imu_column(const std::vector<ImuSample>& imu, Get get) {
  return rows_of(imu.size(), [&](std::size_t i) -> Eigen::Vector3d { return get(imu[i]); });
}

// ---- configuration and evaluation ----

PipelineConfig make_config(const Dataset* ds, const std::string& variant, const std::optional<std::string>& config) {
  return variant_config(variant, run_base_config(ds ? *ds : Dataset{}, "", config.value_or("")));
}

py::dict stats_dict(const ErrorStats& s) {
  py::dict d;
  d["count"] = s.count, d["rmse"] = s.rmse, d["mean"] = s.mean, d["median"] = s.median;
  d["std"] = s.std, d["min"] = s.min, d["max"] = s.max;
  return d;
}

py::dict eval_dict(const EvalResult& e) {
  py::dict d;
  d["matched"] = e.matched;
  d["reference_poses"] = e.reference_poses;
  d["estimate_poses"] = e.estimate_poses;
  d["reference_length_m"] = e.reference_length_m;
  d["ate_trans_m"] = stats_dict(e.ate_trans_m);
  d["ate_rot_deg"] = stats_dict(e.ate_rot_deg);
  py::list rpe;
  for (const auto& r : e.rpe) {
    py::dict x;
    x["segment_m"] = r.segment_m;
    x["trans_pct"] = stats_dict(r.trans_pct);
    x["rot_deg_per_m"] = stats_dict(r.rot_deg_per_m);
    rpe.append(x);
  }
  d["rpe"] = rpe;
  return d;
}

EvalConfig make_eval_config(const std::string& alignment, double max_dt_s, std::vector<double> segments) {
  EvalConfig c;
  const auto a = parse_alignment(alignment);
  if (!a) throw py::value_error("alignment must be none, origin or se3, not '" + alignment + "'");
  c.alignment = *a;
  if (!(max_dt_s > 0.0)) throw py::value_error("max_dt_s must be positive");
  c.max_dt = static_cast<TimeNs>(std::llround(max_dt_s * 1e9));
  c.rpe_segments_m = std::move(segments);
  return c;
}

// ---- the streaming pipeline ----

py::dict pose_dict(const PoseEstimate& p) {
  py::dict d;
  d["t_ns"] = p.t;
  d["stamp_ns"] = p.stamp;
  d["T_world_body"] = Eigen::Matrix4d(p.T_world_body.matrix());
  d["covariance"] = Eigen::Matrix<double, 6, 6>(p.covariance);
  d["matched"] = p.matched;
  d["standstill"] = p.standstill;
  d["points"] = p.points;
  d["matches"] = p.matches.size();
  return d;
}

py::list pose_list(const std::vector<PoseEstimate>& poses) {
  py::list l;
  for (const auto& p : poses) l.append(pose_dict(p));
  return l;
}

// The data folder for a module not installed beside our bin/: build/python/mrio*.so finds
// build/share/mrio, PREFIX/lib/python3/dist-packages/mrio*.so finds PREFIX/share/mrio.
void point_at_data_dir() {
  namespace fs = std::filesystem;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&point_at_data_dir), &info) == 0 || info.dli_fname == nullptr) return;
  const fs::path here = fs::absolute(info.dli_fname).parent_path();
  for (const fs::path& c : {here.parent_path() / "share" / "mrio",
                            here.parent_path().parent_path().parent_path() / "share" / "mrio"}) {
    std::error_code ec;
    if (fs::is_directory(c, ec)) {
      set_default_data_dir(c.lexically_normal().string());
      return;
    }
  }
}

}  // namespace

PYBIND11_MODULE(mrio, m) {
  m.doc() = "milli-rio: radar-inertial odometry testbed (simulator, estimator, evaluation)";
  point_at_data_dir();
  static py::exception<Error> error(m, "Error", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      error(e.what());
    }
  });

  py::class_<Trajectory>(m, "Trajectory", "Poses T_world_body at strictly increasing times")
      .def(py::init(&make_trajectory), py::arg("t_ns"), py::arg("xyz"), py::arg("quat_xyzw"),
           "From times [ns] (n,), positions [m] (n, 3) and unit quaternions x, y, z, w (n, 4)")
      .def("__len__", &Trajectory::size)
      .def_property_readonly("t_ns", &trajectory_times, "times [ns], int64 (n,)")
      .def_property_readonly("xyz", &trajectory_xyz, "positions [m], (n, 3)")
      .def_property_readonly("quat_xyzw", &trajectory_quat, "rotations body -> world, x y z w, (n, 4)")
      .def("matrices", &trajectory_matrices, "T_world_body as (n, 4, 4)")
      .def("path_length", &Trajectory::path_length, "sum of the distances between consecutive positions [m]")
      .def(
          "interpolate",
          [](const Trajectory& tr, std::int64_t t) -> std::optional<Eigen::Matrix4d> {
            const auto p = tr.interpolate(t);
            if (!p) return std::nullopt;
            return p->T_world_body().matrix();
          },
          py::arg("t_ns"), "T_world_body at t (linear position, slerp rotation); None outside the span");

  m.def("read_tum", py::overload_cast<const std::string&>(&read_tum), py::arg("path"));
  m.def("write_tum", py::overload_cast<const std::string&, const Trajectory&>(&write_tum), py::arg("path"),
        py::arg("trajectory"));
  m.def(
      "read_trajectory",
      [](const std::string& path, const std::string& format) {
        const auto f = parse_trajectory_format(format);
        if (!f) throw py::value_error("format must be auto, tum, euroc or kitti, not '" + format + "'");
        return read_trajectory(path, *f);
      },
      py::arg("path"), py::arg("format") = "auto", "TUM, EuRoC CSV or KITTI poses (auto: from the first line)");

  py::class_<RadarScan>(m, "Scan", "One radar frame: detections in the radar frame")
      .def(py::init(&make_scan), py::arg("t_ns"), py::arg("frame"), py::arg("points"), py::arg("doppler_mps"),
           py::arg("snr_db") = py::none(), py::arg("noise_db") = py::none())
      .def_readonly("t_ns", &RadarScan::t)
      .def_readonly("frame", &RadarScan::frame)
      .def("__len__", [](const RadarScan& s) { return s.detections.size(); })
      .def_property_readonly("points", &scan_points, "positions in the radar frame [m], (n, 3)")
      .def_property_readonly(
          "doppler_mps", [](const RadarScan& s) { return detection_column(s, [](auto& d) { return d.doppler_mps; }); },
          "radial velocity, positive moving away [m/s], (n,)")
      .def_property_readonly("snr_db",
                             [](const RadarScan& s) { return detection_column(s, [](auto& d) { return d.snr_db; }); })
      .def_property_readonly(
          "noise_db", [](const RadarScan& s) { return detection_column(s, [](auto& d) { return d.noise_db; }); })
      .def_property_readonly("truth", &scan_truth,
                             "simulated scans: {'source': names, 'surface_id': int32 (n,)}; None otherwise");

  py::class_<Dataset>(m, "Dataset", "IMU samples, radar scans, the rig and (when known) ground truth")
      .def(py::init<>())
      .def_property_readonly("imu_t_ns", [](const Dataset& d) {
        I64 out(static_cast<py::ssize_t>(d.imu.size()));
        auto o = out.mutable_unchecked<1>();
        for (std::size_t i = 0; i < d.imu.size(); ++i) o(static_cast<py::ssize_t>(i)) = d.imu[i].t;
        return out;
      })
      .def_property_readonly("imu_gyro", [](const Dataset& d) { return imu_column(d.imu, [](auto& s) { return s.gyro; }); },
                             "angular rate in the IMU frame [rad/s], (n, 3)")
      .def_property_readonly("imu_accel",
                             [](const Dataset& d) { return imu_column(d.imu, [](auto& s) { return s.accel; }); },
                             "specific force in the IMU frame [m/s^2], (n, 3)")
      .def(
          "set_imu", [](Dataset& d, const I64& t, const F64& g, const F64& a) { d.imu = make_imu(t, g, a); },
          py::arg("t_ns"), py::arg("gyro"), py::arg("accel"))
      .def_property(
          "scans", [](const Dataset& d) { return d.radar; },
          [](Dataset& d, std::vector<RadarScan> scans) { d.radar = std::move(scans); }, "the radar scans (copies)")
      .def_property(
          "groundtruth", [](const Dataset& d) { return d.groundtruth; },
          [](Dataset& d, std::optional<Trajectory> t) { d.groundtruth = std::move(t); }, "Trajectory or None")
      .def_property(
          "T_body_radar", [](const Dataset& d) { return Eigen::Matrix4d(d.info.rig.T_body_radar.matrix()); },
          [](Dataset& d, const Eigen::Matrix4d& mat) { d.info.rig.T_body_radar.matrix() = mat; })
      .def_property(
          "T_body_imu", [](const Dataset& d) { return Eigen::Matrix4d(d.info.rig.T_body_imu.matrix()); },
          [](Dataset& d, const Eigen::Matrix4d& mat) { d.info.rig.T_body_imu.matrix() = mat; })
      .def_property(
          "source", [](const Dataset& d) { return d.info.source; },
          [](Dataset& d, const std::string& s) { d.info.source = s; }, "simulation, recording or live");

  m.def("read_dataset", &read_dataset, py::arg("path"), "Reads and validates a dataset folder");
  m.def(
      "write_dataset", [](const std::string& path, const Dataset& d) { write_dataset(path, d); }, py::arg("path"),
      py::arg("dataset"), "Writes a dataset folder (created if missing)");
  m.def(
      "simulate",
      [](const std::string& scenario, std::uint64_t seed, int threads) {
        const sim::Scenario s = sim::load_scenario(scenario);
        py::gil_scoped_release release;
        return sim::simulate(s, threads, seed).dataset;
      },
      py::arg("scenario"), py::arg("seed") = 0, py::arg("threads") = 1,
      "Simulates a scenario YAML (seed 0: the scenario's own) into a Dataset, as `mrio simulate` does");

  py::class_<OdometryPipeline>(m, "Pipeline", "The streaming estimator: feed IMU samples and scans in time order")
      .def(py::init([](const Dataset* ds, const std::string& variant, const std::optional<std::string>& config) {
             return std::make_unique<OdometryPipeline>(make_config(ds, variant, config));
           }),
           py::arg("dataset") = nullptr, py::arg("variant") = "milli-rio", py::arg("config") = py::none(),
           "Configured as `mrio run` configures it: the dataset's rig and IMU noise (when given), then the "
           "config YAML file (when given), then the variant")
      .def(
          "feed_imu",
          [](OdometryPipeline& p, std::int64_t t, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel) {
            p.feed_imu(ImuSample{t, gyro, accel});
          },
          py::arg("t_ns"), py::arg("gyro"), py::arg("accel"))
      .def(
          "feed_radar", [](OdometryPipeline& p, const RadarScan& s) { return pose_list(p.feed_radar(s)); },
          py::arg("scan"), "the poses of the scans that became processable, as dicts")
      .def(
          "flush", [](OdometryPipeline& p) { return pose_list(p.flush()); }, "processes what is still buffered")
      .def("map_points", [](const OdometryPipeline& p) {
        const auto pts = p.map_points();
        return rows_of(pts.size(), [&](std::size_t i) -> Eigen::Vector3d { return pts[i]; });
      });

  m.def(
      "run",
      [](const Dataset& ds, const std::string& variant, const std::optional<std::string>& config) {
        const PipelineConfig c = make_config(&ds, variant, config);
        RunResult r;
        {
          py::gil_scoped_release release;
          r = run_dataset(ds, c);
        }
        py::dict d;
        d["variant"] = r.variant;
        d["estimate"] = r.estimate;
        d["evaluation"] = r.evaluated ? py::object(eval_dict(r.eval)) : py::object(py::none());
        d["drift_pct"] = r.drift_pct;
        return d;
      },
      py::arg("dataset"), py::arg("variant") = "milli-rio", py::arg("config") = py::none(),
      "One variant over the whole dataset, as `mrio run --variant` (estimate, and scores against ground truth)");
  m.def(
      "evaluate",
      [](const Trajectory& ref, const Trajectory& est, const std::string& alignment, double max_dt_s,
         std::vector<double> segments) {
        return eval_dict(evaluate(ref, est, make_eval_config(alignment, max_dt_s, std::move(segments))));
      },
      py::arg("reference"), py::arg("estimate"), py::arg("alignment") = "se3", py::arg("max_dt_s") = 0.01,
      py::arg("rpe_segments_m") = std::vector<double>{1.0, 2.0, 5.0}, "ATE and RPE exactly as `mrio eval`");
  m.def("data_dir", &shipped_data_dir, "the shipped data folder (models, scenes, scenarios, radar .cfg files)");
}
