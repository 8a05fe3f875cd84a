// Fuzz target: the recording reader on arbitrary bytes. Invariants: never crashes; a
// non-recording is refused with SH_ERROR_FORMAT (or IO), never anything else; every record it
// returns lies inside the input, in increasing file order; every issue has a message.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "base/error.hpp"
#include "record/reader.hpp"

using namespace steadyhand;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<uint8_t> bytes(data, data + size);
  try {
    record::ReadAll all = record::read_all(bytes);
    uint64_t last = 0;
    bool first = true;
    for (const auto& r : all.records) {
      if (r.offset >= size || r.payload.size() > size || (!first && r.offset <= last)) std::abort();
      last = r.offset;
      first = false;
    }
    for (const auto& i : all.issues) {
      if (i.offset > size || record::Reader::describe(i).empty()) std::abort();
    }
  } catch (const Error& e) {
    if (e.code() != SH_ERROR_FORMAT && e.code() != SH_ERROR_IO) std::abort();
  }
  return 0;
}
