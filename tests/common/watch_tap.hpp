// The test seam into a tracker's pipeline: a sample tap (base/sample_tap.hpp) that calls a
// function with every channel state the pipeline publishes, on the driver thread that
// published it. Attach it to a stopped tracker; detach it before the function's captures go.
#pragma once

#include <functional>
#include <utility>

#include "base/sample_tap.hpp"

namespace steadyhand::testing {

class WatchTap final : public SampleTap {
 public:
  using Fn = std::function<void(sh_channel_id, const ChannelSnapshot&)>;
  explicit WatchTap(Fn fn) : fn_(std::move(fn)) {}
  bool active() const override { return true; }
  void imu(int, sh_channel_id, int64_t, const ImuSample&) override {}
  void position(int, sh_channel_id, int64_t, const PositionSample&) override {}
  void published(sh_channel_id channel, const ChannelSnapshot& snapshot) override {
    fn_(channel, snapshot);
  }

 private:
  Fn fn_;
};

}  // namespace steadyhand::testing
