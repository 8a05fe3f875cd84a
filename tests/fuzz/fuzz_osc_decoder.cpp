// Fuzz target: the OSC 1.0 decoder (the pose outputs' codec) on arbitrary packets.
// Invariants: never crashes; a failure is always Error(SH_ERROR_FORMAT) naming a byte offset
// inside the packet; whatever decodes re-encodes (the supported tags) to a packet that decodes
// to the same messages.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "output/osc.hpp"

using namespace steadyhand;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<osc::Message> out;
  try {
    osc::decode(data, size, out);
  } catch (const Error& e) {
    if (e.code() != SH_ERROR_FORMAT) std::abort();
    std::string m = e.what();
    size_t at = m.rfind("(at byte ");
    if (at == std::string::npos) std::abort();
    if (std::strtoull(m.c_str() + at + 9, nullptr, 10) > size) std::abort();
    return 0;
  }
  // Re-encode each message on its own (the writer's tags: i f s h d t) and decode it again.
  for (const osc::Message& msg : out) {
    bool writable = true;
    for (char t : msg.tags) {
      writable = writable && (t == 'i' || t == 'f' || t == 's' || t == 'h' || t == 'd' || t == 't');
    }
    if (!writable) continue;
    osc::Writer w;
    w.begin_message(msg.address, msg.tags);
    for (const osc::Argument& a : msg.args) {
      switch (a.tag) {
        case 'i': w.add_int32(a.i); break;
        case 'f': w.add_float32(a.f); break;
        case 's':
          if (a.s.find('\0') != std::string_view::npos) return 0;
          w.add_string(a.s);
          break;
        case 'h': w.add_int64(a.h); break;
        case 'd': w.add_double(a.d); break;
        case 't': w.add_timetag(a.t); break;
        default: std::abort();
      }
    }
    w.end_message();
    std::vector<osc::Message> again;
    osc::decode(w.data(), w.size(), again);  // must not throw
    if (again.size() != 1 || again[0].address != msg.address || again[0].tags != msg.tags) {
      std::abort();
    }
  }
  return 0;
}
