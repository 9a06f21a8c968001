#include "estimator/state.hpp"

#include "estimator/geometry.hpp"

namespace mrio {

int block_size(StateBlock b) {
  return b == StateBlock::kTimeOffset || b == StateBlock::kBaroBias || b == StateBlock::kMapHeight ||
                 b == StateBlock::kMapClimb || b == StateBlock::kFloorHeight
             ? 1
             : 3;
}

std::string_view block_name(StateBlock b) {
  switch (b) {
    case StateBlock::kPosition: return "position";
    case StateBlock::kAttitude: return "attitude";
    case StateBlock::kVelocity: return "velocity";
    case StateBlock::kGyroBias: return "gyro_bias";
    case StateBlock::kAccelBias: return "accel_bias";
    case StateBlock::kTimeOffset: return "time_offset";
    case StateBlock::kExtrinsicRotation: return "extrinsic_rotation";
    case StateBlock::kExtrinsicTranslation: return "extrinsic_translation";
    case StateBlock::kBaroBias: return "baro_bias";
    case StateBlock::kMapHeight: return "map_height";
    case StateBlock::kMapClimb: return "map_climb";
    case StateBlock::kFloorHeight: return "floor_height";
  }
  return "?";
}

StateLayout::StateLayout(bool accel_bias, bool time_offset, bool extrinsic, bool baro_bias, bool map_height,
                         bool map_climb, bool floor_height) {
  offset_.fill(-1);
  const bool active[kStateBlocks] = {true,      true,      true,      true,       accel_bias, time_offset,
                                     extrinsic, extrinsic, baro_bias, map_height, map_climb,  floor_height};
  for (int i = 0; i < kStateBlocks; ++i) {
    if (!active[i]) continue;
    offset_[static_cast<std::size_t>(i)] = dim_;
    dim_ += block_size(static_cast<StateBlock>(i));
  }
}

std::vector<StateBlock> StateLayout::blocks() const {
  std::vector<StateBlock> out;
  for (int i = 0; i < kStateBlocks; ++i)
    if (offset_[static_cast<std::size_t>(i)] >= 0) out.push_back(static_cast<StateBlock>(i));
  return out;
}

StateVec per_block(const StateLayout& L, const std::array<double, kStateBlocks>& values) {
  StateVec v = StateVec::Zero(L.dim());
  for (StateBlock b : L.blocks())
    v.segment(L.offset(b), block_size(b)).setConstant(values[static_cast<std::size_t>(b)]);
  return v;
}

Eigen::Isometry3d NavState::T_world_body() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q_world_body.toRotationMatrix();
  T.translation() = p_world;
  return T;
}

Eigen::Isometry3d NavState::T_map_body() const {
  Eigen::Isometry3d T = T_world_body();
  T.translation().z() += map_height_m;
  return T;
}

Eigen::Isometry3d NavState::T_body_radar() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q_body_radar.toRotationMatrix();
  T.translation() = p_body_radar;
  return T;
}

NavState boxplus(const NavState& x, const StateVec& d, const StateLayout& L) {
  NavState y = x;
  y.p_world = x.p_world + d.segment<3>(L.offset(StateBlock::kPosition));
  y.q_world_body =
      (x.q_world_body * Eigen::Quaterniond(so3_exp(d.segment<3>(L.offset(StateBlock::kAttitude))))).normalized();
  y.v_world = x.v_world + d.segment<3>(L.offset(StateBlock::kVelocity));
  y.b_g = x.b_g + d.segment<3>(L.offset(StateBlock::kGyroBias));
  if (L.has(StateBlock::kAccelBias)) y.b_a = x.b_a + d.segment<3>(L.offset(StateBlock::kAccelBias));
  if (L.has(StateBlock::kTimeOffset)) y.time_offset_s = x.time_offset_s + d[L.offset(StateBlock::kTimeOffset)];
  if (L.has(StateBlock::kExtrinsicRotation))
    y.q_body_radar =
        (x.q_body_radar * Eigen::Quaterniond(so3_exp(d.segment<3>(L.offset(StateBlock::kExtrinsicRotation)))))
            .normalized();
  if (L.has(StateBlock::kExtrinsicTranslation))
    y.p_body_radar = x.p_body_radar + d.segment<3>(L.offset(StateBlock::kExtrinsicTranslation));
  if (L.has(StateBlock::kBaroBias)) y.baro_bias_m = x.baro_bias_m + d[L.offset(StateBlock::kBaroBias)];
  if (L.has(StateBlock::kMapHeight)) y.map_height_m = x.map_height_m + d[L.offset(StateBlock::kMapHeight)];
  if (L.has(StateBlock::kMapClimb)) y.map_climb = x.map_climb + d[L.offset(StateBlock::kMapClimb)];
  if (L.has(StateBlock::kFloorHeight)) y.floor_height_m = x.floor_height_m + d[L.offset(StateBlock::kFloorHeight)];
  return y;
}

StateVec boxminus(const NavState& a, const NavState& b, const StateLayout& L) {
  StateVec d(L.dim());
  d.segment<3>(L.offset(StateBlock::kPosition)) = a.p_world - b.p_world;
  d.segment<3>(L.offset(StateBlock::kAttitude)) =
      so3_log((b.q_world_body.conjugate() * a.q_world_body).toRotationMatrix());
  d.segment<3>(L.offset(StateBlock::kVelocity)) = a.v_world - b.v_world;
  d.segment<3>(L.offset(StateBlock::kGyroBias)) = a.b_g - b.b_g;
  if (L.has(StateBlock::kAccelBias)) d.segment<3>(L.offset(StateBlock::kAccelBias)) = a.b_a - b.b_a;
  if (L.has(StateBlock::kTimeOffset)) d[L.offset(StateBlock::kTimeOffset)] = a.time_offset_s - b.time_offset_s;
  if (L.has(StateBlock::kExtrinsicRotation))
    d.segment<3>(L.offset(StateBlock::kExtrinsicRotation)) =
        so3_log((b.q_body_radar.conjugate() * a.q_body_radar).toRotationMatrix());
  if (L.has(StateBlock::kExtrinsicTranslation))
    d.segment<3>(L.offset(StateBlock::kExtrinsicTranslation)) = a.p_body_radar - b.p_body_radar;
  if (L.has(StateBlock::kBaroBias)) d[L.offset(StateBlock::kBaroBias)] = a.baro_bias_m - b.baro_bias_m;
  if (L.has(StateBlock::kMapHeight)) d[L.offset(StateBlock::kMapHeight)] = a.map_height_m - b.map_height_m;
  if (L.has(StateBlock::kMapClimb)) d[L.offset(StateBlock::kMapClimb)] = a.map_climb - b.map_climb;
  if (L.has(StateBlock::kFloorHeight)) d[L.offset(StateBlock::kFloorHeight)] = a.floor_height_m - b.floor_height_m;
  return d;
}

NavState weighted_mean(const std::vector<NavState>& xs, const std::vector<double>& w, const NavState& start,
                       const StateLayout& L) {
  NavState m = start;
  const int ia = L.offset(StateBlock::kAttitude), ie = L.offset(StateBlock::kExtrinsicRotation);
  for (int iter = 0; iter < 10; ++iter) {
    StateVec mean = StateVec::Zero(L.dim());
    for (std::size_t i = 0; i < xs.size(); ++i) mean += w[i] * boxminus(xs[i], m, L);
    m = boxplus(m, mean, L);
    const double rot = mean.segment<3>(ia).norm() + (ie >= 0 ? mean.segment<3>(ie).norm() : 0.0);
    if (rot < 1e-12) break;
  }
  return m;
}

NavState advance(const NavState& x, double tau, const Eigen::Vector3d& gyro_body, const Eigen::Vector3d& accel_body,
                 double gravity_mps2) {
  if (tau == 0.0) return x;
  NavState y = x;
  const Eigen::Vector3d a_world =
      x.q_world_body * (accel_body - x.b_a) - Eigen::Vector3d(0.0, 0.0, gravity_mps2);
  y.p_world = x.p_world + x.v_world * tau + 0.5 * a_world * tau * tau;
  y.v_world = x.v_world + a_world * tau;
  y.q_world_body = (x.q_world_body * Eigen::Quaterniond(so3_exp((gyro_body - x.b_g) * tau))).normalized();
  return y;
}

}  // namespace mrio
