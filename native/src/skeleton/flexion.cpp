#include "skeleton/flexion.hpp"

namespace steadyhand::skeleton {

FlexDetector::Change FlexDetector::update(double flexion_rad, double begin_rad, double end_rad) {
  if (!flexed_ && flexion_rad > begin_rad) {
    flexed_ = true;
    return Change::Begin;
  }
  if (flexed_ && flexion_rad < end_rad) {
    flexed_ = false;
    return Change::End;
  }
  return Change::None;
}

}  // namespace steadyhand::skeleton
