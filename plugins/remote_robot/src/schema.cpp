#include <humanpt/remote/schema.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace humanpt::remote {
namespace {

class Writer {
 public:
  void u8(std::uint8_t v) { b_.push_back(v); }
  void u16(std::uint16_t v) { for (int i = 0; i < 2; ++i) b_.push_back(static_cast<std::uint8_t>(v >> (8 * i))); }
  void u32(std::uint32_t v) { for (int i = 0; i < 4; ++i) b_.push_back(static_cast<std::uint8_t>(v >> (8 * i))); }
  void f64(double d) {
    std::uint64_t v;
    std::memcpy(&v, &d, 8);
    for (int i = 0; i < 8; ++i) b_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void vec3(const Vec3& v) { f64(v.x()), f64(v.y()), f64(v.z()); }
  void pose(const Pose& p) {  // 3x4, row-major
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) f64(p.matrix()(r, c));
  }
  std::vector<std::uint8_t>& bytes() { return b_; }

 private:
  std::vector<std::uint8_t> b_;
};

// Bounds-checked reader: once a read fails, every later read fails too and returns 0.
class Reader {
 public:
  Reader(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  bool ok() const { return ok_; }
  std::size_t left() const { return n_ - i_; }
  std::uint64_t uint(int bytes) {
    if (!ok_ || left() < static_cast<std::size_t>(bytes)) return ok_ = false, 0;
    std::uint64_t v = 0;
    for (int k = 0; k < bytes; ++k) v |= std::uint64_t(d_[i_ + k]) << (8 * k);
    i_ += bytes;
    return v;
  }
  double f64() {
    const std::uint64_t v = uint(8);
    double d;
    std::memcpy(&d, &v, 8);
    return d;
  }
  Vec3 vec3() { const double x = f64(), y = f64(); return Vec3(x, y, f64()); }
  Pose pose() {
    Pose p = Pose::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) p.matrix()(r, c) = f64();
    return p;
  }
  std::string str(std::size_t max_chars) {
    const std::size_t n = uint(2);
    if (!ok_ || n > max_chars || left() < n) return ok_ = false, std::string();
    std::string s(reinterpret_cast<const char*>(d_ + i_), n);
    i_ += n;
    return s;
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_, i_ = 0;
  bool ok_ = true;
};

void header(Writer& w, MsgType t, MsgKind k, std::uint32_t seq) {
  w.u32(kMagic), w.u16(kSchemaVersion), w.u8(static_cast<std::uint8_t>(t)), w.u8(static_cast<std::uint8_t>(k));
  w.u32(seq), w.u32(0);  // payload length patched by finish()
}

std::vector<std::uint8_t> finish(Writer& w) {
  auto& b = w.bytes();
  const auto len = static_cast<std::uint32_t>(b.size() - kHeaderBytes);
  for (int i = 0; i < 4; ++i) b[12 + i] = static_cast<std::uint8_t>(len >> (8 * i));
  return std::move(b);
}

template <class T>
Decoded<T> fail(DecodeError e, std::string msg) {
  Decoded<T> d;
  d.error = e;
  d.message = std::string(to_string(e)) + ": " + msg;
  return d;
}

struct Header {
  MsgType type;
  std::uint32_t seq;
};

// Checks the envelope; on success `payload` is positioned at the payload of exactly the declared length.
template <class T>
std::optional<Decoded<T>> check_header(Reader& r, std::size_t size, MsgKind want, Header& h) {
  if (size < kHeaderBytes)
    return fail<T>(DecodeError::Truncated, "message of " + std::to_string(size) + " bytes, expected a " +
                                               std::to_string(kHeaderBytes) + "-byte header at least");
  const auto magic = static_cast<std::uint32_t>(r.uint(4));
  if (magic != kMagic) return fail<T>(DecodeError::BadMagic, "expected the HumanPT remote magic \"HPTR\"");
  const auto version = static_cast<std::uint16_t>(r.uint(2));
  if (version != kSchemaVersion)
    return fail<T>(DecodeError::WrongVersion, "schema_version " + std::to_string(version) + ", this build speaks " +
                                                  std::to_string(kSchemaVersion));
  const auto type = static_cast<std::uint8_t>(r.uint(1)), kind = static_cast<std::uint8_t>(r.uint(1));
  if (type < 1 || type > kLastMsgType)
    return fail<T>(DecodeError::UnknownType, "type " + std::to_string(type) + ", expected 1..6 (start, read, "
                                                 "command, stop, place_flange, kinematics)");
  if (kind != static_cast<std::uint8_t>(want))
    return fail<T>(DecodeError::WrongKind, std::string("expected a ") + (want == MsgKind::Request ? "request" : "reply") +
                                               ", got kind " + std::to_string(kind));
  h.type = static_cast<MsgType>(type);
  h.seq = static_cast<std::uint32_t>(r.uint(4));
  const std::uint64_t len = r.uint(4);
  if (len > kMaxPayloadBytes)
    return fail<T>(DecodeError::BadLength, "payload length field " + std::to_string(len) + ", at most " +
                                               std::to_string(kMaxPayloadBytes));
  if (len != r.left())
    return fail<T>(len > r.left() ? DecodeError::Truncated : DecodeError::BadLength,
                   "payload length field " + std::to_string(len) + ", but " + std::to_string(r.left()) +
                       " bytes follow");
  return std::nullopt;
}

bool finite(const Vec3& v) { return v.allFinite(); }

void joints(Writer& w, const std::vector<double>& q) {
  const std::size_t n = std::min(q.size(), kMaxJoints);
  w.u8(static_cast<std::uint8_t>(n));
  for (std::size_t i = 0; i < n; ++i) w.f64(q[i]);
}

// Reads a joint count and the joints; false (r stays readable for the caller's message) on > kMaxJoints.
bool joints(Reader& r, std::vector<double>& q) {
  const std::size_t n = r.uint(1);
  if (!r.ok() || n > kMaxJoints) return false;
  for (std::size_t i = 0; i < n && r.ok(); ++i) q.push_back(r.f64());
  return true;
}

bool all_finite(const std::vector<double>& q) {
  for (double v : q)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

const char* to_string(DecodeError e) {
  switch (e) {
    case DecodeError::None: return "ok";
    case DecodeError::Truncated: return "truncated message";
    case DecodeError::BadMagic: return "not a HumanPT remote message";
    case DecodeError::WrongVersion: return "wrong schema version";
    case DecodeError::WrongKind: return "wrong message kind";
    case DecodeError::UnknownType: return "unknown message type";
    case DecodeError::BadLength: return "bad payload length";
    case DecodeError::BadValue: return "bad value";
  }
  return "?";
}

const char* to_string(MsgType t) {
  switch (t) {
    case MsgType::Start: return "start";
    case MsgType::Read: return "read";
    case MsgType::Command: return "command";
    case MsgType::Stop: return "stop";
    case MsgType::PlaceFlange: return "place_flange";
    case MsgType::Kinematics: return "kinematics";
  }
  return "?";
}

std::vector<std::uint8_t> encode(const Request& q) {
  Writer w;
  header(w, q.type, MsgKind::Request, q.seq);
  if (q.type == MsgType::Command) w.vec3(q.twist.v_mm_s), w.vec3(q.twist.w_rad_s);
  if (q.type == MsgType::PlaceFlange) w.pose(q.wTf);
  if (q.type == MsgType::Kinematics) {
    w.u8(static_cast<std::uint8_t>(q.kin_op));
    joints(w, q.q_rad);
    if (q.kin_op == KinematicsOp::Inverse) w.pose(q.wTf);
  }
  return finish(w);
}

std::vector<std::uint8_t> encode(const Reply& p) {
  Writer w;
  header(w, p.type, MsgKind::Reply, p.seq);
  w.u8(static_cast<std::uint8_t>(p.status));
  const std::string err = p.error.substr(0, kMaxErrorChars);
  w.u16(static_cast<std::uint16_t>(err.size()));
  for (char c : err) w.u8(static_cast<std::uint8_t>(c));
  if (p.type == MsgType::Start) w.f64(p.period_s), w.u8(p.simulated ? 1 : 0);
  if (p.type == MsgType::PlaceFlange) w.u8(p.placed ? 1 : 0);
  if (p.type == MsgType::Read) {
    w.pose(p.state.wTf), w.f64(p.state.stamp_s), w.u32(p.state.flags);
    const std::size_t n = std::min(p.state.q_rad.size(), kMaxJoints);
    w.u8(static_cast<std::uint8_t>(n));
    for (std::size_t i = 0; i < n; ++i) w.f64(p.state.q_rad[i]);
  }
  if (p.type == MsgType::Kinematics) {
    w.u8(static_cast<std::uint8_t>(p.kin_op));
    switch (p.kin_op) {
      case KinematicsOp::Info: w.u8(p.has_kinematics ? 1 : 0), w.u8(static_cast<std::uint8_t>(p.joint_count)); break;
      case KinematicsOp::Forward: w.pose(p.kin_wTf); break;
      case KinematicsOp::Inverse: w.u8(p.reached ? 1 : 0), joints(w, p.q_rad); break;
      case KinematicsOp::LimitMargin:
      case KinematicsOp::Manipulability: w.f64(p.value); break;
    }
  }
  return finish(w);
}

namespace {

// The kinematics request payload: op u8, joint count u8 (<= 16), the joints, and for Inverse the pose.
Decoded<Request> decode_kinematics(Reader& r, Request& q) {
  const auto op = r.uint(1);
  if (r.ok() && (op < 1 || op > 5))
    return fail<Request>(DecodeError::BadValue, "kinematics op " + std::to_string(op) + ", expected 1..5");
  q.kin_op = static_cast<KinematicsOp>(op);
  if (!joints(r, q.q_rad))
    return fail<Request>(r.ok() ? DecodeError::BadValue : DecodeError::Truncated,
                         "kinematics request: a joint count of at most 16 and the joints");
  if (q.kin_op == KinematicsOp::Inverse) q.wTf = r.pose();
  if (!r.ok()) return fail<Request>(DecodeError::Truncated, "kinematics request payload ends early");
  if (r.left() != 0)
    return fail<Request>(DecodeError::BadLength, std::to_string(r.left()) + " trailing bytes after the kinematics request");
  if (!all_finite(q.q_rad)) return fail<Request>(DecodeError::BadValue, "kinematics joints are not finite");
  if (!q.wTf.matrix().allFinite()) return fail<Request>(DecodeError::BadValue, "kinematics pose is not finite");
  Decoded<Request> d;
  d.value = q;
  return d;
}

}  // namespace

Decoded<Request> decode_request(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size);
  Header h{};
  if (auto bad = check_header<Request>(r, size, MsgKind::Request, h)) return *bad;
  Request q;
  q.type = h.type, q.seq = h.seq;
  if (q.type == MsgType::Kinematics) return decode_kinematics(r, q);
  const std::size_t want = q.type == MsgType::Command ? 48 : q.type == MsgType::PlaceFlange ? 96 : 0;
  if (r.left() != want)
    return fail<Request>(DecodeError::BadLength, std::string(to_string(q.type)) + " request payload of " +
                                                     std::to_string(r.left()) + " bytes, expected " + std::to_string(want));
  if (q.type == MsgType::Command) {
    q.twist.v_mm_s = r.vec3(), q.twist.w_rad_s = r.vec3();
    if (!finite(q.twist.v_mm_s) || !finite(q.twist.w_rad_s))
      return fail<Request>(DecodeError::BadValue, "command twist has a non-finite component");
  }
  if (q.type == MsgType::PlaceFlange) {
    q.wTf = r.pose();
    if (!q.wTf.matrix().allFinite()) return fail<Request>(DecodeError::BadValue, "place_flange pose is not finite");
  }
  Decoded<Request> d;
  d.value = q;
  return d;
}

Decoded<Reply> decode_reply(const std::uint8_t* data, std::size_t size) {
  Reader r(data, size);
  Header h{};
  if (auto bad = check_header<Reply>(r, size, MsgKind::Reply, h)) return *bad;
  Reply p;
  p.type = h.type, p.seq = h.seq;
  const auto status = r.uint(1);
  if (r.ok() && status > 2) return fail<Reply>(DecodeError::BadValue, "status " + std::to_string(status) + ", expected 0..2");
  p.status = static_cast<RobotStatus>(status);
  p.error = r.str(kMaxErrorChars);
  if (p.type == MsgType::Start) p.period_s = r.f64(), p.simulated = r.uint(1) != 0;
  if (p.type == MsgType::PlaceFlange) p.placed = r.uint(1) != 0;
  if (p.type == MsgType::Read) {
    p.state.wTf = r.pose(), p.state.stamp_s = r.f64(), p.state.flags = static_cast<std::uint32_t>(r.uint(4));
    const std::size_t n = r.uint(1);
    if (r.ok() && n > kMaxJoints) return fail<Reply>(DecodeError::BadValue, std::to_string(n) + " joints, at most 16");
    for (std::size_t i = 0; i < n && r.ok(); ++i) p.state.q_rad.push_back(r.f64());
  }
  if (p.type == MsgType::Kinematics) {
    const auto op = r.uint(1);
    if (r.ok() && (op < 1 || op > 5))
      return fail<Reply>(DecodeError::BadValue, "kinematics op " + std::to_string(op) + ", expected 1..5");
    p.kin_op = static_cast<KinematicsOp>(op);
    switch (p.kin_op) {
      case KinematicsOp::Info:
        p.has_kinematics = r.uint(1) != 0, p.joint_count = static_cast<int>(r.uint(1));
        if (r.ok() && p.joint_count > static_cast<int>(kMaxJoints))
          return fail<Reply>(DecodeError::BadValue, std::to_string(p.joint_count) + " joints, at most 16");
        break;
      case KinematicsOp::Forward: p.kin_wTf = r.pose(); break;
      case KinematicsOp::Inverse:
        p.reached = r.uint(1) != 0;
        if (!joints(r, p.q_rad) && r.ok()) return fail<Reply>(DecodeError::BadValue, "more than 16 joints");
        break;
      case KinematicsOp::LimitMargin:
      case KinematicsOp::Manipulability: p.value = r.f64(); break;
    }
  }
  if (!r.ok()) return fail<Reply>(DecodeError::Truncated, std::string(to_string(p.type)) + " reply payload ends early");
  if (r.left() != 0)
    return fail<Reply>(DecodeError::BadLength, std::to_string(r.left()) + " trailing bytes after the " +
                                                   to_string(p.type) + " reply");
  if (p.type == MsgType::Kinematics && (!all_finite(p.q_rad) || !p.kin_wTf.matrix().allFinite() || !std::isfinite(p.value)))
    return fail<Reply>(DecodeError::BadValue, "kinematics reply holds a non-finite number");
  if (p.type == MsgType::Start && !(std::isfinite(p.period_s) && p.period_s > 0))
    return fail<Reply>(DecodeError::BadValue, "start reply period_s must be > 0");
  Decoded<Reply> d;
  d.value = p;
  return d;
}

}  // namespace humanpt::remote
