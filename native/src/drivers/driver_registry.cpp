// The table of source schemes compiled into this build.
#include <cstring>

#include "drivers/driver_registry.hpp"
#include "drivers/sim/sim_driver.hpp"
#ifdef SH_WITH_YOST
#  include "drivers/yost/yost_driver.hpp"
#endif
#ifdef SH_WITH_NATNET
#  include "drivers/natnet/natnet_driver.hpp"
#endif
#ifdef SH_WITH_REPLAY
#  include "drivers/replay/replay_driver.hpp"
#endif

namespace steadyhand {
namespace {

struct Entry {
  const char* scheme;
  DriverFactory factory;
};

const Entry kDrivers[] = {
    {"sim", &sim::make_sim_driver},
#ifdef SH_WITH_YOST
    {"yost", &yost::make_yost_driver},
#endif
#ifdef SH_WITH_NATNET
    {"natnet", &natnet::make_natnet_driver},
#endif
#ifdef SH_WITH_REPLAY
    {"replay", &replay::make_replay_driver},
#endif
};

}  // namespace

DriverFactory find_driver_factory(const std::string& scheme) {
  for (const Entry& e : kDrivers) {
    if (scheme == e.scheme) return e.factory;
  }
  return nullptr;
}

std::string known_schemes() {
  std::string s;
  for (const Entry& e : kDrivers) {
    if (!s.empty()) s += ", ";
    s += e.scheme;
  }
  return s;
}

}  // namespace steadyhand
