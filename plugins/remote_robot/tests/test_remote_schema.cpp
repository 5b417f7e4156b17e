// The remote wire schema: every message type round-trips bit-exactly, and every malformed input is
// refused with its own error and a message saying what was expected.
#include <humanpt/remote/schema.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace humanpt;
using namespace humanpt::remote;

namespace {

Pose test_pose() {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  p.translation() = Vec3(1013.4, -190.25, 474.5);
  return p;
}

Decoded<Request> decode_req(const std::vector<std::uint8_t>& b) { return decode_request(b.data(), b.size()); }
Decoded<Reply> decode_rep(const std::vector<std::uint8_t>& b) { return decode_reply(b.data(), b.size()); }

std::vector<std::uint8_t> command_bytes() {
  Request q;
  q.type = MsgType::Command;
  q.seq = 7;
  q.twist.v_mm_s = Vec3(10, -20, 30.5);
  q.twist.w_rad_s = Vec3(0.1, -0.2, 0.3);
  return encode(q);
}

}  // namespace

TEST(RemoteSchema, RequestsRoundTrip) {
  for (MsgType t : {MsgType::Start, MsgType::Read, MsgType::Command, MsgType::Stop, MsgType::PlaceFlange}) {
    Request q;
    q.type = t;
    q.seq = 0xdeadbeef;
    q.twist.v_mm_s = Vec3(1e6, -2.5, 3);
    q.twist.w_rad_s = Vec3(0.5, 0, -1e-300);
    q.wTf = test_pose();
    const auto d = decode_req(encode(q));
    ASSERT_TRUE(d.value) << to_string(t) << ": " << d.message;
    EXPECT_EQ(d.value->type, t);
    EXPECT_EQ(d.value->seq, 0xdeadbeefu);
    if (t == MsgType::Command) {
      EXPECT_EQ(d.value->twist.v_mm_s, q.twist.v_mm_s);  // bit-exact doubles
      EXPECT_EQ(d.value->twist.w_rad_s, q.twist.w_rad_s);
    }
    if (t == MsgType::PlaceFlange) EXPECT_TRUE(d.value->wTf.matrix() == q.wTf.matrix());
  }
}

TEST(RemoteSchema, RepliesRoundTrip) {
  for (MsgType t : {MsgType::Start, MsgType::Read, MsgType::Command, MsgType::Stop, MsgType::PlaceFlange}) {
    Reply p;
    p.type = t;
    p.seq = 42;
    p.status = RobotStatus::Warning;
    p.error = "joint 3 near its limit";
    p.period_s = 0.028;
    p.simulated = true;
    p.placed = true;
    p.state.wTf = test_pose();
    p.state.stamp_s = 12.345;
    p.state.flags = kNearJointLimit | kSpeedClamped;
    p.state.q_rad = {0, -1.0472, -0.5236, 0, 0.7854, 0};
    const auto d = decode_rep(encode(p));
    ASSERT_TRUE(d.value) << to_string(t) << ": " << d.message;
    EXPECT_EQ(d.value->type, t);
    EXPECT_EQ(d.value->seq, 42u);
    EXPECT_EQ(d.value->status, RobotStatus::Warning);
    EXPECT_EQ(d.value->error, p.error);
    if (t == MsgType::Start) {
      EXPECT_EQ(d.value->period_s, 0.028);
      EXPECT_TRUE(d.value->simulated);
    }
    if (t == MsgType::PlaceFlange) EXPECT_TRUE(d.value->placed);
    if (t == MsgType::Read) {
      EXPECT_TRUE(d.value->state.wTf.matrix() == p.state.wTf.matrix());
      EXPECT_EQ(d.value->state.stamp_s, 12.345);
      EXPECT_EQ(d.value->state.flags, p.state.flags);
      EXPECT_EQ(d.value->state.q_rad, p.state.q_rad);
    }
  }
}

TEST(RemoteSchema, WrongVersionIsRefusedWithBothVersions) {
  auto b = command_bytes();
  b[4] = 1;  // schema_version, little-endian u16 at offset 4: a peer of the version before kinematics
  const auto d = decode_req(b);
  EXPECT_FALSE(d.value);
  EXPECT_EQ(d.error, DecodeError::WrongVersion);
  EXPECT_NE(d.message.find("schema_version 1, this build speaks 2"), std::string::npos) << d.message;
}

TEST(RemoteSchema, EveryTruncationIsRefused) {
  const auto b = command_bytes();
  for (std::size_t n = 0; n < b.size(); ++n) {
    const auto d = decode_request(b.data(), n);
    EXPECT_FALSE(d.value) << n << " bytes";
    EXPECT_EQ(d.error, DecodeError::Truncated) << n << " bytes: " << d.message;
  }
  EXPECT_EQ(decode_request(nullptr, 0).error, DecodeError::Truncated);
}

TEST(RemoteSchema, TruncatedReplyIsRefused) {
  Reply p;
  p.type = MsgType::Read;
  p.state.q_rad = {1, 2, 3, 4, 5, 6};
  auto b = encode(p);
  for (std::size_t n = 0; n < b.size(); ++n) EXPECT_FALSE(decode_reply(b.data(), n).value) << n;
  // The length field fixed up to match a shortened body: still refused, as a truncated read reply.
  b.resize(b.size() - 8);
  const std::uint32_t len = static_cast<std::uint32_t>(b.size() - kHeaderBytes);
  for (int i = 0; i < 4; ++i) b[12 + i] = static_cast<std::uint8_t>(len >> (8 * i));
  const auto d = decode_rep(b);
  EXPECT_EQ(d.error, DecodeError::Truncated);
  EXPECT_NE(d.message.find("read reply payload ends early"), std::string::npos) << d.message;
}

TEST(RemoteSchema, UnknownTypeIsRefused) {
  for (std::uint8_t t : {0, 7, 255}) {
    auto b = command_bytes();
    b[6] = t;
    const auto d = decode_req(b);
    EXPECT_EQ(d.error, DecodeError::UnknownType) << int(t);
    EXPECT_NE(d.message.find("expected 1..6"), std::string::npos) << d.message;
  }
}

TEST(RemoteSchema, ReplyDecodedAsRequestIsRefused) {
  Reply p;
  p.type = MsgType::Stop;
  const auto d = decode_req(encode(p));
  EXPECT_EQ(d.error, DecodeError::WrongKind);
  EXPECT_EQ(decode_rep(command_bytes()).error, DecodeError::WrongKind);
}

TEST(RemoteSchema, BadMagicIsRefused) {
  auto b = command_bytes();
  b[0] = 'X';
  EXPECT_EQ(decode_req(b).error, DecodeError::BadMagic);
}

TEST(RemoteSchema, PayloadOfTheWrongSizeIsRefused) {
  auto b = command_bytes();
  b.push_back(0);  // trailing byte the length field does not cover
  EXPECT_EQ(decode_req(b).error, DecodeError::BadLength);
  b.back() = 0, b[12] += 1;  // covered, but a command is 48 bytes
  const auto d = decode_req(b);
  EXPECT_EQ(d.error, DecodeError::BadLength);
  EXPECT_NE(d.message.find("expected 48"), std::string::npos) << d.message;
  b = command_bytes();
  b[15] = 0x7f;  // a length field of about 2 GB
  EXPECT_EQ(decode_req(b).error, DecodeError::BadLength);
}

TEST(RemoteSchema, NonFiniteValuesAreRefused) {
  Request q;
  q.type = MsgType::Command;
  q.twist.v_mm_s.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(decode_req(encode(q)).error, DecodeError::BadValue);
  q.type = MsgType::PlaceFlange;
  q.wTf.translation().y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(decode_req(encode(q)).error, DecodeError::BadValue);
  Reply p;
  p.type = MsgType::Start;
  p.period_s = 0;
  EXPECT_EQ(decode_rep(encode(p)).error, DecodeError::BadValue);
  p.type = MsgType::Stop;
  auto b = encode(p);
  b[kHeaderBytes] = 9;  // status
  EXPECT_EQ(decode_rep(b).error, DecodeError::BadValue);
}

TEST(RemoteSchema, KinematicsRequestsAndRepliesRoundTrip) {
  const std::vector<double> q = {0.1, -1.0472, -0.5236, 1e-300, 0.7854, -3.1};
  for (KinematicsOp op : {KinematicsOp::Info, KinematicsOp::Forward, KinematicsOp::Inverse, KinematicsOp::LimitMargin,
                          KinematicsOp::Manipulability}) {
    Request rq;
    rq.type = MsgType::Kinematics;
    rq.seq = 9;
    rq.kin_op = op;
    rq.q_rad = q;
    rq.wTf = test_pose();
    const auto dq = decode_req(encode(rq));
    ASSERT_TRUE(dq.value) << int(op) << ": " << dq.message;
    EXPECT_EQ(dq.value->kin_op, op);
    EXPECT_EQ(dq.value->q_rad, q);  // bit-exact
    if (op == KinematicsOp::Inverse) EXPECT_TRUE(dq.value->wTf.matrix() == rq.wTf.matrix());
    else EXPECT_TRUE(dq.value->wTf.matrix() == Pose::Identity().matrix());  // not on the wire

    Reply rp;
    rp.type = MsgType::Kinematics;
    rp.seq = 9;
    rp.kin_op = op;
    rp.has_kinematics = true;
    rp.joint_count = 6;
    rp.reached = true;
    rp.kin_wTf = test_pose();
    rp.q_rad = q;
    rp.value = -0.0123;
    const auto dp = decode_rep(encode(rp));
    ASSERT_TRUE(dp.value) << int(op) << ": " << dp.message;
    EXPECT_EQ(dp.value->kin_op, op);
    EXPECT_EQ(dp.value->has_kinematics, op == KinematicsOp::Info);
    EXPECT_EQ(dp.value->joint_count, op == KinematicsOp::Info ? 6 : 0);
    EXPECT_EQ(dp.value->reached, op == KinematicsOp::Inverse);
    EXPECT_EQ(dp.value->q_rad, op == KinematicsOp::Inverse ? q : std::vector<double>{});
    EXPECT_TRUE(dp.value->kin_wTf.matrix() == (op == KinematicsOp::Forward ? rp.kin_wTf : Pose::Identity()).matrix());
    const bool scalar = op == KinematicsOp::LimitMargin || op == KinematicsOp::Manipulability;
    EXPECT_EQ(dp.value->value, scalar ? -0.0123 : 0.0);
  }
}

TEST(RemoteSchema, BadKinematicsMessagesAreRefused) {
  Request rq;
  rq.type = MsgType::Kinematics;
  rq.kin_op = KinematicsOp::Forward;
  rq.q_rad = {0, 0, std::numeric_limits<double>::quiet_NaN(), 0, 0, 0};
  EXPECT_EQ(decode_req(encode(rq)).error, DecodeError::BadValue);  // a NaN joint never reaches the arm
  rq.q_rad = {0, 0, 0, 0, 0, 0};
  rq.kin_op = KinematicsOp::Inverse;
  rq.wTf.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(decode_req(encode(rq)).error, DecodeError::BadValue);
  rq.wTf = Pose::Identity();
  auto b = encode(rq);
  b[kHeaderBytes] = 6;  // op
  auto d = decode_req(b);
  EXPECT_EQ(d.error, DecodeError::BadValue);
  EXPECT_NE(d.message.find("kinematics op 6, expected 1..5"), std::string::npos) << d.message;
  b = encode(rq);
  b[kHeaderBytes + 1] = 17;  // joint count
  EXPECT_NE(decode_req(b).error, DecodeError::None);
  b = encode(rq);
  for (std::size_t n = kHeaderBytes; n < b.size(); ++n) {  // every shortened payload, its length fixed up
    std::vector<std::uint8_t> c(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n));
    const auto len = static_cast<std::uint32_t>(n - kHeaderBytes);
    for (int i = 0; i < 4; ++i) c[12 + i] = static_cast<std::uint8_t>(len >> (8 * i));
    EXPECT_FALSE(decode_req(c).value) << n;
  }
  Reply rp;
  rp.type = MsgType::Kinematics;
  rp.kin_op = KinematicsOp::Manipulability;
  rp.value = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(decode_rep(encode(rp)).error, DecodeError::BadValue);
  rp.kin_op = KinematicsOp::Inverse;
  rp.value = 0;
  rp.reached = true;
  rp.q_rad = {0, std::numeric_limits<double>::infinity(), 0, 0, 0, 0};
  EXPECT_EQ(decode_rep(encode(rp)).error, DecodeError::BadValue);
}
