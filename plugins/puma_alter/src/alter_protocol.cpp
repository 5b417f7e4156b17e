// The ALTER frame codec (layout in alter_protocol.hpp, assumptions in docs/alter.md).
#include <humanpt/alter/alter_protocol.hpp>

#include <cmath>
#include <cstring>

namespace humanpt::alter {
namespace {

constexpr double kPoseMmUnit = 1e-4, kPoseDegUnit = 1e-6;       // report
constexpr double kCorrMmUnit = 1e-3, kCorrDegUnit = 1e-5;       // correction
constexpr std::size_t kPoseBytes = 24;

void put_i32(std::vector<std::uint8_t>& b, double value, double unit) {
  // Saturate instead of overflowing: a pose beyond +-214 m is nonsense anyway.
  double q = std::round(value / unit);
  if (!std::isfinite(q)) q = 0;
  q = std::fmax(-2147483647.0, std::fmin(2147483647.0, q));
  const auto v = static_cast<std::uint32_t>(static_cast<std::int32_t>(q));
  for (int k = 0; k < 4; ++k) b.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
}

double get_i32(const std::uint8_t* p, double unit) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(p[k]) << (8 * k);
  std::int32_t s;
  std::memcpy(&s, &v, 4);
  return s * unit;
}

void put_pose(std::vector<std::uint8_t>& b, const StateVector& s) {
  for (double v : {s.x_mm, s.y_mm, s.z_mm}) put_i32(b, v, kPoseMmUnit);
  for (double v : {s.yaw_deg, s.pitch_deg, s.roll_deg}) put_i32(b, v, kPoseDegUnit);
}

StateVector get_pose(const std::uint8_t* p) {
  StateVector s;
  s.x_mm = get_i32(p, kPoseMmUnit), s.y_mm = get_i32(p + 4, kPoseMmUnit), s.z_mm = get_i32(p + 8, kPoseMmUnit);
  s.yaw_deg = get_i32(p + 12, kPoseDegUnit), s.pitch_deg = get_i32(p + 16, kPoseDegUnit);
  s.roll_deg = get_i32(p + 20, kPoseDegUnit);
  return s;
}

bool typed(const Frame& f, FrameType t) { return f.type == t && f.payload.size() == payload_bytes(std::uint8_t(t)); }

}  // namespace

std::size_t payload_bytes(std::uint8_t type) {
  switch (static_cast<FrameType>(type)) {
    case FrameType::Report: return kPoseBytes + 2;
    case FrameType::Correction: return 24 + 1;
    case FrameType::Start: return 0;
    case FrameType::Place: return kPoseBytes;
    case FrameType::PlaceAck: return 1;
  }
  return 0;
}

static bool known_type(std::uint8_t t) {
  return t == std::uint8_t(FrameType::Report) || t == std::uint8_t(FrameType::Correction) ||
         t == std::uint8_t(FrameType::Start) || t == std::uint8_t(FrameType::Place) ||
         t == std::uint8_t(FrameType::PlaceAck);
}

const char* to_string(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::Ok: return "ok";
    case DecodeStatus::NeedMore: return "short frame (need more bytes)";
    case DecodeStatus::BadStart: return "bad start byte";
    case DecodeStatus::BadType: return "unknown frame type";
    case DecodeStatus::BadLength: return "wrong payload length for the type";
    case DecodeStatus::BadChecksum: return "bad checksum";
  }
  return "?";
}

std::uint16_t fletcher16(const std::uint8_t* data, std::size_t n) {
  std::uint32_t a = 0, b = 0;
  for (std::size_t i = 0; i < n; ++i) a = (a + data[i]) % 255, b = (b + a) % 255;
  return static_cast<std::uint16_t>((b << 8) | a);
}

DecodeStatus decode_frame(const std::uint8_t* data, std::size_t n, Frame& out, std::size_t& consumed) {
  consumed = 0;
  if (!data || n == 0) return DecodeStatus::NeedMore;
  if (data[0] != kStartByte) {
    const void* next = std::memchr(data + 1, kStartByte, n - 1);
    consumed = next ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(next) - data) : n;
    return DecodeStatus::BadStart;
  }
  if (n >= 2 && !known_type(data[1])) return consumed = 1, DecodeStatus::BadType;
  if (n < kHeaderBytes) return DecodeStatus::NeedMore;
  const std::size_t len = data[3];
  if (len > kMaxPayloadBytes || len != payload_bytes(data[1])) return consumed = 1, DecodeStatus::BadLength;
  const std::size_t total = kHeaderBytes + len + kChecksumBytes;
  if (n < total) return DecodeStatus::NeedMore;
  const std::uint16_t want = fletcher16(data + 1, kHeaderBytes - 1 + len);
  const std::uint16_t got = static_cast<std::uint16_t>((data[total - 2] << 8) | data[total - 1]);
  if (want != got) return consumed = 1, DecodeStatus::BadChecksum;
  out.type = static_cast<FrameType>(data[1]);
  out.seq = data[2];
  out.payload.assign(data + kHeaderBytes, data + kHeaderBytes + len);
  consumed = total;
  return DecodeStatus::Ok;
}

std::vector<std::uint8_t> encode_frame(FrameType type, std::uint8_t seq, const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> b{kStartByte, static_cast<std::uint8_t>(type), seq,
                              static_cast<std::uint8_t>(payload.size())};
  for (std::uint8_t x : payload) b.push_back(x);  // (insert of an empty range trips a GCC 12 false warning)
  const std::uint16_t c = fletcher16(b.data() + 1, b.size() - 1);
  b.push_back(static_cast<std::uint8_t>(c >> 8));
  b.push_back(static_cast<std::uint8_t>(c & 0xFF));
  return b;
}

std::vector<std::uint8_t> encode_report_payload(const Report& r) {
  std::vector<std::uint8_t> b;
  put_pose(b, r.wTf);
  b.push_back(r.robot_flags);
  b.push_back(r.status);
  return b;
}

std::vector<std::uint8_t> encode_correction_payload(const Correction& c) {
  std::vector<std::uint8_t> b;
  for (double v : c.d_mm) put_i32(b, v, kCorrMmUnit);
  for (double v : c.r_deg) put_i32(b, v, kCorrDegUnit);
  b.push_back(c.mode);
  return b;
}

std::vector<std::uint8_t> encode_place_payload(const StateVector& wTf) {
  std::vector<std::uint8_t> b;
  put_pose(b, wTf);
  return b;
}

std::vector<std::uint8_t> encode_place_ack_payload(bool ok) { return {static_cast<std::uint8_t>(ok ? 1 : 0)}; }

bool decode_report(const Frame& f, Report& out) {
  if (!typed(f, FrameType::Report)) return false;
  out.wTf = get_pose(f.payload.data());
  out.robot_flags = f.payload[kPoseBytes];
  out.status = f.payload[kPoseBytes + 1];
  return true;
}

bool decode_correction(const Frame& f, Correction& out) {
  if (!typed(f, FrameType::Correction)) return false;
  for (int k = 0; k < 3; ++k) out.d_mm[k] = get_i32(f.payload.data() + 4 * k, kCorrMmUnit);
  for (int k = 0; k < 3; ++k) out.r_deg[k] = get_i32(f.payload.data() + 12 + 4 * k, kCorrDegUnit);
  out.mode = f.payload[24];
  return true;
}

bool decode_place(const Frame& f, StateVector& out) {
  if (!typed(f, FrameType::Place)) return false;
  out = get_pose(f.payload.data());
  return true;
}

bool decode_place_ack(const Frame& f, bool& ok) {
  if (!typed(f, FrameType::PlaceAck)) return false;
  ok = f.payload[0] != 0;
  return true;
}

void FrameReader::feed(const std::uint8_t* data, std::size_t n) {
  if (data && n) buf_.insert(buf_.end(), data, data + n);
}

bool FrameReader::next(Frame& out) {
  std::size_t off = 0;
  bool found = false, skipping = false;
  while (off < buf_.size()) {
    std::size_t used = 0;
    const DecodeStatus s = decode_frame(buf_.data() + off, buf_.size() - off, out, used);
    if (s == DecodeStatus::Ok) { off += used, found = true; break; }
    if (s == DecodeStatus::NeedMore) break;
    if (s == DecodeStatus::BadChecksum) ++checksum_errors_;
    if (!skipping) ++resyncs_, skipping = true;  // one resync per run of skipped bytes
    bytes_skipped_ += used;
    off += used;
  }
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(off));
  return found;
}

}  // namespace humanpt::alter
