// Fuzz target: the Yost 3-Space frame decoder on arbitrary bytes in arbitrary chunks.
// Invariants: never crashes, frames fit their buffer, the counters add up.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "drivers/yost/codec.hpp"

using namespace steadyhand::yost;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3) return 0;
  FrameDecoder d;
  // The first bytes choose the decoder's expectations: a stream size and an outstanding reply.
  d.set_stream_length(data[0] % 2 ? 36 : static_cast<size_t>(data[0] % 64));
  if (data[1] & 1) d.expect_reply(data[1], data[2] % 40);
  size_t chunk = 1 + data[2] % 17;
  uint64_t accepted = 0;
  for (size_t pos = 3; pos < size; pos += chunk) {
    size_t n = pos + chunk <= size ? chunk : size - pos;
    d.push(data + pos, n);
    while (const Frame* f = d.next()) {
      if (f->size > f->data.size()) std::abort();
      ++accepted;
    }
  }
  const DecoderStats& s = d.stats();
  if (s.frames != accepted) std::abort();
  if (s.dropped_bytes > size) std::abort();
  return 0;
}
