// The stress suite through a tracker (docs/filter.md "Stress suite"): the same scenarios as
// `sim:` sources in simulated time, the glove's three IMUs filtered by the tracker with its
// defaults (sh_tracker_desc_init), every published sample observed through the tracker's
// sample-observer seam and scored with the same bounds. 50 Hz (the rates are the other
// suite's job), seed 1.
#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "api/api_common.hpp"
#include "common/stress_harness.hpp"
#include "common/watch_tap.hpp"
#include "core/tracker.hpp"
#include "steadyhand/steadyhand.h"

using namespace steadyhand;
using namespace steadyhand::testing;

namespace {

Eigen::Quaterniond quat(const double q[4]) { return Eigen::Quaterniond(q[3], q[0], q[1], q[2]); }

}  // namespace

class FilterStressTracker : public ::testing::TestWithParam<StressScenario> {};

TEST_P(FilterStressTracker, ThreeImusThroughATrackerHoldTheBounds) {
  const StressScenario& s = GetParam();
  const double rate = 50.0;
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  sh_tracker* t = nullptr;
  ASSERT_EQ(sh_tracker_create(&d, &t), SH_OK) << sh_get_last_error_message();
  std::string uri = "sim:?" + s.uri_keys + "&realtime=0&marker=0&seed=1&rate_hz=50&duration_s=" +
                    std::to_string(s.duration_s);
  sh_source_id src;
  ASSERT_EQ(sh_tracker_add_source(t, uri.c_str(), &src), SH_OK)
      << uri << ": " << sh_get_last_error_message();
  sim::GloveModel model(stress_glove(s, 1));
  const double end_s = disturbance_end_s(s, model);
  std::mutex mu;
  std::map<sh_channel_id, StressScorer> scorers;
  std::map<sh_channel_id, int64_t> last_ns;
  Tracker& impl = t->impl;
  WatchTap watch([&](sh_channel_id id, const ChannelSnapshot& snap) {
    std::lock_guard<std::mutex> lock(mu);
    auto it = scorers.try_emplace(id, s, end_s).first;
    double t_s =
        static_cast<double>(snap.timestamp_ns - 1'000'000'000) * 1e-9;  // sim time from 1 s
    auto prev = last_ns.find(id);
    if (prev != last_ns.end() &&
        static_cast<double>(snap.timestamp_ns - prev->second) * 1e-9 > 3.0 / rate) {
      it->second.gap(t_s);
    }
    last_ns[id] = snap.timestamp_ns;
    if (!(snap.flags & SH_CHANNEL_VALID)) return;
    it->second.add(t_s, orientation_error(quat(snap.q), quat(snap.q_truth)));
  });
  impl.attach_tap(watch);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  for (;;) {
    sh_source_status st;
    st.struct_size = sizeof(st);
    ASSERT_EQ(sh_tracker_get_source_status(t, src, &st), SH_OK);
    if (st.state == SH_SOURCE_FINISHED || st.state == SH_SOURCE_FAILED) break;
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "the sim source did not finish";
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(sh_tracker_stop(t), SH_OK);
  impl.detach_tap(watch);
  sh_tracker_destroy(t);
  ASSERT_EQ(scorers.size(), 3u) << "the glove's three IMU channels";
  StressBounds bounds;
  for (const auto& [id, sc] : scorers) {
    std::printf("%-20s tracker channel %u: %s\n", s.name, static_cast<unsigned>(id),
                sc.outcome().describe().c_str());
    EXPECT_TRUE(sc.outcome().within(bounds))
        << s.name << " channel " << id << ": " << sc.outcome().describe();
  }
}

INSTANTIATE_TEST_SUITE_P(Suite, FilterStressTracker, ::testing::ValuesIn(stress_scenarios()),
                         [](const ::testing::TestParamInfo<StressScenario>& i) {
                           return std::string(i.param.name);
                         });
