// The ALTER codec: round trips, every decode error path, resync, and the per-cycle clamp.
#include <humanpt/alter/alter_protocol.hpp>
#include "alter_robot.hpp"

#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>

#include <gtest/gtest.h>

#include <random>

using humanpt::FlangeTwist;
using humanpt::Mat3;
using humanpt::StateVector;
using humanpt::Vec3;
using humanpt::rot_x;
using humanpt::rot_z;
using namespace humanpt::alter;

namespace {

std::vector<std::uint8_t> report_bytes(std::uint8_t seq = 7) {
  Report r;
  r.wTf = {236.1321, 1248.7723, 85.2841, -2.598, -0.883, -4.535};
  r.robot_flags = 3, r.status = kStatusLastLate;
  return encode_frame(FrameType::Report, seq, encode_report_payload(r));
}

DecodeStatus decode(const std::vector<std::uint8_t>& b, std::size_t& used) {
  Frame f;
  return decode_frame(b.data(), b.size(), f, used);
}

}  // namespace

TEST(AlterProtocol, ReportRoundTripKeepsThePoseTo1e4Mm) {
  const auto b = report_bytes();
  Frame f;
  std::size_t used = 0;
  ASSERT_EQ(decode_frame(b.data(), b.size(), f, used), DecodeStatus::Ok);
  EXPECT_EQ(used, b.size());
  EXPECT_EQ(f.seq, 7);
  Report r;
  ASSERT_TRUE(decode_report(f, r));
  EXPECT_NEAR(r.wTf.x_mm, 236.1321, 1e-4);
  EXPECT_NEAR(r.wTf.y_mm, 1248.7723, 1e-4);
  EXPECT_NEAR(r.wTf.roll_deg, -4.535, 1e-6);
  EXPECT_EQ(r.robot_flags, 3);
  EXPECT_EQ(r.status, kStatusLastLate);
  Correction c;
  EXPECT_FALSE(decode_correction(f, c));  // wrong type for this payload reader
}

TEST(AlterProtocol, CorrectionAndPlaceRoundTrip) {
  Correction c;
  c.d_mm = {2.8, -1.234, 0.001};
  c.r_deg = {1.68, -0.5, 0.00002};
  c.mode = kModeWorld | kModeCumulative;
  const auto b = encode_frame(FrameType::Correction, 200, encode_correction_payload(c));
  Frame f;
  std::size_t used = 0;
  ASSERT_EQ(decode_frame(b.data(), b.size(), f, used), DecodeStatus::Ok);
  Correction d;
  ASSERT_TRUE(decode_correction(f, d));
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(d.d_mm[k], c.d_mm[k], 0.5e-3);
    EXPECT_NEAR(d.r_deg[k], c.r_deg[k], 0.5e-5);
  }
  EXPECT_EQ(d.mode, c.mode);
  const auto p = encode_frame(FrameType::Place, 1, encode_place_payload({1, 2, 3, 4, 5, 6}));
  ASSERT_EQ(decode_frame(p.data(), p.size(), f, used), DecodeStatus::Ok);
  StateVector s;
  ASSERT_TRUE(decode_place(f, s));
  EXPECT_NEAR(s.pitch_deg, 5, 1e-6);
}

TEST(AlterProtocol, ShortFrameNeedsMore) {
  const auto b = report_bytes();
  for (std::size_t n = 0; n < b.size(); ++n) {
    std::size_t used = 99;
    Frame f;
    EXPECT_EQ(decode_frame(b.data(), n, f, used), DecodeStatus::NeedMore) << n << " bytes";
    EXPECT_EQ(used, 0u);
  }
}

TEST(AlterProtocol, BadStartByteSkipsToTheNextStart) {
  auto b = report_bytes();
  b.insert(b.begin(), {0x00, 0x11, 0x22});
  std::size_t used = 0;
  EXPECT_EQ(decode(b, used), DecodeStatus::BadStart);
  EXPECT_EQ(used, 3u);
  const std::vector<std::uint8_t> garbage{1, 2, 3};
  EXPECT_EQ(decode(garbage, used), DecodeStatus::BadStart);
  EXPECT_EQ(used, 3u);
}

TEST(AlterProtocol, BadChecksumWrongLengthAndUnknownTypeSkipOneByte) {
  auto b = report_bytes();
  b.back() ^= 1;
  std::size_t used = 0;
  EXPECT_EQ(decode(b, used), DecodeStatus::BadChecksum);
  EXPECT_EQ(used, 1u);
  b = report_bytes();
  b[3] = 5;  // a Report must carry 26 bytes
  EXPECT_EQ(decode(b, used), DecodeStatus::BadLength);
  EXPECT_EQ(used, 1u);
  b[3] = 200;  // beyond kMaxPayloadBytes
  EXPECT_EQ(decode(b, used), DecodeStatus::BadLength);
  b = report_bytes();
  b[1] = 0x99;
  EXPECT_EQ(decode(b, used), DecodeStatus::BadType);
  EXPECT_EQ(used, 1u);
}

TEST(AlterProtocol, ReaderResyncsAfterGarbageAndCountsChecksumErrors) {
  FrameReader reader;
  std::vector<std::uint8_t> stream{0xA5, 0x00, 0x13};  // garbage with a false start byte
  auto bad = report_bytes(1);
  bad[10] ^= 0x40;
  stream.insert(stream.end(), bad.begin(), bad.end());
  const auto good = report_bytes(2);
  stream.insert(stream.end(), good.begin(), good.end());
  reader.feed(stream.data(), stream.size());
  Frame f;
  ASSERT_TRUE(reader.next(f));
  EXPECT_EQ(f.seq, 2);
  EXPECT_EQ(reader.checksum_errors(), 1u);
  EXPECT_GE(reader.resyncs(), 1u);
  EXPECT_FALSE(reader.next(f));
  EXPECT_EQ(reader.buffered(), 0u);
}

TEST(AlterProtocol, ReaderSurvivesRandomBytesAndFindsTheFrameAfter) {
  std::mt19937 rng(42);
  FrameReader reader;
  std::vector<std::uint8_t> noise(5000);
  for (auto& x : noise) x = static_cast<std::uint8_t>(rng());
  reader.feed(noise.data(), noise.size());
  Frame f;
  while (reader.next(f)) {}
  // Flush whatever partial frame the noise left with a run of non-start bytes longer than a frame.
  const std::vector<std::uint8_t> pad(64, 0);
  reader.feed(pad.data(), pad.size());
  while (reader.next(f)) {}
  const auto good = report_bytes(9);
  reader.feed(good.data(), good.size());
  ASSERT_TRUE(reader.next(f));
  EXPECT_EQ(f.seq, 9);
}

TEST(AlterClamp, HugeTwistGivesAtMost2p8MmAnd1p68DegPerCycle) {
  AlterParams p;
  for (bool world : {false, true}) {
    p.world_frame = world;
    FlangeTwist fV;
    fV.v_mm_s = Vec3(1e6, -3e5, 2e4);
    fV.w_rad_s = Vec3(-50, 20, 1e3);
    bool clamped = false;
    const Mat3 wRf = rot_z(0.7) * rot_x(-1.1);
    const Correction c = twist_to_correction(fV, wRf, p, clamped);
    const auto b = encode_frame(FrameType::Correction, 0, encode_correction_payload(c));
    Frame f;
    std::size_t used;
    ASSERT_EQ(decode_frame(b.data(), b.size(), f, used), DecodeStatus::Ok);
    Correction d;
    ASSERT_TRUE(decode_correction(f, d));
    EXPECT_TRUE(clamped);
    EXPECT_LE(Vec3(d.d_mm[0], d.d_mm[1], d.d_mm[2]).norm(), 2.8);    // 100 mm/s x 28 ms, on the wire
    EXPECT_LE(Vec3(d.r_deg[0], d.r_deg[1], d.r_deg[2]).norm(), 1.68);  // 60 deg/s x 28 ms
  }
}

TEST(AlterClamp, SmallTwistPassesUnchangedAndNanBecomesZero) {
  AlterParams p;
  FlangeTwist fV;
  fV.v_mm_s = Vec3(10, 0, -20);
  bool clamped = true;
  Correction c = twist_to_correction(fV, Mat3::Identity(), p, clamped);
  EXPECT_FALSE(clamped);
  EXPECT_NEAR(c.d_mm[0], 0.28, 1e-12);
  EXPECT_NEAR(c.d_mm[2], -0.56, 1e-12);
  fV.v_mm_s.x() = NAN;
  c = twist_to_correction(fV, Mat3::Identity(), p, clamped);
  EXPECT_EQ(c.d_mm[0], 0);
  EXPECT_EQ(c.d_mm[2], 0);
}

TEST(AlterConfig, UnknownKeyAndBadBaudAreErrorsNamingTheKey) {
  const auto cfg = humanpt::Config::from_string("robot:\n  alter:\n    baud: 12345\n", "t.yaml");
  try {
    AlterParams::from_config(cfg);
    FAIL();
  } catch (const humanpt::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("baud"), std::string::npos) << e.what();
  }
  const auto typo = humanpt::Config::from_string("robot:\n  alter:\n    buad: 19200\n", "t.yaml");
  EXPECT_THROW(AlterParams::from_config(typo), humanpt::ConfigError);
  const auto ok = humanpt::Config::from_string("robot:\n  alter:\n    baud: 19200\n    frame: world\n", "t.yaml");
  const AlterParams p = AlterParams::from_config(ok);
  EXPECT_EQ(p.baud, 19200);
  EXPECT_TRUE(p.world_frame);
}

TEST(AlterSerial, OpenErrorNamesTheDeviceAndTheBaud) {
  SerialPort port;
  try {
    port.open("/dev/does_not_exist_alter", 38400);
    FAIL();
  } catch (const humanpt::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/does_not_exist_alter at 38400 baud"), std::string::npos) << e.what();
  }
  EXPECT_THROW(port.open("/dev/null", 38400), humanpt::InputError);  // not a tty
}
