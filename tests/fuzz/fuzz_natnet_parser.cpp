// Fuzz target: the NatNet client parser on arbitrary datagrams, for every supported version.
// Invariants: never crashes, never allocates beyond O(datagram) (the rss limit catches it),
// an error always names its offset inside the datagram.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "drivers/natnet/natnet_parser.hpp"

using namespace steadyhand::natnet;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const Version versions[] = {Version{3, 0, 0, 0}, Version{3, 1, 0, 0}, Version{4, 0, 0, 0},
                                     Version{4, 1, 0, 0}, Version{4, 2, 0, 0}};
  const Version& v = versions[data[0] % 5];
  Message m;
  ParseResult r = parse_message(data + 1, size - 1, v, m);
  if (!r.ok && r.error.empty()) std::abort();
  if (!r.ok && r.offset > size) std::abort();
  return 0;
}
