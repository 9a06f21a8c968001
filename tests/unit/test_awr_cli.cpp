// The CLI upload against the emulated firmware over a pseudo-terminal.
#include <gtest/gtest.h>

#include "estimator/error.hpp"
#include "hardware/awr_cli.hpp"
#include "hardware/emulator.hpp"

namespace mrio::hw {
namespace {

const std::string kCfg = std::string(MRIO_SOURCE_DIR) + "/hardware/configs/awr1843_milli_rio_20fps.cfg";

TEST(AwrCli, UploadsAShippedConfigLineByLine) {
  CliEmulator device;
  SerialPort cli(device.cli_path(), 115200);
  const RadarConfig cfg = read_radar_cfg(kCfg);
  upload_config(cli, cfg);
  const auto got = device.received();
  ASSERT_EQ(got.size(), cfg.commands.size());  // the file already starts with sensorStop, flushCfg
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], cfg.commands[i].text);
  EXPECT_TRUE(device.sensor_started());
}

TEST(AwrCli, AddsStopFlushAndStartWhenTheFileLacksThem) {
  CliEmulator device;
  SerialPort cli(device.cli_path(), 115200);
  RadarConfig cfg = read_radar_cfg(kCfg);
  cfg.commands.erase(cfg.commands.begin(), cfg.commands.begin() + 2);
  cfg.commands.pop_back();
  upload_config(cli, cfg);
  const auto got = device.received();
  EXPECT_EQ(got.front(), "sensorStop");
  EXPECT_EQ(got[1], "flushCfg");
  EXPECT_EQ(got.back(), "sensorStart");
}

TEST(AwrCli, StopsAtTheFirstRejectedLineNamingFileLineAndTheDevicesWords) {
  CliEmulator device;
  SerialPort cli(device.cli_path(), 115200);
  RadarConfig cfg = read_radar_cfg(kCfg);
  cfg.commands.insert(cfg.commands.begin() + 5, CfgLine{42, "frobnicate 1 2"});
  try {
    upload_config(cli, cfg);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(
        std::string(e.what()).find(kCfg + ":42: the device rejected 'frobnicate 1 2': 'frobnicate' is not recognized"),
        std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(device.sensor_started());
  EXPECT_EQ(device.received().size(), 6u);  // nothing after the bad line
  EXPECT_NE(firmware_answer("channelCfg 15 7").find("Error"), std::string::npos);
}

TEST(AwrCli, SilentDeviceTimesOutWithFileAndLine) {
  CliEmulator device(true);
  SerialPort cli(device.cli_path(), 115200);
  try {
    upload_config(cli, read_radar_cfg(kCfg), 100);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(":9: no prompt from the device within 100 ms after 'sensorStop'"),
              std::string::npos)
        << e.what();
  }
}

TEST(AwrCli, UnpluggedDeviceIsReportedAsADisconnect) {
  auto device = std::make_unique<CliEmulator>();
  SerialPort cli(device->cli_path(), 921600);
  device.reset();  // unplugged
  char buf[16];
  EXPECT_THROW(
      {
        for (int i = 0; i < 10; ++i) cli.read_some(buf, sizeof buf, 50);
      },
      SerialError);
}

TEST(SerialPort, OpenErrorsNameTheDevice) {
  try {
    SerialPort p("/dev/nonexistent-radar", 115200);
    FAIL();
  } catch (const SerialError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/nonexistent-radar: cannot open"), std::string::npos);
  }
  CliEmulator device;
  EXPECT_THROW(SerialPort(device.cli_path(), 12345), SerialError);  // unsupported baud rate
}

}  // namespace
}  // namespace mrio::hw
