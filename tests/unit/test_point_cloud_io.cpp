// The map files, read back by PCL's own PCD and PLY readers (the definition of both formats as the tools
// users open them with read them).
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "estimator/error.hpp"
#include "estimator/point_cloud_io.hpp"

namespace mrio {
namespace {

std::vector<CloudPoint> random_points(std::size_t n) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  std::vector<CloudPoint> pts(n);
  for (auto& p : pts) {
    const double x = u(rng);
    const double y = u(rng);
    const double z = u(rng);
    p.p = {x, y, z};
    p.intensity = u(rng);
  }
  return pts;
}

void expect_same(const pcl::PointCloud<pcl::PointXYZI>& got, const std::vector<CloudPoint>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(got[i].x, static_cast<float>(want[i].p.x())) << i;
    EXPECT_EQ(got[i].y, static_cast<float>(want[i].p.y())) << i;
    EXPECT_EQ(got[i].z, static_cast<float>(want[i].p.z())) << i;
    EXPECT_EQ(got[i].intensity, static_cast<float>(want[i].intensity)) << i;
  }
}

const std::string kDir = std::string(MRIO_BINARY_DIR) + "/test_point_cloud_io";

TEST(PointCloudIo, PclReadsThePcdFileAsPointXYZI) {
  std::filesystem::create_directories(kDir);
  const auto pts = random_points(257);
  write_pcd(kDir + "/map.pcd", pts);
  pcl::PointCloud<pcl::PointXYZI> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(kDir + "/map.pcd", cloud), 0);
  EXPECT_EQ(cloud.width, 257u);
  EXPECT_EQ(cloud.height, 1u);
  expect_same(cloud, pts);
}

TEST(PointCloudIo, PclReadsThePlyFileAsPointXYZI) {
  std::filesystem::create_directories(kDir);
  const auto pts = random_points(101);
  write_ply(kDir + "/map.ply", pts);
  pcl::PointCloud<pcl::PointXYZI> cloud;
  pcl::PLYReader reader;
  ASSERT_EQ(reader.read(kDir + "/map.ply", cloud), 0);
  expect_same(cloud, pts);
}

TEST(PointCloudIo, EmptyCloudsAreValidFilesAndNonFinitePointsAreRefused) {
  std::filesystem::create_directories(kDir);
  write_pcd(kDir + "/empty.pcd", {});
  pcl::PCLPointCloud2 blob;
  EXPECT_EQ(pcl::io::loadPCDFile(kDir + "/empty.pcd", blob), 0);
  EXPECT_EQ(blob.width * blob.height, 0u);
  auto pts = random_points(3);
  pts[2].p.y() = std::numeric_limits<double>::quiet_NaN();
  try {
    write_ply(kDir + "/nan.ply", pts);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nan.ply: point 2 is not finite"), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_pcd("/nonexistent/dir/map.pcd", random_points(1)), Error);
}

}  // namespace
}  // namespace mrio
