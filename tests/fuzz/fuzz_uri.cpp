// Fuzz target: source URIs — the generic parser and every scheme's option validation.
// Invariant: a bad URI is an Error with SH_ERROR_URI / SH_ERROR_UNSUPPORTED /
// SH_ERROR_UNKNOWN_SCHEME and a message; nothing else escapes; nothing opens a device
// (factories only validate).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "base/error.hpp"
#include "drivers/driver_registry.hpp"

using namespace steadyhand;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  try {
    Uri u = Uri::parse(text);
    if (DriverFactory f = find_driver_factory(u.scheme)) {
      std::unique_ptr<Driver> d = f(u);
      (void)d;
    }
  } catch (const Error& e) {
    sh_result c = e.code();
    if (c != SH_ERROR_URI && c != SH_ERROR_UNSUPPORTED && c != SH_ERROR_UNKNOWN_SCHEME &&
        c != SH_ERROR_IO && c != SH_ERROR_FORMAT) {
      std::abort();
    }
    if (std::string(e.what()).empty()) std::abort();
  }
  return 0;
}
