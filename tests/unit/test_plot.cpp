// Figures: each is produced and shows what it should (the colours of its series, its heatmap cells), and
// bad input is refused with a clear error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "estimator/error.hpp"
#include "estimator/runner.hpp"
#include "estimator/text_io.hpp"
#include "sim/scenario.hpp"
#include "tools/plot/chart.hpp"
#include "tools/plot/figures.hpp"

namespace mrio::plot {
namespace {

namespace fs = std::filesystem;

/// Share of pixels within 40 of colour c (RGB), and share of non-white pixels.
std::pair<double, double> coverage(const std::string& path, const Color& c) {
  const cv::Mat img = cv::imread(path);
  EXPECT_FALSE(img.empty()) << path;
  std::size_t hit = 0, ink = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (std::abs(p[2] - c[0]) + std::abs(p[1] - c[1]) + std::abs(p[0] - c[2]) < 40) ++hit;
      if (p[0] < 240 || p[1] < 240 || p[2] < 240) ++ink;
    }
  }
  const double n = static_cast<double>(img.total());
  return {hit / n, ink / n};
}

TEST(Figures, SimulationTopViewShowsTheSceneTheTruthAndThePointsBySource) {
  // GIVEN a short simulated run in the lab
  sim::Scenario s = sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/default_fast.yaml");
  s.duration_s = 5.0;
  const sim::SimulationResult r = sim::simulate(s, 2);
  const fs::path dir = fs::path(MRIO_BINARY_DIR) / "test_plot_sim";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // WHEN mrio simulate's top view is drawn on five frames
  const std::vector<std::array<Eigen::Vector2d, 2>> outline = sim::outline_edges(r.scene);
  ASSERT_GT(outline.size(), 12u);  // the lab's walls at least
  const int n = static_cast<int>(r.dataset.radar.size());
  const auto files =
      write_simulation_topview((dir / "topview").string(), r.scene.name, outline, r.dataset, {n / 6, n / 2, 5 * n / 6});
  // THEN it exists in the three formats, with the scene (grey), the truth (black) and direct points (green)
  ASSERT_EQ(files.size(), 3u);
  for (const auto& f : files) EXPECT_GT(fs::file_size(f), 1000u) << f;
  const std::string png = (dir / "topview.png").string();
  EXPECT_GT(coverage(png, kGray).first, 0.002);
  EXPECT_GT(coverage(png, kBlack).first, 0.001);
  EXPECT_GT(coverage(png, palette(2)).first, 0.0005);
  // AND without walkers nothing is brown (their colour); with them, their paths are
  const double brown_without = coverage(png, palette(5)).first;
  EXPECT_LT(brown_without, 0.0001);
  s.walkers.count = 3;
  const sim::SimulationResult w = sim::simulate(s, 2);
  ASSERT_EQ(w.walker_paths.size(), 3u);
  EXPECT_EQ(w.walker_paths[0].size(), w.dataset.radar.size());
  write_simulation_topview((dir / "walkers").string(), w.scene.name, outline, w.dataset, {n / 2}, w.walker_paths);
  const double brown_with = coverage((dir / "walkers.png").string(), palette(5)).first;
  EXPECT_GT(brown_with, 0.0001);  // 5 s of three thin paths
  EXPECT_GT(brown_with, 3.0 * brown_without);
}

TEST(Figures, RunFiguresShowTruthEstimatesMapAndAssociation) {
  // GIVEN a short simulated run scored for two variants, written as mrio run writes it
  sim::Scenario s = sim::load_scenario(std::string(MRIO_SOURCE_DIR) + "/scenarios/default_fast.yaml");
  s.duration_s = 5.0;
  const Dataset ds = sim::simulate(s, 2).dataset;
  const fs::path dir = fs::path(MRIO_BINARY_DIR) / "test_plot_run";
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_tum((dir / "groundtruth.tum").string(), *ds.groundtruth);
  for (const std::string v : {"milli-rio", "icp", "imu-only"}) {
    const RunResult r = run_dataset(ds, config_for(ds, v));
    fs::create_directories(dir / v);
    write_tum((dir / v / "estimate.tum").string(), r.estimate);
    write_run_extras((dir / v).string(), ds, r);
  }
  // WHEN the figures are drawn
  const auto files = write_run_figures(dir.string());
  // THEN all three exist as PNG, SVG and PDF, with ink on them and the series' own colours
  ASSERT_EQ(files.size(), 9u);
  const auto [icp, ink] = coverage((dir / "topview.png").string(), palette(0));  // icp sorts first
  // Not blank: 0.028-0.04 of the pixels in our runs, most of it the frame, the legend and the map (the share
  // moves with how far the IMU-only path takes the axes); what is drawn is checked colour by colour below.
  EXPECT_GT(ink, 0.02);
  EXPECT_GT(icp, 0.0002);  // mostly under milli-rio, drawn after it
  EXPECT_GT(coverage((dir / "topview.png").string(), {185, 185, 185}).first, 0.002);  // map points
  EXPECT_GT(coverage((dir / "errors.png").string(), palette(2)).first, 0.001);        // milli-rio's curves
  // AND the IMU-only curve, metres above the others, is left out of the error panels (not squeezing them)
  EXPECT_LT(coverage((dir / "errors.png").string(), palette(1)).first, 1e-4);
  // AND the vector copies are real SVG and PDF, set in the DejaVu font
  for (const char* name : {"topview", "errors", "association"}) {
    const std::string svg = read_text_file((dir / (std::string(name) + ".svg")).string());
    const std::string pdf = read_text_file((dir / (std::string(name) + ".pdf")).string());
    EXPECT_NE(svg.find("<svg"), std::string::npos) << name;
    EXPECT_NE(svg.find("glyph"), std::string::npos) << name;  // text as the font's glyphs
    EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u) << name;
    EXPECT_NE(pdf.find("DejaVuSans"), std::string::npos) << name;  // the font embedded
  }
  EXPECT_GT(coverage((dir / "association.png").string(), kRed).first, 0.002);         // current scan
  EXPECT_GT(coverage((dir / "association.png").string(), kBlue).first, 0.0005);  // previous scan (mostly under red)
  // AND the association frame lists matches into the previous scan
  std::ifstream f(dir / "milli-rio" / "association_frame.csv");
  std::string line;
  int matched = 0;
  while (std::getline(f, line))
    if (line.rfind("current,", 0) == 0 && line.substr(line.rfind(',') + 1) != "-1") ++matched;
  EXPECT_GT(matched, 3);
  // AND the map files hold every registered point (16 bytes each after their headers)
  std::size_t rows = 0;
  std::ifstream reg(dir / "milli-rio" / "registered_points.csv");
  while (std::getline(reg, line)) ++rows;
  ASSERT_GT(rows, 100u);
  const std::string pcd = read_text_file((dir / "milli-rio" / "map.pcd").string());
  const std::string ply = read_text_file((dir / "milli-rio" / "map.ply").string());
  EXPECT_NE(pcd.find("POINTS " + std::to_string(rows - 1) + "\nDATA binary\n"), std::string::npos);
  EXPECT_EQ(pcd.size() - (pcd.find("DATA binary\n") + 12), 16 * (rows - 1));
  EXPECT_NE(ply.find("element vertex " + std::to_string(rows - 1) + "\n"), std::string::npos);
  EXPECT_EQ(ply.size() - (ply.find("end_header\n") + 11), 16 * (rows - 1));
}

TEST(Figures, HeatmapColoursEveryCellAndMarksMissingOnes) {
  const std::string path = std::string(MRIO_BINARY_DIR) + "/test_heatmap.png";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  save_heatmap(path, "t", "x", {"a", "b", "c"}, "y", {"1", "2"}, {{0.0, 1.0, 2.0}, {3.0, nan, 5.0}}, "v");
  const auto [dark, ink] = coverage(path, {68, 1, 84});  // viridis at the minimum
  EXPECT_GT(dark, 0.01);
  EXPECT_GT(ink, 0.3);
  EXPECT_THROW(save_heatmap(path, "t", "x", {"a"}, "y", {"1", "2"}, {{0.0}}, "v"), Error);
}

TEST(Figures, EmptyChartsAndUnknownMetricsAreRefused) {
  EXPECT_THROW(Chart("t", "x", "y").save(std::string(MRIO_BINARY_DIR) + "/empty.png"), Error);
  Chart one("t", "x", "y");
  Series line;
  line.x = {0.0, 1.0}, line.y = {0.0, 1.0};
  one.add(line);
  EXPECT_THROW(one.save(std::string(MRIO_BINARY_DIR) + "/chart.jpg"), Error);  // PNG, SVG or PDF only
  EXPECT_THROW(one.save(std::string(MRIO_BINARY_DIR) + "/no_such_dir/chart.png"), Error);
  EXPECT_THROW(write_run_figures(MRIO_BINARY_DIR), Error);  // not a run folder
  EXPECT_THROW(metric_of(sweep::CellResult{}, "speed"), Error);
  const auto t = nice_ticks(0.0, 9.3, 6);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t[1], 2.0);
}

}  // namespace
}  // namespace mrio::plot
