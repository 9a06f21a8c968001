#include "estimator/updaters/updater.hpp"

namespace mrio {

NavState at_scan_time(const NavState& x, const ScanContext& ctx) {
  // The scan was taken at radar stamp - offset; this sigma point's offset puts that (its offset - the
  // used one) before t1.
  return advance(x, -(x.time_offset_s - ctx.time_offset_s), ctx.imu_now.gyro, ctx.imu_now.accel, ctx.gravity_mps2);
}

UpdaterResult result_of(std::string_view name, const UpdateResult& u) {
  UpdaterResult r;
  r.name = name;
  r.attempted = true;
  r.accepted = u.accepted;
  r.nis = u.mahalanobis2;
  r.dof = u.dof;
  if (!u.accepted) r.reason = u.status == UpdateStatus::kGated ? "gated" : "numerical";
  return r;
}

UpdaterResult not_attempted(std::string_view name) {
  UpdaterResult r;
  r.name = name;
  return r;
}

UpdaterResult refused(std::string_view name, std::string_view reason) {
  UpdaterResult r;
  r.name = name;
  r.attempted = true;
  r.reason = reason;
  return r;
}

}  // namespace mrio
