#include "core/tracker_config.hpp"

#include "skeleton/hand_model.hpp"

namespace steadyhand {

TrackerConfig::TrackerConfig() {
  for (int h = 0; h < SH_HAND_COUNT; ++h) {
    const skeleton::HandGeometry g = skeleton::default_geometry(static_cast<sh_hand>(h));
    HandConfig c;
    for (int s = 0; s < SH_SEGMENT_COUNT; ++s) c.bone_length_m[s] = g.bone_length_m[s];
    for (int k = 0; k < 3; ++k) c.anchor_yup[k] = g.anchor_m[k];
    hands_[h].store(c);
  }
  global_.store(GlobalConfig{});
}

}  // namespace steadyhand
