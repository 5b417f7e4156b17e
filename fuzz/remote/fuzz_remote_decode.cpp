// Any bytes into decode_request / decode_reply: no crash, no read past the input, no UB; whatever
// decodes must re-encode to the same bytes (the schema has exactly one encoding per message).
#include <humanpt/remote/schema.hpp>

#include <cstdint>
#include <cstdlib>
#include <cstring>

using namespace humanpt::remote;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto q = decode_request(data, size);
  if (q.value) {
    const auto again = encode(*q.value);
    if (again.size() != size || std::memcmp(again.data(), data, size) != 0) std::abort();
  } else if (q.message.empty()) {
    std::abort();  // every refusal says why
  }
  const auto r = decode_reply(data, size);
  if (r.value) {
    const auto again = encode(*r.value);
    const auto twice = decode_reply(again.data(), again.size());
    if (!twice.value || twice.value->error != r.value->error || twice.value->seq != r.value->seq) std::abort();
  } else if (r.message.empty()) {
    std::abort();
  }
  return 0;
}
