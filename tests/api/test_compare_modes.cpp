// Three correction modes from one tracker (SH_TRACKER_COMPARE_MODES and
// sh_tracker_get_hand_pose_in_mode): the same samples seen by OFF, PAPER and IMPROVED, each
// the hand a tracker of that mode alone would give, and the misuse of the call.
#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "steadyhand/steadyhand.h"

namespace {

// 60 s of simulated time with every gyro biased by 2 deg/s, run as fast as possible (the
// samples, and so the filters, are the same on every run: one seed).
const char* kSim = "sim:?realtime=0&duration_s=60&bias_dps=2&motion=demo&seed=4";

sh_tracker* make_tracker(sh_filter_mode mode, uint32_t flags) {
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  d.filter_mode = mode;
  d.flags = flags;
  sh_tracker* t = nullptr;
  EXPECT_EQ(sh_tracker_create(&d, &t), SH_OK) << sh_get_last_error_message();
  return t;
}

/// Runs kSim to its end in `t`.
void run_to_end(sh_tracker* t) {
  sh_source_id src = 0;
  ASSERT_EQ(sh_tracker_add_source(t, kSim, &src), SH_OK) << sh_get_last_error_message();
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  sh_source_status st{};
  st.struct_size = sizeof st;
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  do {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_EQ(sh_tracker_get_source_status(t, src, &st), SH_OK);
  } while (st.state != SH_SOURCE_FINISHED && std::chrono::steady_clock::now() < deadline);
  ASSERT_EQ(st.state, SH_SOURCE_FINISHED) << "the simulation did not finish within 60 s";
}

double angle_deg(const sh_quat& a, const sh_quat& b) {
  double d =
      std::fabs(double{a.x} * b.x + double{a.y} * b.y + double{a.z} * b.z + double{a.w} * b.w);
  return 2.0 * std::acos(std::fmin(1.0, d)) * 180.0 / M_PI;
}

/// The palm's orientation error to the simulator's truth, degrees.
double palm_error_deg(sh_tracker* t, const sh_hand_pose& hp) {
  sh_pose truth{};
  EXPECT_EQ(sh_tracker_get_segment_truth(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &truth), SH_OK);
  return angle_deg(hp.segments[SH_SEGMENT_PALM].orientation, truth.orientation);
}

bool same_orientations(const sh_hand_pose& a, const sh_hand_pose& b) {
  for (int s = 0; s < SH_SEGMENT_COUNT; ++s) {
    const sh_quat &p = a.segments[s].orientation, &q = b.segments[s].orientation;
    if (p.x != q.x || p.y != q.y || p.z != q.z || p.w != q.w) return false;
  }
  return true;
}

TEST(CompareModes, OneTrackerShowsEachModeAsATrackerOfThatModeWould) {
  sh_tracker* both = make_tracker(SH_FILTER_MODE_IMPROVED, SH_TRACKER_COMPARE_MODES);
  sh_tracker* paper = make_tracker(SH_FILTER_MODE_PAPER, 0);
  run_to_end(both);
  run_to_end(paper);

  sh_hand_pose off{}, pap{}, imp{}, own{}, paper_alone{};
  ASSERT_EQ(sh_tracker_get_hand_pose_in_mode(both, SH_HAND_RIGHT, SH_FILTER_MODE_OFF, &off), SH_OK);
  ASSERT_EQ(sh_tracker_get_hand_pose_in_mode(both, SH_HAND_RIGHT, SH_FILTER_MODE_PAPER, &pap),
            SH_OK);
  ASSERT_EQ(sh_tracker_get_hand_pose_in_mode(both, SH_HAND_RIGHT, SH_FILTER_MODE_IMPROVED, &imp),
            SH_OK);
  ASSERT_EQ(sh_tracker_get_hand_pose(both, SH_HAND_RIGHT, &own), SH_OK);
  ASSERT_EQ(sh_tracker_get_hand_pose(paper, SH_HAND_RIGHT, &paper_alone), SH_OK);
  for (const sh_hand_pose* h : {&off, &pap, &imp}) {
    EXPECT_TRUE(h->flags & SH_HAND_ACTIVE);
    EXPECT_EQ(h->timestamp_ns, own.timestamp_ns);  // the same last sample
  }
  // The tracker's own mode is the hand it hands out; PAPER alongside is, bit for bit, what a
  // PAPER tracker on the same samples gives.
  EXPECT_TRUE(same_orientations(imp, own));
  EXPECT_TRUE(same_orientations(pap, paper_alone));
  EXPECT_FALSE(same_orientations(pap, imp));

  // After a minute of 2 deg/s bias the gyro alone has drifted far; both corrections hold.
  const double e_off = palm_error_deg(both, off), e_pap = palm_error_deg(both, pap),
               e_imp = palm_error_deg(both, imp);
  std::printf("palm error after 60 s: OFF %.2f deg, PAPER %.2f deg, IMPROVED %.2f deg\n", e_off,
              e_pap, e_imp);
  EXPECT_GT(e_off, 30.0);
  EXPECT_LT(e_pap, 10.0);
  EXPECT_LT(e_imp, 10.0);
  sh_tracker_destroy(paper);
  sh_tracker_destroy(both);
}

TEST(CompareModes, WithoutTheFlagOnlyTheOwnModeAndOffAreThere) {
  sh_tracker* t = make_tracker(SH_FILTER_MODE_IMPROVED, 0);
  sh_hand_pose hp{};
  // Before any source: no data, not an error.
  ASSERT_EQ(sh_tracker_get_hand_pose_in_mode(t, SH_HAND_RIGHT, SH_FILTER_MODE_OFF, &hp), SH_OK);
  EXPECT_EQ(hp.flags, 0u);
  EXPECT_EQ(sh_tracker_get_hand_pose_in_mode(t, SH_HAND_RIGHT, SH_FILTER_MODE_IMPROVED, &hp),
            SH_OK);
  EXPECT_EQ(sh_tracker_get_hand_pose_in_mode(t, SH_HAND_RIGHT, SH_FILTER_MODE_PAPER, &hp),
            SH_ERROR_INVALID_STATE);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("SH_TRACKER_COMPARE_MODES"),
            std::string::npos)
      << sh_get_last_error_message();
  sh_tracker_destroy(t);
}

TEST(CompareModes, MisuseIsRefusedWithAClearError) {
  sh_tracker* t = make_tracker(SH_FILTER_MODE_PAPER, SH_TRACKER_COMPARE_MODES);
  sh_hand_pose hp{};
  EXPECT_EQ(sh_tracker_get_hand_pose_in_mode(t, SH_HAND_RIGHT, static_cast<sh_filter_mode>(7), &hp),
            SH_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("mode"), std::string::npos);
  EXPECT_EQ(sh_tracker_get_hand_pose_in_mode(t, static_cast<sh_hand>(5), SH_FILTER_MODE_OFF, &hp),
            SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(sh_tracker_get_hand_pose_in_mode(t, SH_HAND_RIGHT, SH_FILTER_MODE_OFF, nullptr),
            SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(sh_tracker_get_hand_pose_in_mode(nullptr, SH_HAND_RIGHT, SH_FILTER_MODE_OFF, &hp),
            SH_ERROR_INVALID_HANDLE);
  sh_tracker_destroy(t);

  // A flag this library does not know is refused at creation, naming the field.
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  d.flags = 0x80u;
  sh_tracker* bad = reinterpret_cast<sh_tracker*>(1);
  EXPECT_EQ(sh_tracker_create(&d, &bad), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(bad, nullptr);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("desc->flags"), std::string::npos);
}

}  // namespace
