#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "estimator/dataset.hpp"
#include "estimator/error.hpp"
#include "estimator/geometry.hpp"
#include "tests/unit/draw.hpp"

namespace mrio {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(MRIO_BINARY_DIR) / "test_dataset" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Dataset make_dataset(bool with_truth, std::uint32_t seed = 3) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Dataset ds;
  ds.info.source = with_truth ? "simulation" : "recording";
  ds.info.rig.T_body_radar.linear() = so3_exp(Eigen::Vector3d(0.01, -0.02, 0.03));
  ds.info.rig.T_body_radar.translation() = Eigen::Vector3d(0.1, 0.0, 0.05);
  ds.info.rig.T_body_imu.translation() = Eigen::Vector3d(-0.02, 0.01, 0.0);
  ds.info.radar = {"AWR1843", "awr1843_20fps.cfg", 20.0, 0.0431, 22.55, 0.29, 2.28, 120.0, 30.0};
  ds.info.imu = {200.0, 1.7e-4, 1.9e-5, 2.0e-3, 3.0e-3};
  ds.info.provenance = {{"tool", "mrio 0.1.0"}, {"seed", "42"}, {"note", "quotes \" and: colons"}};
  for (int i = 0; i < 400; ++i) {
    ImuSample s;
    s.t = 1'000'000'000LL + i * 5'000'000LL;
    s.gyro = test::draw_zyx(n, n, n, rng) * 0.1;
    s.accel = test::draw_zyx(n, n, n, rng) + Eigen::Vector3d(0.0, 0.0, 9.81);
    ds.imu.push_back(s);
  }
  for (int i = 0; i < 100; ++i) ds.baro.push_back(BaroSample{1'000'000'003LL + i * 20'000'000LL, 100200.0 + n(rng) * 11.0});
  Trajectory gt;
  for (int f = 0; f < 40; ++f) {
    RadarScan scan;
    scan.t = 1'000'000'000LL + f * 50'000'000LL + 17;
    scan.frame = 100 + static_cast<std::uint64_t>(f) + (f >= 7 ? 3 : 0);  // a gap, as dropped frames leave
    const int count = (f % 9 == 4) ? 0 : 5 + (f * 7) % 50;                // some empty frames, as real chips send
    for (int k = 0; k < count; ++k) {
      RadarDetection d;
      d.p_radar = test::draw_zyx(n, n, n, rng).cwiseProduct(Eigen::Vector3d(5.0, 2.0, 0.5));
      d.p_radar.x() = std::abs(d.p_radar.x());
      d.doppler_mps = n(rng);
      d.snr_db = 10 + std::abs(n(rng)) * 10;
      d.noise_db = 60 + n(rng);
      if (with_truth) d.truth = DetectionTruth{static_cast<SourceKind>(k % 6), k % 6 == 3 || k % 6 == 4 ? -1 : k};  // every kind
      scan.detections.push_back(d);
    }
    ds.radar.push_back(scan);
    StampedPose p;
    p.t = scan.t;
    p.p_world = Eigen::Vector3d(0.05 * f, 0.01 * f * f, 0.0);
    p.q_world_body = Eigen::Quaterniond(so3_exp(Eigen::Vector3d(0, 0, 0.02 * f)));
    gt.push_back(p);
  }
  if (with_truth) ds.groundtruth = gt;
  return ds;
}

void expect_equal(const Dataset& a, const Dataset& b) {
  EXPECT_EQ(a.info.format_version, b.info.format_version);
  EXPECT_EQ(a.info.source, b.info.source);
  EXPECT_EQ(a.info.rig.T_body_radar.matrix(), b.info.rig.T_body_radar.matrix());
  EXPECT_EQ(a.info.rig.T_body_imu.matrix(), b.info.rig.T_body_imu.matrix());
  EXPECT_EQ(a.info.radar, b.info.radar);
  EXPECT_EQ(a.info.imu, b.info.imu);
  EXPECT_EQ(a.info.provenance, b.info.provenance);
  ASSERT_EQ(a.imu.size(), b.imu.size());
  for (std::size_t i = 0; i < a.imu.size(); ++i) {
    EXPECT_EQ(a.imu[i].t, b.imu[i].t);
    EXPECT_EQ(a.imu[i].gyro, b.imu[i].gyro);
    EXPECT_EQ(a.imu[i].accel, b.imu[i].accel);
  }
  ASSERT_EQ(a.radar.size(), b.radar.size());
  for (std::size_t i = 0; i < a.radar.size(); ++i) {
    EXPECT_EQ(a.radar[i].t, b.radar[i].t);
    EXPECT_EQ(a.radar[i].frame, b.radar[i].frame);
    ASSERT_EQ(a.radar[i].detections.size(), b.radar[i].detections.size());
    for (std::size_t k = 0; k < a.radar[i].detections.size(); ++k) {
      const auto& da = a.radar[i].detections[k];
      const auto& db = b.radar[i].detections[k];
      EXPECT_EQ(da.p_radar, db.p_radar);
      EXPECT_EQ(da.doppler_mps, db.doppler_mps);
      EXPECT_EQ(da.snr_db, db.snr_db);
      EXPECT_EQ(da.noise_db, db.noise_db);
      EXPECT_EQ(da.truth, db.truth);
    }
  }
  EXPECT_EQ(a.baro, b.baro);
  ASSERT_EQ(a.groundtruth.has_value(), b.groundtruth.has_value());
  if (a.groundtruth) {
    ASSERT_EQ(a.groundtruth->size(), b.groundtruth->size());
    for (std::size_t i = 0; i < a.groundtruth->size(); ++i) {
      EXPECT_EQ((*a.groundtruth)[i].t, (*b.groundtruth)[i].t);
      EXPECT_EQ((*a.groundtruth)[i].p_world, (*b.groundtruth)[i].p_world);
      EXPECT_EQ((*a.groundtruth)[i].q_world_body.coeffs(), (*b.groundtruth)[i].q_world_body.coeffs());
    }
  }
}

TEST(Dataset, SimulatedDatasetRoundTripsExactly) {
  const Dataset ds = make_dataset(true);
  const fs::path d = fresh_dir("sim");
  write_dataset(d.string(), ds);
  expect_equal(ds, read_dataset(d.string()));
}

TEST(Dataset, RecordingWithoutTruthRoundTripsExactly) {
  const Dataset ds = make_dataset(false);
  const fs::path d = fresh_dir("rec");
  write_dataset(d.string(), ds);
  EXPECT_FALSE(fs::exists(d / "groundtruth.tum"));
  const Dataset back = read_dataset(d.string());
  expect_equal(ds, back);
  EXPECT_FALSE(back.radar[3].detections[0].truth.has_value());
}

TEST(Dataset, WritingTwiceGivesSameBytes) {
  const fs::path d1 = fresh_dir("bytes1"), d2 = fresh_dir("bytes2");
  write_dataset(d1.string(), make_dataset(true));
  write_dataset(d2.string(), make_dataset(true));
  for (const char* f : {"dataset.yaml", "imu.csv", "radar_frames.csv", "radar.csv", "groundtruth.tum"}) {
    std::ifstream a(d1 / f), b(d2 / f);
    std::stringstream sa, sb;
    sa << a.rdbuf();
    sb << b.rdbuf();
    EXPECT_EQ(sa.str(), sb.str()) << f;
  }
}

TEST(Dataset, WriterRefusesInconsistentData) {
  Dataset ds = make_dataset(true);
  ds.radar[2].detections[0].truth.reset();
  EXPECT_THROW(write_dataset(fresh_dir("mixed").string(), ds), Error);
  Dataset ds2 = make_dataset(false);
  ds2.imu[5].t = ds2.imu[4].t;
  EXPECT_THROW(write_dataset(fresh_dir("imu_time").string(), ds2), Error);
  Dataset ds3 = make_dataset(false);
  ds3.radar[1].detections[0].snr_db = std::nan("");
  EXPECT_THROW(write_dataset(fresh_dir("nan").string(), ds3), Error);
  Dataset ds4 = make_dataset(false);
  ds4.baro[7].pressure_pa = std::nan("");
  EXPECT_THROW(write_dataset(fresh_dir("baro_nan").string(), ds4), Error);
  Dataset ds5 = make_dataset(false);
  ds5.baro[7].t = ds5.baro[6].t;
  EXPECT_THROW(write_dataset(fresh_dir("baro_time").string(), ds5), Error);
  // A dataset without a barometer leaves no baro.csv of an earlier write behind.
  const fs::path d = fresh_dir("baro_gone");
  write_dataset(d.string(), make_dataset(false));
  ASSERT_TRUE(fs::exists(d / "baro.csv"));
  Dataset none = make_dataset(false);
  none.baro.clear();
  write_dataset(d.string(), none);
  EXPECT_FALSE(fs::exists(d / "baro.csv"));
  EXPECT_TRUE(read_dataset(d.string()).baro.empty());
}

// --- every reader error path, each with its own message naming file and line ---

struct Corruption {
  const char* name;
  const char* file;      // which file to corrupt
  int line;              // 1-based line to replace (0: replace the whole file)
  const char* text;      // replacement
  const char* expected;  // substring of the message, after "<dir>/<file>"
};

class DatasetErrors : public ::testing::TestWithParam<Corruption> {};

void replace_line(const fs::path& p, int line, const std::string& text) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  in.close();
  std::ofstream out(p, std::ios::trunc);
  if (line == 0) {
    out << text;
    return;
  }
  for (std::size_t i = 0; i < lines.size(); ++i) out << (static_cast<int>(i) + 1 == line ? text : lines[i]) << "\n";
}

TEST_P(DatasetErrors, NamesFileLineAndProblem) {
  const Corruption& c = GetParam();
  const fs::path d = fresh_dir(std::string("err_") + c.name);
  write_dataset(d.string(), make_dataset(true));
  replace_line(d / c.file, c.line, c.text);
  try {
    read_dataset(d.string());
    FAIL() << "no error for " << c.name;
  } catch (const Error& e) {
    const std::string expected = (d / c.file).string() + c.expected;
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos)
        << "got: " << e.what() << "\nwanted: " << expected;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, DatasetErrors,
    ::testing::Values(
        Corruption{"imu_header", "imu.csv", 1, "#timestamp [ns],w_RS_S_x [rad s^-1]",
                   ":1: header is missing column 'w_RS_S_y [rad s^-1]' (column 3)"},
        Corruption{"imu_header_name", "imu.csv", 1,
                   "#t,w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m "
                   "s^-2],a_RS_S_z [m s^-2]",
                   ":1: header column 1 is 't', expected 'timestamp [ns]'"},
        Corruption{"imu_fields", "imu.csv", 3, "1005000000,0,0,0,0,0",
                   ":3: expected 7 comma-separated fields, found 6"},
        Corruption{"imu_nan", "imu.csv", 4, "1010000000,0,0,0,0,nan,9.8",
                   ":4: column 'a_RS_S_y [m s^-2]': non-finite value 'nan'"},
        Corruption{"imu_text", "imu.csv", 4, "1010000000,0,zero,0,0,0,9.8",
                   ":4: column 'w_RS_S_y [rad s^-1]': 'zero' is not a number"},
        Corruption{"imu_time_int", "imu.csv", 4, "1.01e9,0,0,0,0,0,9.8",
                   ":4: column 'timestamp [ns]': '1.01e9' is not an integer"},
        Corruption{"imu_backwards", "imu.csv", 5, "1000000000,0,0,0,0,0,9.8",
                   ":5: time 1000000000 ns is not after the previous sample's 1010000000 ns (time must increase)"},
        Corruption{"imu_empty", "imu.csv", 0, "", ": empty file: expected the header row"},
        Corruption{"frames_header", "radar_frames.csv", 1, "t_ns,frame",
                   ":1: header is missing column 'num_detections'"},
        Corruption{"frames_backwards", "radar_frames.csv", 4, "1000000017,102,19",
                   ":4: time 1000000017 ns is not after"},
        Corruption{"frames_number", "radar_frames.csv", 4, "1100000018,101,19",
                   ":4: frame number 101 is not after the previous 101"},
        Corruption{"frames_negative", "radar_frames.csv", 3, "1050000017,101,-2",
                   ":3: column 'num_detections': negative count -2"},
        Corruption{"radar_header", "radar.csv", 1, "t_ns,frame,x,y,z,doppler,snr,noise_db",
                   ":1: header column 7 is 'snr', expected 'snr_db'"},
        Corruption{"radar_extra", "radar.csv", 1, "t_ns,frame,x,y,z,doppler,snr_db,noise_db,source,surface,more",
                   ":1: header has unexpected extra column 'more'"},
        Corruption{"radar_source", "radar.csv", 2, "1000000017,100,1,2,3,0,10,60,ghost,3",
                   ":2: column 'source': 'ghost' is not one of direct, multipath, sidelobe, noise, near_field, actor"},
        Corruption{"radar_inf", "radar.csv", 2, "1000000017,100,1,inf,3,0,10,60,direct,3",
                   ":2: column 'y': non-finite value 'inf'"},
        Corruption{"radar_frame_order", "radar.csv", 2, "1000000017,101,1,2,3,0,10,60,direct,3",
                   ":2: frame 101 out of order: expected a detection of frame 100"},
        Corruption{"radar_time", "radar.csv", 2, "1000000018,100,1,2,3,0,10,60,direct,3",
                   ":2: time 1000000018 ns of frame 100 differs from 1000000017 ns"},
        Corruption{"radar_short", "radar.csv", 0, "t_ns,frame,x,y,z,doppler,snr_db,noise_db,source,surface\n",
                   ":1: end of file: frame 100 has 0 detections"},
        Corruption{"baro_header", "baro.csv", 1, "t_ns,pressure", ":1: header column 2 is 'pressure', expected 'pressure_pa'"},
        Corruption{"baro_negative", "baro.csv", 3, "1000000500,-3", ":3: column 'pressure_pa': -3 Pa is not positive"},
        Corruption{"baro_nan", "baro.csv", 3, "1000000500,nan", ":3: column 'pressure_pa': non-finite value 'nan'"},
        Corruption{"baro_backwards", "baro.csv", 4, "1000000003,100000",
                   ":4: time 1000000003 ns is not after the previous sample's 1020000003 ns (time must increase)"},
        Corruption{"yaml_syntax", "dataset.yaml", 2, "source: [unclosed", ":3: YAML syntax error"},
        Corruption{"yaml_missing", "dataset.yaml", 2, "# no source", ":1: 'source': missing required key"},
        Corruption{"yaml_source", "dataset.yaml", 2, "source: dream", ":2: 'source': 'dream' is not one of"},
        Corruption{"yaml_version", "dataset.yaml", 1, "format_version: 9",
                   ":1: 'format_version': unsupported version 9"},
        Corruption{"yaml_unknown", "dataset.yaml", 1, "format_versoin: 1", ":1: 'format_versoin': unknown key"}),
    [](const ::testing::TestParamInfo<Corruption>& p) { return std::string(p.param.name); });

TEST(Dataset, MissingFileAndFolder) {
  const fs::path d = fresh_dir("missing");
  write_dataset(d.string(), make_dataset(false));
  fs::remove(d / "radar_frames.csv");
  try {
    read_dataset(d.string());
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), (d / "radar_frames.csv").string());
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos);
  }
  EXPECT_THROW(read_dataset((d / "nope").string()), ParseError);
}

std::string write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

TEST(KalibrImu, ReadsTheKeysOfKalibrsImuYaml) {
  // GIVEN the IMU description in the layout of Kalibr's wiki (comments, a rostopic, the rate last)
  const fs::path d = fresh_dir("kalibr");
  const std::string flat = write_text(d / "imu.yaml",
                                      "#Accelerometers\n"
                                      "accelerometer_noise_density: 1.86e-03   #Noise density (continuous-time)\n"
                                      "accelerometer_random_walk:   4.33e-04   #Bias random walk\n\n"
                                      "#Gyroscopes\n"
                                      "gyroscope_noise_density:     1.87e-04   #Noise density (continuous-time)\n"
                                      "gyroscope_random_walk:       2.66e-05   #Bias random walk\n\n"
                                      "rostopic:                    /vectornav/IMU      #the IMU ROS topic\n"
                                      "update_rate:                 400.0      #Hz (for discretization of the values above)\n");
  // THEN each density lands in its own field
  const ImuNoise n = read_kalibr_imu(flat);
  EXPECT_EQ(n.accelerometer_noise_density, 1.86e-03);
  EXPECT_EQ(n.accelerometer_random_walk, 4.33e-04);
  EXPECT_EQ(n.gyroscope_noise_density, 1.87e-04);
  EXPECT_EQ(n.gyroscope_random_walk, 2.66e-05);
  EXPECT_EQ(n.update_rate_hz, 400.0);
  // AND Kalibr's results file (the same keys under imu0, with its extrinsic and model) reads the same
  const std::string nested = write_text(d / "results-imu.yaml",
                                        "imu0:\n  T_i_b:\n  - [1.0, 0.0, 0.0, 0.0]\n  - [0.0, 1.0, 0.0, 0.0]\n"
                                        "  - [0.0, 0.0, 1.0, 0.0]\n  - [0.0, 0.0, 0.0, 1.0]\n"
                                        "  accelerometer_noise_density: 1.86e-03\n  accelerometer_random_walk: 4.33e-04\n"
                                        "  gyroscope_noise_density: 1.87e-04\n  gyroscope_random_walk: 2.66e-05\n"
                                        "  model: calibrated\n  rostopic: /imu0\n  time_offset: 0.0\n  update_rate: 400.0\n");
  EXPECT_EQ(read_kalibr_imu(nested), n);
  // AND what we write reads back exactly
  const ImuNoise odd{199.7, 1.0 / 3.0, 2e-7, 0.1 + 0.2, 7.5e-5};
  write_kalibr_imu((d / "out.yaml").string(), odd);
  EXPECT_EQ(read_kalibr_imu((d / "out.yaml").string()), odd);
}

TEST(KalibrImu, MissingNegativeOrNonNumericValuesAreNamed) {
  const fs::path d = fresh_dir("kalibr_bad");
  const std::string bad = write_text(d / "imu.yaml",
                                     "accelerometer_noise_density: 1.86e-03\n"
                                     "accelerometer_random_walk: -4.33e-04\n"
                                     "gyroscope_noise_density: fast\n"
                                     "update_rate: 200\n");
  try {
    (void)read_kalibr_imu(bad);
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(bad + ":2: 'accelerometer_random_walk': must not be negative"), std::string::npos) << m;
    EXPECT_NE(m.find(bad + ":3: 'gyroscope_noise_density': 'fast' is not a number"), std::string::npos) << m;
    EXPECT_NE(m.find("'gyroscope_random_walk': missing required key"), std::string::npos) << m;
  }
  EXPECT_THROW((void)read_kalibr_imu(write_text(d / "list.yaml", "- 1\n- 2\n")), Error);
  EXPECT_THROW((void)read_kalibr_imu(write_text(d / "zero_rate.yaml",
                                                "accelerometer_noise_density: 1\naccelerometer_random_walk: 1\n"
                                                "gyroscope_noise_density: 1\ngyroscope_random_walk: 1\nupdate_rate: 0\n")),
               Error);
}

TEST(Dataset, YamlCollectsEveryBadKeyAtOnce) {
  const fs::path d = fresh_dir("yaml_many");
  write_dataset(d.string(), make_dataset(false));
  std::ofstream(d / "dataset.yaml", std::ios::trunc) << "format_version: 1\nsource: recording\n"
                                                        "rig:\n  T_body_radar: [[1,0],[0,1]]\n"
                                                        "radar: {frame_rate_hz: fast}\n"
                                                        "imu: {update_rate: 200}\n";
  try {
    read_dataset_info((d / "dataset.yaml").string());
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(":4: 'rig.T_body_radar': expected 4 rows"), std::string::npos) << m;
    EXPECT_NE(m.find(":4: 'rig.T_body_imu': missing required key"), std::string::npos) << m;
    EXPECT_NE(m.find(":5: 'radar.frame_rate_hz': 'fast' is not a number"), std::string::npos) << m;
    EXPECT_NE(m.find(":6: 'imu.gyroscope_noise_density': missing required key"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace mrio

namespace mrio {
namespace {

TEST(DatasetRepair, CutRecordingLosesOnlyTheFrameInFlight) {
  // GIVEN a recording that died mid-write: the detection rows of the next frame written (the last one cut
  // mid-number) but not its frame row, and the last IMU row cut too
  const Dataset ds = make_dataset(false);
  const fs::path d = fresh_dir("cut");
  write_dataset(d.string(), ds);
  RadarScan next = ds.radar.back();
  next.t += 50000000;
  next.frame += 1;
  std::string rows;
  append_detection_rows(rows, next, false);
  rows.resize(rows.size() - 7);
  std::ofstream(d / "radar.csv", std::ios::app) << rows;
  std::ofstream(d / "imu.csv", std::ios::app) << "123456789012,0.1,0.2";
  std::ofstream(d / "baro.csv", std::ios::app) << "123456789012,1002";
  EXPECT_THROW(read_dataset(d.string()), ParseError);
  // WHEN it is repaired
  const DatasetRepair rep = repair_dataset_tail(d.string());
  // THEN the strict reader accepts it and every complete frame and sample is there, unchanged
  EXPECT_TRUE(rep.changed());
  EXPECT_EQ(rep.orphan_detections, next.detections.size() - 1);
  EXPECT_GT(rep.radar_bytes_cut, 0u);
  EXPECT_EQ(rep.imu_bytes_cut, std::string("123456789012,0.1,0.2").size());
  EXPECT_EQ(rep.frames_bytes_cut, 0u);
  EXPECT_EQ(rep.baro_bytes_cut, std::string("123456789012,1002").size());
  expect_equal(ds, read_dataset(d.string()));
  // AND a second repair (or one of an intact dataset) changes nothing
  EXPECT_FALSE(repair_dataset_tail(d.string()).changed());
}

TEST(DatasetRepair, FrameRowCutMidLineDropsThatFrameOnly) {
  const Dataset ds = make_dataset(false);
  const fs::path d = fresh_dir("cut_frame_row");
  Dataset shorter = ds;
  shorter.radar.pop_back();
  write_dataset(d.string(), shorter);
  std::string rows, frame;
  append_detection_rows(rows, ds.radar.back(), false);
  append_frame_row(frame, ds.radar.back());
  std::ofstream(d / "radar.csv", std::ios::app) << rows;
  std::ofstream(d / "radar_frames.csv", std::ios::app) << frame.substr(0, frame.size() - 2);
  const DatasetRepair rep = repair_dataset_tail(d.string());
  EXPECT_EQ(rep.orphan_detections, ds.radar.back().detections.size());
  EXPECT_EQ(read_dataset(d.string()).radar.size(), ds.radar.size() - 1);
}

}  // namespace
}  // namespace mrio
