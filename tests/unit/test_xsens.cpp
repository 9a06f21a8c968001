#include <gtest/gtest.h>

#include "hardware/xsens.hpp"

namespace mrio::hw {
namespace {

XsensSample sample(std::uint16_t counter) {
  XsensSample s;
  s.packet_counter = counter;
  s.sample_time_fine = 10000u * counter;
  s.acceleration = Eigen::Vector3d(0.1 * counter, -0.2, 9.81);
  s.rate_of_turn = Eigen::Vector3d(0.01, 0.02 * counter, -0.03);
  return s;
}

std::vector<std::uint8_t> stream(int n) {
  std::vector<std::uint8_t> out;
  for (int i = 0; i < n; ++i) {
    const auto m = encode_mtdata2(sample(static_cast<std::uint16_t>(65530 + i)));  // counter wraps
    out.insert(out.end(), m.begin(), m.end());
  }
  return out;
}

TEST(Xsens, EncodedMessagesDecodeWithTheirFieldsAndAValidChecksum) {
  const auto m = encode_mtdata2(sample(7));
  EXPECT_EQ(m[0], 0xFA);
  EXPECT_EQ(m[1], 0xFF);
  EXPECT_EQ(m[2], 0x36);
  unsigned sum = 0;
  for (std::size_t i = 1; i < m.size(); ++i) sum += m[i];
  EXPECT_EQ(sum % 256, 0u);
  XsensParser p;
  p.feed(m.data(), m.size());
  const auto s = p.next();
  ASSERT_TRUE(s);
  EXPECT_EQ(*s->packet_counter, 7);
  EXPECT_EQ(*s->sample_time_fine, 70000u);
  EXPECT_NEAR((*s->acceleration - sample(7).acceleration.value()).norm(), 0.0, 1e-6);
  EXPECT_NEAR((*s->rate_of_turn - sample(7).rate_of_turn.value()).norm(), 0.0, 1e-7);
  EXPECT_TRUE(to_imu_sample(*s, 5));
}

// XDI_BaroPressure as the Xsens MT Low-Level Communication Protocol defines it: data id 0x3010, a uint32 in
// pascals, big-endian like every MTData2 field. Built by hand here, not by our encoder.
TEST(Xsens, BarometerPressureIsTheUint32OfDataId3010) {
  const std::vector<std::uint8_t> payload = {0x10, 0x20, 0x02, 0x00, 0x05,               // packet counter 5
                                             0x30, 0x10, 0x04, 0x00, 0x01, 0x87, 0x8D};  // 0x0001878D = 100237 Pa
  XsensParser p;
  const auto m = encode_xbus(0x36, payload);
  p.feed(m.data(), m.size());
  const auto s = p.next();
  ASSERT_TRUE(s);
  EXPECT_EQ(*s->packet_counter, 5);
  ASSERT_TRUE(s->baro_pressure_pa);
  EXPECT_EQ(*s->baro_pressure_pa, 100237u);
  EXPECT_FALSE(to_imu_sample(*s, 1));  // no acceleration or rate: not an IMU sample
  // Our encoder writes the same bytes.
  XsensSample e;
  e.packet_counter = 5;
  e.baro_pressure_pa = 100237;
  EXPECT_EQ(encode_mtdata2(e), m);
  // The outputs ask for it only when a rate is given.
  EXPECT_EQ(milli_rio_outputs(200).size(), 4u);
  EXPECT_EQ(milli_rio_outputs(200, 50).back(), (XsensOutput{0x3010, 50}));
}

TEST(Xsens, ResyncsAfterGarbageAndBadChecksumsLosingOnlyTheDamagedMessage) {
  auto bytes = stream(10);
  const std::size_t msg = encode_mtdata2(sample(0)).size();
  bytes[3 * msg + 10] ^= 0x40;  // damage message 3
  const std::vector<std::uint8_t> junk = {0x12, 0xFA, 0x00, 0x99, 0xFA};
  bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(6 * msg), junk.begin(), junk.end());
  XsensParser p;
  std::vector<XsensSample> got;
  for (std::uint8_t b : bytes) {  // byte by byte, as a serial port delivers
    p.feed(&b, 1);
    while (auto s = p.next()) got.push_back(*s);
  }
  ASSERT_EQ(got.size(), 9u);
  EXPECT_EQ(p.stats().bad_checksums, 1u);
  EXPECT_EQ(p.stats().counter_gaps, 1u);  // the lost message shows as one missing count
  EXPECT_GT(p.stats().skipped_bytes, 0u);
  for (const auto& s : got) EXPECT_NE(*s.packet_counter, static_cast<std::uint16_t>(65533));
}

}  // namespace
}  // namespace mrio::hw

namespace mrio::hw {
namespace {

TEST(Xbus, OutputConfigurationRoundTripsAndControlMessagesQueueBesideData) {
  const auto outs = milli_rio_outputs(200);
  ASSERT_EQ(outs.size(), 4u);
  EXPECT_EQ(decode_output_configuration(encode_output_configuration(outs)), outs);
  EXPECT_FALSE(decode_output_configuration({0x40, 0x20, 0x00}));
  // An acknowledgement between two data messages: both samples come out of next(), the ack out of
  // next_control().
  std::vector<std::uint8_t> bytes = encode_mtdata2(sample(1));
  const auto ack = encode_xbus(xbus::kGoToConfig + 1, {});
  EXPECT_EQ(ack, (std::vector<std::uint8_t>{0xFA, 0xFF, 0x31, 0x00, 0xD0}));  // the documented GoToConfigAck
  bytes.insert(bytes.end(), ack.begin(), ack.end());
  const auto m2 = encode_mtdata2(sample(2));
  bytes.insert(bytes.end(), m2.begin(), m2.end());
  XsensParser p;
  p.feed(bytes.data(), bytes.size());
  EXPECT_EQ(*p.next()->packet_counter, 1);
  EXPECT_EQ(*p.next()->packet_counter, 2);
  const auto c = p.next_control();
  ASSERT_TRUE(c);
  EXPECT_EQ(c->mid, 0x31);
  EXPECT_FALSE(p.next_control());
}

}  // namespace
}  // namespace mrio::hw
