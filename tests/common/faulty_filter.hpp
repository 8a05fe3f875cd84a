// The orientation filter with fault injection (tests only; faulty_filter.cpp instantiates it).
#pragma once

#include "filter/orientation_filter.hpp"

namespace steadyhand {
using FaultyOrientationFilter = BasicOrientationFilter<true>;
extern template class BasicOrientationFilter<true>;
}  // namespace steadyhand
