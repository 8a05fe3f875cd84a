#include "drivers/natnet/natnet_golden.hpp"

#include <cstdlib>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

namespace natnet_test {

std::string test_data_dir() {
  const char* d = std::getenv("STEADYHAND_TEST_DATA");
  return d ? d : "";
}

std::string golden_path(const std::string& name) {
  return test_data_dir() + "/natnet/golden/" + name;
}

std::vector<uint8_t> golden(const std::string& name) {
  EXPECT_FALSE(test_data_dir().empty()) << "STEADYHAND_TEST_DATA is not set (CTest sets it)";
  std::ifstream f(golden_path(name), std::ios::binary);
  EXPECT_TRUE(f.good()) << "missing golden file " << name;
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace natnet_test
