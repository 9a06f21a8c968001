// The cloud statistics of `mrio stats` on constructed datasets whose every statistic is known by design.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator/cloud_stats.hpp"

namespace mrio {
namespace {

const Eigen::Vector3d kOutliers[] = {{4, 1, 0}, {4, 1.3, 0}, {3, -2.5, 0}};

RadarDetection det(const Eigen::Vector3d& p, double doppler, double snr) {
  RadarDetection d;
  d.p_radar = p;
  d.doppler_mps = doppler;
  d.snr_db = snr;
  return d;
}

// Frames 0-9: a still sensor, 20 points of which 15 stay put and 5 move 0.5 m each frame; frame 5 adds a
// point 3 bins off zero, frame 7 one at 0.5 m. Frames 10-19: the radar moving at 1 m/s along x past 30
// static points (Doppler -u.v +- 0.02 m/s), and three points 0.8 m/s off it: two 0.3 m apart, one alone.
Dataset constructed(double bin) {
  Dataset ds;
  ds.info.radar.radial_velocity_resolution_mps = bin;
  const Eigen::Vector3d v(1.0, 0.0, 0.0);
  for (int k = 0; k < 20; ++k) {
    RadarScan s;
    s.t = 1'000'000'000 + k * 100'000'000LL;
    s.frame = static_cast<std::uint64_t>(k);
    if (k < 10) {
      for (int i = 0; i < 20; ++i) {
        const double shift = i < 15 ? 0.0 : 0.5 * k;
        s.detections.push_back(det(Eigen::Vector3d(2.0 + 0.2 * i + shift, -1.0 + 0.1 * i, 0.1), 0.0, 30.0));
      }
      if (k == 5) s.detections.push_back(det(Eigen::Vector3d(3.0, 1.0, 0.0), 3 * bin, 30.0));
      if (k == 7) s.detections.push_back(det(Eigen::Vector3d(0.5, 0.0, 0.0), 0.0, 30.0));
    } else {
      for (int i = 0; i < 30; ++i) {
        const double az = -0.9 + 0.06 * i;
        const Eigen::Vector3d p = (2.0 + 0.1 * i) * Eigen::Vector3d(std::cos(az), std::sin(az), 0.05 * (i % 3));
        s.detections.push_back(det(p, -p.normalized().dot(v) + (i % 2 ? 0.02 : -0.02), 10.0 + i % 5));
      }
      for (const auto& p : kOutliers) s.detections.push_back(det(p, -p.normalized().dot(v) + 0.8, 14.0));
    }
    ds.radar.push_back(s);
  }
  return ds;
}

TEST(CloudStats, EveryStatisticOfAConstructedDatasetIsTheOneBuiltIn) {
  const Dataset ds = constructed(0.1);
  const CloudStats s = compute_cloud_stats(ds);
  EXPECT_EQ(s.frames, 20u);
  EXPECT_EQ(s.frames_still, 10u);
  EXPECT_EQ(s.frames_moving, 10u);
  EXPECT_DOUBLE_EQ(s.points_per_frame_still, 20.2);
  EXPECT_DOUBLE_EQ(s.points_per_frame_moving, 33.0);
  // 15 of 20 points persist between still frames (the extra points of frames 5 and 7 do not)
  EXPECT_NEAR(s.persistence_still, (9 * 15.0) / (9 * 20.0 + 2), 1e-12);
  EXPECT_NEAR(s.off_zero_share_still, 1.0 / 202, 1e-12);
  EXPECT_NEAR(s.near_share, 1.0 / (202 + 330), 1e-12);
  EXPECT_NEAR(s.doppler_residual_rms_mps, 0.02, 2e-3);
  EXPECT_NEAR(s.outlier_share_moving, 3.0 / 33, 1e-12);
  EXPECT_NEAR(s.outliers_clustered, 2.0 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(s.snr_floor_db, 10.0);
  EXPECT_DOUBLE_EQ(s.median_snr_above_floor_moving_db, 2.0);  // 0..4 dB evenly, the outliers at 4
  EXPECT_NEAR(s.share_within_3db_of_floor_moving, 24.0 / 33, 1e-12);
  // the moving frames' ranges and azimuths as built
  std::vector<double> az;
  for (int i = 0; i < 30; ++i) az.push_back((-0.9 + 0.06 * i) * 180 / M_PI);
  for (const auto& p : kOutliers) az.push_back(std::atan2(p.y(), p.x()) * 180 / M_PI);
  double mean = 0, sq = 0;
  for (double a : az) mean += a / static_cast<double>(az.size());
  for (double a : az) sq += (a - mean) * (a - mean) / static_cast<double>(az.size());
  EXPECT_NEAR(s.azimuth_sd_moving_deg, std::sqrt(sq), 1e-9);
  std::vector<double> el;
  for (int i = 0; i < 30; ++i)
    el.push_back(std::asin(0.05 * (i % 3) / std::sqrt(1 + 0.0025 * (i % 3) * (i % 3))) * 180 / M_PI);
  for (std::size_t i = 0; i < 3; ++i) el.push_back(0.0);
  mean = sq = 0;
  for (double e : el) mean += e / static_cast<double>(el.size());
  for (double e : el) sq += (e - mean) * (e - mean) / static_cast<double>(el.size());
  EXPECT_NEAR(s.elevation_sd_moving_deg, std::sqrt(sq), 1e-9);
  EXPECT_GT(s.median_range_moving_m, 3.0);
  EXPECT_LT(s.median_range_moving_m, 4.0);
  EXPECT_DOUBLE_EQ(s.persistence_moving, 1.0);  // the moving frames are built identical to each other
}

TEST(CloudStats, TheDopplerBinComesFromTheDataWhenTheDatasetDoesNotSayIt) {
  Dataset ds = constructed(0.125);
  ds.info.radar.radial_velocity_resolution_mps = 0.0;
  // quantise the moving frames' Doppler to whole bins, as the chip reports it
  for (auto& s : ds.radar)
    for (auto& d : s.detections) d.doppler_mps = 0.125 * std::round(d.doppler_mps / 0.125);
  CloudStats s = compute_cloud_stats(ds);
  EXPECT_TRUE(s.doppler_bin_inferred);
  EXPECT_DOUBLE_EQ(s.doppler_bin_mps, 0.125);
  EXPECT_NEAR(s.off_zero_share_still, 1.0 / 202, 1e-12);
  // Doppler that is not on whole bins gives no bin and no off-zero share
  ds.radar[12].detections[0].doppler_mps += 0.03;
  s = compute_cloud_stats(ds);
  EXPECT_TRUE(std::isnan(s.doppler_bin_mps));
  EXPECT_TRUE(std::isnan(s.off_zero_share_still));
  const std::string table = format_cloud_stats({"a"}, {s});
  EXPECT_NE(table.find("| Doppler bin [m/s] | unknown |"), std::string::npos) << table;
  EXPECT_NE(table.find("| points off zero Doppler, still [share] | - |"), std::string::npos) << table;
}

// 40 frames of 12 points on whole range bins of 0.08 m less a 0.03 m bias; in every frame points 0-3 are two pairs
// (one bin apart, the same Doppler, 1 deg apart), point 4 is one bin from point 5 but 20 deg away, point 6 one bin from
// point 7 at another Doppler, and the rest stand alone.
Dataset range_binned() {
  Dataset ds;
  const double step = 0.08, bias = 0.03;
  auto at = [&](int bin, double az_deg, double doppler) {
    const double r = bin * step - bias, a = az_deg * M_PI / 180;
    return det(Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0), doppler, 12.0);
  };
  for (int k = 0; k < 40; ++k) {
    RadarScan s;
    s.t = 1'000'000'000 + k * 100'000'000LL;
    s.frame = static_cast<std::uint64_t>(k);
    const int b = 20 + k;  // every frame at other bins: the data reads many distinct ranges
    s.detections = {at(b, 0, 0.5),       at(b + 1, 1, 0.5),   at(b + 40, -10, -0.3), at(b + 41, -11, -0.3),
                    at(b + 70, 30, 0.2), at(b + 71, 50, 0.2), at(b + 90, -30, 0.1),  at(b + 91, -30, 0.2),
                    at(b + 3, 60, 0.5),  at(b + 9, 0, 0.5),   at(b + 130, 5, 0.0),   at(b + 150, -5, 0.0)};
    ds.radar.push_back(s);
  }
  return ds;
}

TEST(CloudStats, RangePairsAreOneReturnInTwoAdjacentRangeBins) {
  Dataset ds = range_binned();
  // GIVEN no range resolution in dataset.yaml: the step comes from the data, bias and all
  CloudStats s = compute_cloud_stats(ds);
  EXPECT_TRUE(s.range_step_inferred);
  EXPECT_NEAR(s.range_step_m, 0.08, 1e-5);
  EXPECT_DOUBLE_EQ(s.range_pair_share, 4.0 / 12);
  // AND given it, the dataset's own
  ds.info.radar.range_resolution_m = 0.08;
  s = compute_cloud_stats(ds);
  EXPECT_FALSE(s.range_step_inferred);
  EXPECT_DOUBLE_EQ(s.range_pair_share, 4.0 / 12);
  // AND ranges on no common step give neither
  ds.info.radar.range_resolution_m = 0.0;
  for (auto& f : ds.radar) f.detections[9].p_radar *= 1.0 + 0.013 * static_cast<double>(f.frame % 7);
  s = compute_cloud_stats(ds);
  EXPECT_TRUE(std::isnan(s.range_step_m));
  EXPECT_TRUE(std::isnan(s.range_pair_share));
  const std::string table = format_cloud_stats({"a"}, {s});
  EXPECT_NE(table.find("| range step [m] | unknown |"), std::string::npos) << table;
}

TEST(CloudStats, AnEmptyDatasetHasNoStatisticsRatherThanZeros) {
  const CloudStats s = compute_cloud_stats(Dataset{});
  EXPECT_EQ(s.frames, 0u);
  EXPECT_TRUE(std::isnan(s.points_per_frame_moving));
  EXPECT_TRUE(std::isnan(s.persistence_still));
  EXPECT_TRUE(std::isnan(s.snr_floor_db));
}

}  // namespace
}  // namespace mrio
