// Internal error type: thrown inside the library, turned into sh_result by src/api.
#pragma once

#include <stdexcept>
#include <string>

#include "steadyhand/steadyhand.h"

namespace steadyhand {

class Error : public std::runtime_error {
 public:
  Error(sh_result code, const std::string& message) : std::runtime_error(message), code_(code) {}
  sh_result code() const noexcept { return code_; }

 private:
  sh_result code_;
};

}  // namespace steadyhand
