// The production filter: fault injection compiled out.
#include "filter/orientation_filter_impl.hpp"

namespace steadyhand {
template class BasicOrientationFilter<false>;
}  // namespace steadyhand
