// The cube task through the C API alone (sh_cube_task_*), as every front end drives it: the
// simulated participant (sim:?motion=cube_task in simulated time) until every trial is done,
// Table 1 against the C++ path of `steadyhand cube-stats`, and misuse.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/run_process.hpp"
#include "steadyhand_experiments/cube_task.hpp"

using namespace steadyhand::testing;
namespace ex = steadyhand::experiments;

namespace {

sh_cube_task_state state_of(const sh_cube_task* task) {
  sh_cube_task_state s{};
  s.struct_size = sizeof s;
  EXPECT_EQ(sh_cube_task_get_state(task, &s), SH_OK) << sh_get_last_error_message();
  return s;
}

sh_hand_pose knuckle_at(sh_vec3 p, int64_t t_ns, bool valid = true) {
  sh_hand_pose h{};
  sh_pose& k = h.segments[SH_SEGMENT_INDEX_PROXIMAL];
  k.flags = valid ? (SH_POSE_POSITION_VALID | SH_POSE_ORIENTATION_VALID) : 0u;
  k.position_m = p;
  k.timestamp_ns = t_ns;
  h.timestamp_ns = t_ns;
  h.flags = SH_HAND_ACTIVE;
  return h;
}

sh_event flex_begin(int64_t t_ns, sh_hand hand = SH_HAND_RIGHT) {
  sh_event e{};
  e.type = SH_EVENT_FLEX_BEGIN;
  e.hand = hand;
  e.timestamp_ns = t_ns;
  return e;
}

std::string cli() {
  const char* c = std::getenv("STEADYHAND_CLI");
  return c ? c : "";
}

}  // namespace

// The simulated participant does three trials; a front end's loop: every "frame" the hand pose
// and then every event, fed to the task, until it says DONE.
TEST(CubeTaskApi, TheSimulatedParticipantCompletesEveryTrial) {
  sh_tracker_desc d;
  sh_tracker_desc_init(&d);
  sh_tracker* t = nullptr;
  ASSERT_EQ(sh_tracker_create(&d, &t), SH_OK);
  sh_source_id src = 0;
  ASSERT_EQ(sh_tracker_add_source(
                t, "sim:?motion=cube_task&realtime=0&duration_s=90&speed=10&seed=5", &src),
            SH_OK)
      << sh_get_last_error_message();
  sh_cube_task_desc cd;
  ASSERT_EQ(sh_cube_task_desc_init(&cd), SH_OK);
  cd.trials = 3;
  cd.convention = d.convention;
  std::snprintf(cd.subject_id, sizeof cd.subject_id, "%s", "S,07");  // the comma becomes '_'
  sh_cube_task* task = nullptr;
  ASSERT_EQ(sh_cube_task_create(&cd, &task), SH_OK) << sh_get_last_error_message();
  EXPECT_EQ(state_of(task).phase, SH_CUBE_PHASE_WAITING_FOR_HAND);
  EXPECT_EQ(state_of(task).cube_role, SH_CUBE_ROLE_NONE);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);

  sh_source_status st{};
  st.struct_size = sizeof st;
  uint32_t acquisitions_seen = 0;
  bool saw_blue = false, saw_red = false, finished = false;
  for (int frame = 0; frame < 100000; ++frame) {
    sh_hand_pose hp;
    ASSERT_EQ(sh_tracker_get_hand_pose(t, cd.hand, &hp), SH_OK);
    ASSERT_EQ(sh_cube_task_update(task, &hp), SH_OK);
    sh_event e;
    while (sh_tracker_poll_event(t, &e) == SH_OK)
      ASSERT_EQ(sh_cube_task_handle_event(task, &e), SH_OK);
    sh_cube_task_state s = state_of(task);
    saw_blue |= s.cube_role == SH_CUBE_ROLE_START;
    saw_red |= s.cube_role == SH_CUBE_ROLE_TARGET;
    if (s.phase == SH_CUBE_PHASE_RED) {
      EXPECT_NE(std::string(s.prompt).find(sh_cube_name(s.red_cube)), std::string::npos)
          << s.prompt;
    }
    acquisitions_seen = s.acquisitions;
    if (s.phase == SH_CUBE_PHASE_DONE) {
      finished = true;
      break;
    }
    if (sh_tracker_get_source_status(t, src, &st) == SH_OK && st.state == SH_SOURCE_FINISHED) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // a 500 Hz "frame rate"
  }
  sh_tracker_destroy(t);
  ASSERT_TRUE(finished) << "after " << acquisitions_seen << " acquisitions";
  EXPECT_TRUE(saw_blue && saw_red);

  sh_cube_task_state s = state_of(task);
  EXPECT_EQ(s.trials_done, 3u);
  EXPECT_EQ(s.acquisitions, 18u);  // per trial the blue cube and five red ones
  EXPECT_EQ(s.cube_role, SH_CUBE_ROLE_NONE);
  EXPECT_EQ(std::string(s.prompt).rfind("Done: 3 trials", 0), 0u) << s.prompt;

  // The trials through the C API, as the C++ results the CLI reads.
  std::vector<ex::TrialResult> results;
  for (uint32_t i = 0; i < s.trials_done; ++i) {
    sh_cube_trial tr{};
    tr.struct_size = sizeof tr;
    ASSERT_EQ(sh_cube_task_get_trial(task, i, &tr), SH_OK);
    EXPECT_EQ(tr.trial, i + 1);
    ex::TrialResult r;
    r.subject_id = "S_07";
    r.trial = static_cast<int>(tr.trial);
    double sum = 0;
    for (size_t c = 0; c < 5; ++c) {
      r.time_s[c] = tr.time_s[c];
      sum += tr.time_s[c];
      EXPECT_GT(tr.time_s[c], 1.0) << "trial " << i << " cube " << c;
      EXPECT_LT(tr.time_s[c], 8.0) << "trial " << i << " cube " << c;
    }
    r.total_s = tr.total_s;
    EXPECT_NEAR(tr.total_s, sum, 1e-9);
    EXPECT_NEAR(static_cast<double>(tr.finished_ns - tr.started_ns) * 1e-9, sum, 1e-6);
    results.push_back(r);
  }

  // Table 1: the C API's summary is the experiments library's table1 of the same trials.
  sh_cube_summary sum{};
  sum.struct_size = sizeof sum;
  ASSERT_EQ(sh_cube_task_get_summary(task, &sum), SH_OK);
  ex::Table1 ref = ex::table1(results);
  EXPECT_EQ(sum.trials, 3u);
  for (int c = 0; c < 6; ++c) {
    const sh_cube_stat& a = c < 5 ? sum.cube[c] : sum.total;
    const ex::Stat& b = c < 5 ? ref.cube[static_cast<size_t>(c)] : ref.total;
    EXPECT_EQ(static_cast<int>(a.n), b.n) << c;
    EXPECT_NEAR(a.mean_s, b.mean, 1e-12) << c;
    EXPECT_NEAR(a.sd_s, b.sd, 1e-12) << c;
    EXPECT_DOUBLE_EQ(a.min_s, b.min) << c;
    EXPECT_DOUBLE_EQ(a.max_s, b.max) << c;
  }

  // The files the task writes are the experiments library's, byte for byte; and
  // `steadyhand cube-stats` on the task's results CSV gives the task's Table 1 (to the CSV's
  // three decimals).
  TempDir dir("cube-api");
  ASSERT_EQ(
      sh_cube_task_write_csv(task, (dir / "results.csv").c_str(), (dir / "table1.csv").c_str()),
      SH_OK)
      << sh_get_last_error_message();
  std::string e;
  ASSERT_TRUE(ex::write_results_csv(dir / "ref_results.csv", results, &e)) << e;
  ASSERT_TRUE(ex::write_table1_csv(dir / "ref_table1.csv", ref, &e)) << e;
  EXPECT_EQ(read_text(dir / "results.csv"), read_text(dir / "ref_results.csv"));
  EXPECT_EQ(read_text(dir / "table1.csv"), read_text(dir / "ref_table1.csv"));
  EXPECT_NE(read_text(dir / "results.csv").find("\nS_07,3,"), std::string::npos);
  ASSERT_FALSE(cli().empty());
  ProcessResult p =
      run_process(shell_quote(cli()) + " cube-stats " + shell_quote(dir / "results.csv") + " -o " +
                  shell_quote(dir / "cli_table1.csv"));
  ASSERT_EQ(p.exit_code, 0) << p.out;
  std::vector<ex::TrialResult> back;
  ASSERT_TRUE(ex::read_results_csv(dir / "results.csv", &back, &e)) << e;
  ex::Table1 cli_table = ex::table1(back);
  for (int c = 0; c < 6; ++c) {
    const sh_cube_stat& a = c < 5 ? sum.cube[c] : sum.total;
    const ex::Stat& b = c < 5 ? cli_table.cube[static_cast<size_t>(c)] : cli_table.total;
    EXPECT_NEAR(a.mean_s, b.mean, 0.0006) << c;
    EXPECT_NEAR(a.min_s, b.min, 0.0006) << c;
    EXPECT_NEAR(a.max_s, b.max, 0.0006) << c;
  }
  EXPECT_FALSE(read_text(dir / "cli_table1.csv").empty());
  sh_cube_task_destroy(task);
}

// The geometry in each convention: the first valid knuckle position is the origin; the front
// cube is 0.25 m forward (-Z right-handed Y-up, +Z Unity, +Y ENU).
TEST(CubeTaskApi, CubesAreInTheConventionOfThePosesFed) {
  struct Case {
    sh_convention c;
    sh_vec3 front;
  } cases[] = {{SH_CONVENTION_RIGHT_HANDED_Y_UP, {0, 0, -0.25f}},
               {SH_CONVENTION_UNITY, {0, 0, 0.25f}},
               {SH_CONVENTION_ENU, {0, 0.25f, 0}}};
  for (const Case& k : cases) {
    sh_cube_task_desc cd;
    sh_cube_task_desc_init(&cd);
    cd.convention = k.c;
    sh_cube_task* task = nullptr;
    ASSERT_EQ(sh_cube_task_create(&cd, &task), SH_OK);
    const sh_vec3 o = {0.1f, 1.0f, -0.4f};
    sh_hand_pose none = knuckle_at({0, 0, 0}, 1, false);
    sh_cube_task_update(task, &none);  // not valid: still waiting
    EXPECT_EQ(state_of(task).phase, SH_CUBE_PHASE_WAITING_FOR_HAND);
    sh_hand_pose hp = knuckle_at(o, 2);
    sh_cube_task_update(task, &hp);
    sh_cube_task_state s = state_of(task);
    EXPECT_EQ(s.phase, SH_CUBE_PHASE_BLUE);
    EXPECT_EQ(s.cube_role, SH_CUBE_ROLE_START);
    EXPECT_TRUE(s.flags & SH_CUBE_TOUCHING);
    EXPECT_FLOAT_EQ(s.cube_edge_m, 0.10f);
    EXPECT_FLOAT_EQ(s.origin_m.x, o.x);
    sh_event e = flex_begin(3);
    sh_cube_task_handle_event(task, &e);
    s = state_of(task);
    EXPECT_EQ(s.phase, SH_CUBE_PHASE_RED);
    EXPECT_EQ(s.red_cube, 0);
    EXPECT_EQ(s.cube_role, SH_CUBE_ROLE_TARGET);
    EXPECT_NEAR(s.cube_centre_m.x, o.x + k.front.x, 1e-6);
    EXPECT_NEAR(s.cube_centre_m.y, o.y + k.front.y, 1e-6);
    EXPECT_NEAR(s.cube_centre_m.z, o.z + k.front.z, 1e-6);
    sh_cube_task_destroy(task);
  }
}

TEST(CubeTaskApi, MisuseGivesClearErrors) {
  sh_cube_task* task = nullptr;
  // Bad arguments and descriptors: nothing is created and the message names the field.
  EXPECT_EQ(sh_cube_task_create(nullptr, nullptr), SH_ERROR_INVALID_ARGUMENT);
  sh_cube_task_desc cd;
  EXPECT_EQ(sh_cube_task_desc_init_sized(nullptr, sizeof cd), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(sh_cube_task_desc_init_sized(&cd, 8), SH_ERROR_STRUCT_SIZE);
  struct Bad {
    void (*edit)(sh_cube_task_desc&);
    const char* field;
  } bad[] = {
      {[](sh_cube_task_desc& x) { x.trials = 0; }, "trials"},
      {[](sh_cube_task_desc& x) { x.trials = SH_CUBE_MAX_TRIALS + 1; }, "trials"},
      {[](sh_cube_task_desc& x) { x.hand = static_cast<sh_hand>(7); }, "hand"},
      {[](sh_cube_task_desc& x) { x.convention = static_cast<sh_convention>(9); }, "convention"},
      {[](sh_cube_task_desc& x) { x.cube_edge_m = -0.1f; }, "cube_edge_m"},
      {[](sh_cube_task_desc& x) { x.cube_edge_m = NAN; }, "cube_edge_m"},
      {[](sh_cube_task_desc& x) { x.cube_distance_m = 0.05f; }, "cube_distance_m"},
      {[](sh_cube_task_desc& x) { std::memset(x.subject_id, 'a', sizeof x.subject_id); },
       "subject_id"},
      {[](sh_cube_task_desc& x) { x.struct_size = 40; }, "struct_size"},
  };
  for (const Bad& b : bad) {
    sh_cube_task_desc_init(&cd);
    b.edit(cd);
    task = reinterpret_cast<sh_cube_task*>(&cd);  // must be reset to NULL on failure
    sh_result r = sh_cube_task_create(&cd, &task);
    EXPECT_TRUE(r == SH_ERROR_INVALID_ARGUMENT || r == SH_ERROR_STRUCT_SIZE) << b.field;
    EXPECT_EQ(task, nullptr) << b.field;
    EXPECT_NE(std::string(sh_get_last_error_message()).find(b.field), std::string::npos)
        << b.field << ": " << sh_get_last_error_message();
  }

  // NULL, another kind of handle, a destroyed handle: SH_ERROR_INVALID_HANDLE, never read.
  sh_hand_pose hp{};
  sh_event ev = flex_begin(1);
  sh_cube_task_state s{};
  s.struct_size = sizeof s;
  EXPECT_EQ(sh_cube_task_update(nullptr, &hp), SH_ERROR_INVALID_HANDLE);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("NULL"), std::string::npos);
  sh_tracker_desc td;
  sh_tracker_desc_init(&td);
  sh_tracker* tracker = nullptr;
  ASSERT_EQ(sh_tracker_create(&td, &tracker), SH_OK);
  auto* wrong = reinterpret_cast<sh_cube_task*>(tracker);
  EXPECT_EQ(sh_cube_task_get_state(wrong, &s), SH_ERROR_INVALID_HANDLE);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("not a live cube task handle"),
            std::string::npos);
  sh_cube_task_destroy(wrong);  // not a task: left alone
  EXPECT_EQ(sh_tracker_get_hand_pose(tracker, SH_HAND_RIGHT, &hp), SH_OK) << "still live";
  sh_tracker_destroy(tracker);

  ASSERT_EQ(sh_cube_task_create(nullptr, &task), SH_OK);  // NULL desc: the defaults
  EXPECT_EQ(state_of(task).trials, 3u);
  EXPECT_EQ(sh_cube_task_get_state(task, nullptr), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(sh_cube_task_update(task, nullptr), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(sh_cube_task_handle_event(task, nullptr), SH_ERROR_INVALID_ARGUMENT);
  s.struct_size = 16;
  EXPECT_EQ(sh_cube_task_get_state(task, &s), SH_ERROR_STRUCT_SIZE);
  sh_cube_trial tr{};
  tr.struct_size = sizeof tr;
  EXPECT_EQ(sh_cube_task_get_trial(task, 0, &tr), SH_ERROR_NOT_FOUND);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("no completed trial 0"),
            std::string::npos);
  sh_cube_summary sum{};
  sum.struct_size = sizeof sum;
  EXPECT_EQ(sh_cube_task_get_summary(task, &sum), SH_OK);
  EXPECT_EQ(sum.trials, 0u);
  EXPECT_EQ(sum.total.n, 0u);
  EXPECT_EQ(sh_cube_task_write_csv(task, nullptr, nullptr), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(sh_cube_task_write_csv(task, "/nonexistent-dir/r.csv", nullptr), SH_ERROR_IO);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("/nonexistent-dir/r.csv"),
            std::string::npos);
  EXPECT_EQ(sh_cube_name(0), std::string("front"));
  EXPECT_EQ(sh_cube_name(4), std::string("down"));
  EXPECT_EQ(sh_cube_name(5), nullptr);
  EXPECT_EQ(sh_cube_name(-1), nullptr);
  sh_cube_task_destroy(task);
  EXPECT_EQ(sh_cube_task_update(task, &hp), SH_ERROR_INVALID_HANDLE);
  EXPECT_EQ(sh_cube_task_handle_event(task, &ev), SH_ERROR_INVALID_HANDLE);
  EXPECT_EQ(sh_cube_task_get_state(task, &s), SH_ERROR_INVALID_HANDLE);
  sh_cube_task_destroy(task);  // twice: nothing
  sh_cube_task_destroy(nullptr);
}
