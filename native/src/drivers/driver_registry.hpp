// The table of source schemes compiled into this build (the drivers layer's one entry point:
// the core creates every driver through it, never by name).
#pragma once

#include <string>

#include "base/driver.hpp"

namespace steadyhand {

/// The factory for a scheme, or nullptr. Table in drivers/driver_registry.cpp.
DriverFactory find_driver_factory(const std::string& scheme);
/// Every scheme compiled in, for messages ("known: sim, yost, natnet").
std::string known_schemes();

}  // namespace steadyhand
