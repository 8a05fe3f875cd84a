// The simulated participant (sim:?motion=cube_task) against the cube-task state machine,
// through the public C API, polled like a front end polls (no rendering).
#include <chrono>
#include <cstdio>
#include <thread>

#include <gtest/gtest.h>

#include "steadyhand_experiments/cube_task.hpp"

using namespace steadyhand::experiments;

namespace {

struct ParticipantRun {
  int acquisitions = 0, flexes = 0;
  std::vector<TrialResult> results;
};

ParticipantRun run_participant(const char* uri, int trials) {
  ParticipantRun out;
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  sh_tracker* t = nullptr;
  EXPECT_EQ(sh_tracker_create(&d, &t), SH_OK);
  sh_source_id src = 0;
  EXPECT_EQ(sh_tracker_add_source(t, uri, &src), SH_OK) << sh_get_last_error_message();
  EXPECT_EQ(sh_tracker_start(t), SH_OK);
  CubeTask task({"sim", trials, SH_HAND_RIGHT, SH_CONVENTION_RIGHT_HANDED_Y_UP});
  sh_source_status st{};
  st.struct_size = sizeof st;
  for (int i = 0; i < 200000 && task.phase() != CubePhase::Done; ++i) {
    sh_hand_pose hp;
    sh_tracker_get_hand_pose(t, SH_HAND_RIGHT, &hp);
    task.on_pose(hp);
    sh_event e;
    while (sh_tracker_poll_event(t, &e) == SH_OK) task.on_event(e);
    if (sh_tracker_get_source_status(t, src, &st) == SH_OK && st.state == SH_SOURCE_FINISHED) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // a 500 Hz "frame rate"
  }
  out.acquisitions = task.acquisitions();
  out.flexes = task.flex_events();
  out.results = task.results();
  sh_tracker_destroy(t);
  return out;
}

}  // namespace

TEST(CubeParticipant, CompletesATrialWithFiveRedCubesInHumanTimes) {
  ParticipantRun r =
      run_participant("sim:?motion=cube_task&realtime=0&duration_s=40&speed=10&seed=5", 1);
  ASSERT_EQ(r.results.size(), 1u);
  EXPECT_EQ(r.acquisitions, 6);
  const TrialResult& tr = r.results[0];
  std::printf("seed 5: front %.2f left %.2f right %.2f up %.2f down %.2f total %.2f s\n",
              tr.time_s[0], tr.time_s[1], tr.time_s[2], tr.time_s[3], tr.time_s[4], tr.total_s);
  for (double s : tr.time_s) {
    EXPECT_GT(s, 1.0);
    EXPECT_LT(s, 8.0);
  }
}

TEST(CubeParticipant, NeverFlexingAcquiresNothing) {
  ParticipantRun r =
      run_participant("sim:?motion=cube_task&flex=0&realtime=0&duration_s=20&speed=20", 1);
  EXPECT_EQ(r.acquisitions, 0);
  EXPECT_EQ(r.flexes, 0);
  EXPECT_TRUE(r.results.empty());
}

TEST(CubeParticipant, SpeedNeedsSimulatedTime) {
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  sh_tracker* t = nullptr;
  ASSERT_EQ(sh_tracker_create(&d, &t), SH_OK);
  EXPECT_EQ(sh_tracker_add_source(t, "sim:?motion=cube_task&speed=4", nullptr), SH_ERROR_URI);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("speed"), std::string::npos);
  EXPECT_EQ(sh_tracker_add_source(t, "sim:?motion=cube_task&flex=maybe", nullptr), SH_ERROR_URI);
  EXPECT_EQ(
      sh_tracker_add_source(t, "sim:?motion=cube_task&realtime=0&duration_s=1&speed=-1", nullptr),
      SH_ERROR_URI);
  sh_tracker_destroy(t);
}
