#pragma once
// The ALTER link, byte by byte. Unimation never published the real framing, so everything here is an
// assumption documented in docs/alter.md; this is the only file that knows the byte layout.
//
// Frame: [0xA5 start][type u8][seq u8][len u8][payload: len bytes][fletcher16 hi][fletcher16 lo]
// The checksum covers type, seq, len and the payload. All integers are little endian, signed int32.
// Every decode function accepts any bytes and returns a status; none reads out of bounds or throws.
// Public API of puma_alter: the codec shared by the plugin, the ALTER emulator and the fuzzer.
#include <humanpt/geometry.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace humanpt::alter {

constexpr std::uint8_t kStartByte = 0xA5;
constexpr std::size_t kHeaderBytes = 4, kChecksumBytes = 2, kMaxPayloadBytes = 32;

enum class FrameType : std::uint8_t {
  Report = 0x52,      ///< controller -> host, once per cycle: the flange pose ^W T_F
  Correction = 0x43,  ///< host -> controller: the path correction for the report with the same seq
  Start = 0x53,       ///< host -> controller: begin cycling (the host is listening)
  Place = 0x50,       ///< host -> controller, test-only extension: put the simulated arm at a pose
  PlaceAck = 0x41,    ///< controller -> host, test-only: answer to Place
};

/// Payload length each type must have (0 for an unknown type).
std::size_t payload_bytes(std::uint8_t type);

struct Frame {
  FrameType type = FrameType::Report;
  std::uint8_t seq = 0;
  std::vector<std::uint8_t> payload;
};

enum class DecodeStatus { Ok, NeedMore, BadStart, BadType, BadLength, BadChecksum };
const char* to_string(DecodeStatus s);

/// Decodes one frame at the front of data[0, n). `consumed` is how many bytes to drop: the whole frame
/// on Ok, 0 on NeedMore, up to the next start byte on BadStart, 1 (the false start byte) otherwise.
DecodeStatus decode_frame(const std::uint8_t* data, std::size_t n, Frame& out, std::size_t& consumed);
std::vector<std::uint8_t> encode_frame(FrameType type, std::uint8_t seq, const std::vector<std::uint8_t>& payload);
std::uint16_t fletcher16(const std::uint8_t* data, std::size_t n);

// Payloads ----------------------------------------------------------------------------------------

/// Report: pose in units of 1e-4 mm and 1e-6 deg (x, y, z, yaw, pitch, roll), controller flags.
struct Report {
  StateVector wTf;
  std::uint8_t robot_flags = 0;  ///< RobotFlag bits (kNearJointLimit ...)
  std::uint8_t status = 0;       ///< kStatus* bits
};
constexpr std::uint8_t kStatusFault = 1u << 0;     ///< the controller stopped the arm
constexpr std::uint8_t kStatusLastLate = 1u << 1;  ///< no correction arrived for the previous cycle

/// Correction: six values per cycle, translation in 1e-3 mm, rotation vector in 1e-5 deg, plus mode bits.
enum ModeBits : std::uint8_t { kModeWorld = 1u << 0, kModeCumulative = 1u << 1 };
struct Correction {
  std::array<double, 3> d_mm{0, 0, 0};    ///< translation over the cycle
  std::array<double, 3> r_deg{0, 0, 0};   ///< rotation vector over the cycle (axis * angle)
  std::uint8_t mode = 0;
};

std::vector<std::uint8_t> encode_report_payload(const Report& r);
std::vector<std::uint8_t> encode_correction_payload(const Correction& c);
std::vector<std::uint8_t> encode_place_payload(const StateVector& wTf);
std::vector<std::uint8_t> encode_place_ack_payload(bool ok);
// false when the frame has another type or length (never reads past the payload).
bool decode_report(const Frame& f, Report& out);
bool decode_correction(const Frame& f, Correction& out);
bool decode_place(const Frame& f, StateVector& out);
bool decode_place_ack(const Frame& f, bool& ok);

/// A byte stream split into frames, counting what it had to throw away.
class FrameReader {
 public:
  void feed(const std::uint8_t* data, std::size_t n);
  /// Next complete frame, or false when more bytes are needed.
  bool next(Frame& out);
  std::uint64_t checksum_errors() const { return checksum_errors_; }
  std::uint64_t resyncs() const { return resyncs_; }  ///< times bytes were skipped to find a frame
  std::uint64_t bytes_skipped() const { return bytes_skipped_; }
  std::size_t buffered() const { return buf_.size(); }

 private:
  std::vector<std::uint8_t> buf_;
  std::uint64_t checksum_errors_ = 0, resyncs_ = 0, bytes_skipped_ = 0;
};

}  // namespace humanpt::alter
