// The fault-injection build of the orientation filter (the broken variants of
// FilterFault), instantiated only here: the library's own filter has no fault checks.
#include "common/faulty_filter.hpp"

#include "filter/orientation_filter_impl.hpp"

namespace steadyhand {
template class BasicOrientationFilter<true>;
}  // namespace steadyhand
