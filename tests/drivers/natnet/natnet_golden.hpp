// Golden NatNet vectors for the tests (tests/data/natnet/golden, via STEADYHAND_TEST_DATA).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace natnet_test {

/// Reads tests/data/natnet/golden/NAME; fails the current test if it is missing.
std::vector<uint8_t> golden(const std::string& name);
/// Path of a golden file.
std::string golden_path(const std::string& name);
std::string test_data_dir();

}  // namespace natnet_test
