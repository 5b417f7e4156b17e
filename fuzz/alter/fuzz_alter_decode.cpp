// Fuzzes the ALTER decoder: decode_frame on the raw input, the payload readers on what it accepts, and
// the streaming FrameReader fed in uneven chunks. Checks invariants, not just "does not crash".
#include <humanpt/alter/alter_protocol.hpp>

#include <cstdlib>

using namespace humanpt::alter;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Frame f;
  std::size_t used = 0;
  const DecodeStatus s = decode_frame(data, size, f, used);
  if (used > size) std::abort();
  if (s == DecodeStatus::NeedMore && used != 0) std::abort();
  if (s != DecodeStatus::NeedMore && s != DecodeStatus::Ok && used == 0) std::abort();  // must make progress
  if (s == DecodeStatus::Ok) {
    Report r;
    Correction c;
    humanpt::StateVector p;
    bool ok;
    decode_report(f, r), decode_correction(f, c), decode_place(f, p), decode_place_ack(f, ok);
    // Re-encoding an accepted frame gives the same bytes.
    const auto again = encode_frame(f.type, f.seq, f.payload);
    if (again.size() != used) std::abort();
    for (std::size_t i = 0; i < used; ++i)
      if (again[i] != data[i]) std::abort();
  }
  FrameReader reader;
  std::size_t off = 0, chunk = size ? (data[0] % 7) + 1 : 1;
  while (off < size) {
    const std::size_t n = std::min(chunk, size - off);
    reader.feed(data + off, n);
    off += n;
    while (reader.next(f)) {}
  }
  if (reader.buffered() > kHeaderBytes + kMaxPayloadBytes + kChecksumBytes) std::abort();  // bounded memory
  return 0;
}
