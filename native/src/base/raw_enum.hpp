// The 32-bit value of an enum that came from a caller. C callers and bindings may pass any
// 32-bit value in an enum argument or field (the ABI makes every enum 32 bits wide), but in
// C++ a value outside the enumerators' range is not a valid value of the enum type: reading
// it as one is undefined behaviour (UBSan: "load of value 4294967295, which is not a valid
// value for type 'sh_hand'"). So caller enums are read through memcpy and checked as
// integers before the library uses them as enums.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

namespace steadyhand {

template <typename E>
int32_t raw_enum(const E& value) noexcept {
  static_assert(std::is_enum_v<E> && sizeof(E) == sizeof(int32_t), "a 32-bit ABI enum");
  int32_t v;
  std::memcpy(&v, &value, sizeof(v));
  return v;
}

}  // namespace steadyhand
