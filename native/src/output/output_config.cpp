#include "output/output_config.hpp"

#include <stdexcept>

#include "base/error.hpp"
#include "base/udp_socket.hpp"
#include "base/uri.hpp"

namespace steadyhand::output {
namespace {

OutputConfig parse(const std::string& text) {
  Uri u = Uri::parse(text);
  OutputConfig c;
  c.uri = text;
  if (u.scheme == "vmc") {
    c.protocol = Protocol::kVmc;
  } else if (u.scheme == "osc") {
    c.protocol = Protocol::kOsc;
  } else {
    throw Error(SH_ERROR_UNKNOWN_SCHEME,
                "unknown output scheme '" + u.scheme + "' in '" + text + "' (known: vmc, osc)");
  }
  if (!u.has_authority || u.host.empty()) throw_bad_uri(text, "no host (expected //HOST:PORT)");
  if (!u.path.empty() && u.path != "/") throw_bad_uri(text, "unexpected path '" + u.path + "'");
  if (u.port) {
    c.port = *u.port;  // the URI parser refuses 0
  } else if (c.protocol == Protocol::kVmc) {
    c.port = kVmcDefaultPort;
  } else {
    throw_bad_uri(text, "no port (expected osc://HOST:PORT)");
  }
  c.host = u.host;
  UriOptions o(u);
  c.rate_hz = o.get_double("rate_hz", kDefaultRate_hz, 1, 1000);
  int hands = o.get_choice("hands", 0, {"both", "left", "right"});
  c.hands[SH_HAND_LEFT] = hands != 2;
  c.hands[SH_HAND_RIGHT] = hands != 1;
  if (c.protocol == Protocol::kVmc) {
    c.trackers = o.get_bool("trackers", true);
  } else {
    c.prefix = o.get_string("prefix", "/steadyhand");
    if (c.prefix.empty() || c.prefix[0] != '/' || c.prefix.back() == '/') {
      throw_bad_uri(text, "prefix '" + c.prefix + "' must start with '/' and not end with one");
    }
    for (char ch : c.prefix) {
      if (ch == ' ' || ch == '#' || ch == '*' || ch == ',' || ch == '?' || ch == '[' || ch == ']' ||
          ch == '{' || ch == '}') {
        throw_bad_uri(text, std::string("prefix holds '") + ch + "', not allowed in OSC addresses");
      }
    }
  }
  o.finish();
  try {
    c.addr_be = net::resolve_ipv4(c.host);
  } catch (const std::runtime_error& e) {
    throw Error(SH_ERROR_DEVICE, "output '" + text + "': " + e.what());
  }
  return c;
}

}  // namespace

OutputConfig parse_output_uri(const std::string& text) {
  try {
    return parse(text);
  } catch (const Error& e) {
    // The URI parser speaks of sources; this one is an output.
    std::string m = e.what();
    const std::string from = "bad source URI";
    if (m.rfind(from, 0) == 0) m = "bad output URI" + m.substr(from.size());
    throw Error(e.code(), m);
  }
}

}  // namespace steadyhand::output
