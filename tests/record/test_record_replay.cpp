// Record from the simulator, replay through the same tracker machinery, and compare every
// per-sample output (each channel's published state after each sample, and the whole right
// hand's pose after each palm sample) bit for bit. Also: replay twice, paced replay, re-filtering
// (mode=off, filter=tracker), recorded calibration, and recording errors.
#include <cstring>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <csignal>
#include <thread>

#include <gtest/gtest.h>

#include "common/robustness_log.hpp"
#include "record/reader.hpp"
#include "record/record_helpers.hpp"

using namespace steadyhand;
using steadyhand::testing::Capture;
using steadyhand::testing::diff_captures;
using steadyhand::testing::run_captured;
using steadyhand::testing::TempDir;

namespace {
const char* kSim = "sim:?realtime=0&duration_s=8&motion=demo&seed=3";

size_t total_samples(const Capture& c) {
  size_t n = 0;
  for (const auto& [name, v] : c.channels) n += v.size();
  return n;
}
}  // namespace

TEST(RecordReplay, ReplayAsFastAsPossibleEqualsTheLiveRunBitForBit) {
  TempDir dir;
  std::string file = dir.file("live.shrec");
  sh_recording_status st{};
  Capture live = run_captured({kSim}, SH_FILTER_MODE_PAPER, file, nullptr, &st);
  ASSERT_EQ(live.channels.size(), 4u);  // 3 IMUs + wrist marker
  ASSERT_EQ(total_samples(live), 801u * 4u);
  EXPECT_EQ(st.state, SH_RECORDING_IDLE);
  EXPECT_EQ(st.samples, 801u * 4u);
  EXPECT_EQ(st.dropped_samples, 0u);
  std::printf("recorded %llu samples in %llu records, %llu bytes, %llu dropped\n",
              static_cast<unsigned long long>(st.samples),
              static_cast<unsigned long long>(st.records),
              static_cast<unsigned long long>(st.bytes_written),
              static_cast<unsigned long long>(st.dropped_samples));

  Capture replay = run_captured({"replay:" + file + "?speed=max"}, SH_FILTER_MODE_PAPER);
  EXPECT_EQ(diff_captures(live, replay), "");
  Capture again = run_captured({"replay:" + file + "?speed=max"}, SH_FILTER_MODE_PAPER);
  EXPECT_EQ(diff_captures(replay, again), "");
  // The comparison is a real one: the filter has moved and initialised, and another seed
  // differs.
  const auto& palm = live.channels.begin()->second;
  EXPECT_TRUE(palm.back().flags & SH_CHANNEL_VALID);
  EXPECT_NE(std::memcmp(palm.front().q, palm.back().q, sizeof(palm.back().q)), 0);
  Capture other =
      run_captured({"sim:?realtime=0&duration_s=8&motion=demo&seed=4"}, SH_FILTER_MODE_PAPER);
  EXPECT_NE(diff_captures(live, other), "");
}

TEST(RecordReplay, PacedReplayGivesTheSameOutputsAndFinishes) {
  TempDir dir;
  std::string file = dir.file("short.shrec");
  Capture live =
      run_captured({"sim:?realtime=0&duration_s=0.6&motion=flex"}, SH_FILTER_MODE_PAPER, file);
  // speed=4: 0.6 s of recording in about 0.15 s, the same data and time stamps.
  Capture paced = run_captured({"replay:" + file + "?speed=4"}, SH_FILTER_MODE_PAPER);
  EXPECT_EQ(diff_captures(live, paced), "");

  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  sh_tracker* t = nullptr;
  ASSERT_EQ(sh_tracker_create(&desc, &t), SH_OK);
  sh_source_id src;
  ASSERT_EQ(sh_tracker_add_source(t, ("replay:" + file + "?speed=max").c_str(), &src), SH_OK);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  bool finished = false;
  for (int i = 0; i < 2000 && !finished; ++i) {
    sh_event e;
    while (sh_tracker_poll_event(t, &e) == SH_OK)
      finished = finished || e.type == SH_EVENT_SOURCE_FINISHED;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(finished);
  sh_source_status st;
  st.struct_size = sizeof(st);
  ASSERT_EQ(sh_tracker_get_source_status(t, src, &st), SH_OK);
  EXPECT_EQ(st.state, SH_SOURCE_FINISHED);
  EXPECT_EQ(st.packets, 61u * 4u);
  EXPECT_EQ(st.errors, 0u);
  // Pose time stamps are the recorded times (the simulator's, from 1 s).
  sh_hand_pose hp;
  ASSERT_EQ(sh_tracker_get_hand_pose(t, SH_HAND_RIGHT, &hp), SH_OK);
  EXPECT_EQ(hp.timestamp_ns, 1'600'000'000);
  EXPECT_FALSE(hp.segments[SH_SEGMENT_PALM].flags & SH_POSE_STALE);
  sh_tracker_destroy(t);
}

TEST(RecordReplay, RefilteringWithAnotherModeEqualsALiveRunInThatMode) {
  TempDir dir;
  std::string file = dir.file("paper.shrec");
  Capture paper = run_captured({kSim}, SH_FILTER_MODE_PAPER, file);
  Capture live_off = run_captured({kSim}, SH_FILTER_MODE_OFF);
  Capture replay_off =
      run_captured({"replay:" + file + "?speed=max&mode=off"}, SH_FILTER_MODE_PAPER);
  EXPECT_EQ(diff_captures(live_off, replay_off), "");
  EXPECT_NE(diff_captures(paper, replay_off), "");

  // filter=tracker: the tracker's parameters (sh_tracker_set_filter_params) instead.
  sh_filter_params p;
  sh_filter_params_init(&p);
  p.mode = SH_FILTER_MODE_IMPROVED;
  p.improved_tilt_tau_s = 0.3f;
  p.improved_still_gain_boost = 2.5f;
  std::string file_imp = dir.file("improved.shrec");
  Capture live_imp = run_captured({kSim}, SH_FILTER_MODE_PAPER, file_imp, &p);
  Capture replay_imp =
      run_captured({"replay:" + file + "?speed=max&filter=tracker"}, SH_FILTER_MODE_PAPER, "", &p);
  EXPECT_EQ(diff_captures(live_imp, replay_imp), "");
  EXPECT_NE(diff_captures(paper, replay_imp), "");
  // The recording carries every parameter exactly: its own replay (filter=recorded, the
  // default) reproduces the non-default IMPROVED run.
  Capture replay_rec = run_captured({"replay:" + file_imp + "?speed=max"}, SH_FILTER_MODE_PAPER);
  EXPECT_EQ(diff_captures(live_imp, replay_rec), "");
}

TEST(RecordReplay, BindingsAndCalibrationAreRecordedAndApplied) {
  TempDir dir;
  std::string file = dir.file("calib.shrec");
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  sh_tracker* t = nullptr;
  ASSERT_EQ(sh_tracker_create(&desc, &t), SH_OK);
  ASSERT_EQ(sh_tracker_add_source(t, "sim:?realtime=0&duration_s=0.5&hand=left", nullptr), SH_OK);
  sh_quat m{0.0f, 0.0f, 0.38268343f, 0.92387953f};  // 45 deg about z
  ASSERT_EQ(sh_tracker_set_mounting(t, 2, &m), SH_OK);
  ASSERT_EQ(sh_tracker_set_heading_alignment(t, 0.25f), SH_OK);
  ASSERT_EQ(
      sh_tracker_start_recording(t, file.c_str(), "{\"subject\":\"S7\",\"notes\":\"mount test\"}"),
      SH_OK);
  sh_quat m2{0.0f, 0.0f, 0.0f, 1.0f};
  ASSERT_EQ(sh_tracker_set_mounting(t, 3, &m2), SH_OK);  // a change during the recording
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_EQ(sh_tracker_stop(t), SH_OK);
  ASSERT_EQ(sh_tracker_stop_recording(t), SH_OK);
  sh_tracker_destroy(t);

  record::ReadAll all = record::read_all(file);
  ASSERT_FALSE(all.records.empty());
  EXPECT_EQ(all.records.front().type, record::kSession);
  EXPECT_NE(all.records.front().text().find("\"subject\":\"S7\""), std::string::npos);
  EXPECT_NE(all.records.front().text().find("\"mode\":\"improved\""), std::string::npos);
  EXPECT_EQ(all.records.back().type, record::kEnd);

  ASSERT_EQ(sh_tracker_create(&desc, &t), SH_OK);
  ASSERT_EQ(sh_tracker_add_source(t, ("replay:" + file + "?speed=max").c_str(), nullptr), SH_OK);
  uint32_t n = 0;
  sh_channel_info ch[8];
  for (auto& c : ch) c.struct_size = sizeof(c);
  ASSERT_EQ(sh_tracker_enumerate_channels(t, 8, &n, ch), SH_OK);
  ASSERT_EQ(n, 4u);
  EXPECT_EQ(ch[0].hand, SH_HAND_LEFT);
  EXPECT_EQ(ch[0].segment, SH_SEGMENT_PALM);
  EXPECT_STREQ(ch[1].serial, "SIM1-1");
  EXPECT_EQ(ch[3].kind, SH_CHANNEL_POSITION);
  EXPECT_EQ(ch[3].segment, SH_SEGMENT_WRIST);
  sh_quat got;
  ASSERT_EQ(sh_tracker_get_mounting(t, ch[1].id, &got), SH_OK);
  EXPECT_FLOAT_EQ(got.z, m.z);
  EXPECT_FLOAT_EQ(got.w, m.w);
  float yaw = 0;
  ASSERT_EQ(sh_tracker_get_heading_alignment(t, &yaw), SH_OK);
  EXPECT_FLOAT_EQ(yaw, 0.25f);
  sh_tracker_destroy(t);

  // calibration=none leaves the replaying tracker's own calibration alone.
  ASSERT_EQ(sh_tracker_create(&desc, &t), SH_OK);
  ASSERT_EQ(sh_tracker_add_source(t, ("replay:" + file + "?calibration=none").c_str(), nullptr),
            SH_OK);
  ASSERT_EQ(sh_tracker_get_heading_alignment(t, &yaw), SH_OK);
  EXPECT_EQ(yaw, 0.0f);
  sh_tracker_destroy(t);
}

TEST(RecordReplay, RecordingIntoAMissingDirectoryFailsWithIoAndAMessage) {
  TempDir dir;
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  sh_tracker* t = nullptr;
  ASSERT_EQ(sh_tracker_create(&desc, &t), SH_OK);
  std::string path = dir.file("no/such/dir/x.shrec");
  EXPECT_EQ(sh_tracker_start_recording(t, path.c_str(), nullptr), SH_ERROR_IO);
  std::string msg = sh_get_last_error_message();
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("No such file or directory"), std::string::npos) << msg;
  EXPECT_EQ(sh_tracker_start_recording(t, nullptr, nullptr), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(sh_tracker_start_recording(t, dir.file("a.shrec").c_str(), "[1,2]"),
            SH_ERROR_INVALID_ARGUMENT);
  ASSERT_EQ(sh_tracker_start_recording(t, dir.file("a.shrec").c_str(), nullptr), SH_OK);
  EXPECT_EQ(sh_tracker_start_recording(t, dir.file("b.shrec").c_str(), nullptr),
            SH_ERROR_INVALID_STATE);
  EXPECT_EQ(sh_tracker_stop_recording(t), SH_OK);
  EXPECT_EQ(sh_tracker_stop_recording(t), SH_OK);  // nothing to stop: fine
  sh_filter_params p;
  sh_filter_params_init(&p);
  p.alpha_still = 2.0f;
  EXPECT_EQ(sh_tracker_set_filter_params(t, &p), SH_ERROR_INVALID_ARGUMENT);
  sh_tracker_destroy(t);
}

// A write failure in the middle of a recording (here: a file-size limit, as a full disk
// would) stops the recording with SH_ERROR_IO, an event and a message; the tracker keeps
// running and the file holds every record written before the fault. In a child process,
// because the limit applies to the whole process.
TEST(RecordReplay, WriteFailureStopsTheRecordingAndKeepsWhatWasWritten) {
  TempDir dir;
  std::string file = dir.file("full.shrec");
  constexpr rlim_t kLimit = 48 * 1024;
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit lim{kLimit, kLimit};
    setrlimit(RLIMIT_FSIZE, &lim);
    sh_tracker_desc desc;
    sh_tracker_desc_init(&desc);
    sh_tracker* t = nullptr;
    if (sh_tracker_create(&desc, &t) != SH_OK) _exit(10);
    if (sh_tracker_add_source(t, "sim:?realtime=0&duration_s=20", nullptr) != SH_OK) _exit(11);
    if (sh_tracker_start_recording(t, file.c_str(), nullptr) != SH_OK) _exit(12);
    if (sh_tracker_start(t) != SH_OK) _exit(13);
    sh_recording_status st{};
    bool event = false;
    for (int i = 0; i < 2000; ++i) {
      sh_event e;
      while (sh_tracker_poll_event(t, &e) == SH_OK) {
        if (e.type == SH_EVENT_RECORDING_ERROR && e.result == SH_ERROR_IO) event = true;
      }
      st.struct_size = sizeof(st);
      sh_tracker_get_recording_status(t, &st);
      if (event && st.state == SH_RECORDING_FAILED) break;
      usleep(5000);
    }
    if (st.state != SH_RECORDING_FAILED) _exit(20);
    if (!event) _exit(21);
    if (st.error != SH_ERROR_IO || std::strstr(st.last_error, "File too large") == nullptr)
      _exit(22);
    if (!sh_tracker_is_running(t)) _exit(23);
    if (sh_tracker_stop_recording(t) != SH_OK) _exit(24);
    sh_tracker_destroy(t);
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << "child check failed (see the _exit codes in the test)";
  record::ReadAll all = record::read_all(file);
  EXPECT_TRUE(all.issues.empty()) << record::Reader::describe(all.issues[0]);
  EXPECT_GT(all.records.size(), 100u);
  size_t size = steadyhand::testing::read_bytes(file).size();
  EXPECT_LE(size, kLimit);
  steadyhand::testing::log_fault(
      "recording", "file-size limit reached mid-recording (RLIMIT_FSIZE)", 1,
      all.issues.empty() ? 1 : 0,
      "SH_RECORDING_FAILED with 'File too large', event, tracker running",
      std::to_string(all.records.size()) + " intact records kept in " + std::to_string(size) +
          " bytes",
      -1);
  std::printf("file-size limit %llu bytes: %zu intact records kept in %zu bytes\n",
              static_cast<unsigned long long>(kLimit), all.records.size(), size);
}

// Pull-based replay (speed=step): the consumer drives the recording sample by sample through
// the public API, and sees every recorded sample's pose, in order, the same on every run.
namespace {
struct Stepped {
  std::vector<std::array<float, 4>> palm;  ///< the palm orientation after each palm sample
  std::vector<int64_t> palm_ns;            ///< and its time stamp
  std::vector<std::array<float, 3>> palm_gyro, palm_bias;  ///< its raw rate, the filter's bias
  uint64_t samples = 0;                                    ///< samples pushed by all steps
  bool finished_event = false;
  sh_source_state state = SH_SOURCE_STOPPED;
};

Stepped step_through(const std::string& file) {
  Stepped out;
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  desc.filter_mode = SH_FILTER_MODE_PAPER;
  sh_tracker* t = nullptr;
  EXPECT_EQ(sh_tracker_create(&desc, &t), SH_OK);
  sh_source_id src = SH_INVALID_ID;
  EXPECT_EQ(sh_tracker_add_source(t, ("replay:" + file + "?speed=step").c_str(), &src), SH_OK)
      << sh_get_last_error_message();
  EXPECT_EQ(sh_tracker_start(t), SH_OK);
  sh_channel_state cs{};
  cs.struct_size = sizeof(cs);
  // Nothing moves until stepped.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  {
    sh_source_status ss;
    ss.struct_size = sizeof(ss);
    EXPECT_EQ(sh_tracker_get_source_status(t, src, &ss), SH_OK);
    EXPECT_EQ(ss.packets, 0u);
  }
  uint64_t palm_samples = 0;
  for (;;) {
    uint32_t n = 99;
    EXPECT_EQ(sh_tracker_step_source(t, src, 1, &n), SH_OK) << sh_get_last_error_message();
    if (n == 0) break;
    out.samples += n;
    // The palm's channel is the first IMU (channel of the palm binding).
    std::vector<sh_channel_info> ch(8);
    for (auto& c : ch) c.struct_size = sizeof(c);
    uint32_t count = 0;
    sh_tracker_enumerate_channels(t, 8, &count, ch.data());
    for (uint32_t i = 0; i < count; ++i) {
      if (ch[i].segment != SH_SEGMENT_PALM) continue;
      EXPECT_EQ(sh_tracker_get_channel_state(t, ch[i].id, &cs), SH_OK);
      if (cs.samples != palm_samples) {  // this step was a palm sample: one more, exactly
        EXPECT_EQ(cs.samples, palm_samples + 1);
        palm_samples = cs.samples;
        out.palm.push_back(
            {cs.orientation.x, cs.orientation.y, cs.orientation.z, cs.orientation.w});
        out.palm_ns.push_back(cs.timestamp_ns);
        out.palm_gyro.push_back({cs.gyro_rad_s.x, cs.gyro_rad_s.y, cs.gyro_rad_s.z});
        out.palm_bias.push_back({cs.gyro_bias_rad_s.x, cs.gyro_bias_rad_s.y, cs.gyro_bias_rad_s.z});
      }
    }
  }
  uint32_t n = 99;
  EXPECT_EQ(sh_tracker_step_source(t, src, 10, &n), SH_OK);
  EXPECT_EQ(n, 0u);  // finished: stepping further pushes nothing
  sh_event e;
  while (sh_tracker_poll_event(t, &e) == SH_OK) {
    out.finished_event = out.finished_event || e.type == SH_EVENT_SOURCE_FINISHED;
  }
  sh_source_status ss;
  ss.struct_size = sizeof(ss);
  EXPECT_EQ(sh_tracker_get_source_status(t, src, &ss), SH_OK);
  out.state = ss.state;
  EXPECT_EQ(ss.packets, out.samples);
  sh_tracker_destroy(t);
  return out;
}
}  // namespace

TEST(RecordReplay, SteppedReplayShowsEveryRecordedSampleInOrderOnEveryRun) {
  TempDir dir;
  std::string file = dir.file("stepped.shrec");
  sh_recording_status st{};
  Capture live = run_captured({"sim:?realtime=0&duration_s=2&motion=demo&seed=5"},
                              SH_FILTER_MODE_PAPER, file, nullptr, &st);
  ASSERT_EQ(st.samples, 201u * 4u);
  Stepped a = step_through(file);
  EXPECT_EQ(a.samples, st.samples);  // nothing skipped
  EXPECT_TRUE(a.finished_event);
  EXPECT_EQ(a.state, SH_SOURCE_FINISHED);
  // Every palm sample, as the live run published it: its time, raw rate and the filter's
  // bias estimate after it (bit for bit).
  const std::vector<ChannelSnapshot>* palm = nullptr;
  for (const auto& [name, v] : live.channels) {
    if (name.find("imu0") != std::string::npos || name == "palm") palm = &v;
  }
  ASSERT_NE(palm, nullptr);
  ASSERT_EQ(a.palm.size(), palm->size());
  for (size_t i = 0; i < a.palm.size(); ++i) {
    const ChannelSnapshot& s = (*palm)[i];
    ASSERT_EQ(a.palm_ns[i], s.timestamp_ns) << "palm sample " << i;
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(a.palm_gyro[i][static_cast<size_t>(k)], s.gyro[k]) << "palm sample " << i;
      ASSERT_EQ(a.palm_bias[i][static_cast<size_t>(k)], s.bias[k]) << "palm sample " << i;
    }
  }
  // The same on a second run.
  Stepped b = step_through(file);
  EXPECT_EQ(b.samples, a.samples);
  EXPECT_EQ(b.palm, a.palm);
  EXPECT_EQ(b.palm_ns, a.palm_ns);
  EXPECT_EQ(b.palm_bias, a.palm_bias);
  // The filter moved: the orientations along the run are not all one.
  EXPECT_NE(a.palm.front(), a.palm.back());
}

TEST(RecordReplay, SteppingIsRefusedWhereItDoesNotApply) {
  TempDir dir;
  std::string file = dir.file("short.shrec");
  run_captured({"sim:?realtime=0&duration_s=0.3&motion=flex"}, SH_FILTER_MODE_PAPER, file);
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  sh_tracker* t = nullptr;
  ASSERT_EQ(sh_tracker_create(&desc, &t), SH_OK);
  sh_source_id stepped = SH_INVALID_ID, paced = SH_INVALID_ID;
  ASSERT_EQ(sh_tracker_add_source(t, ("replay:" + file + "?speed=step").c_str(), &stepped), SH_OK);
  ASSERT_EQ(sh_tracker_add_source(t, ("replay:" + file + "?speed=max").c_str(), &paced), SH_OK);
  uint32_t n = 7;
  EXPECT_EQ(sh_tracker_step_source(t, stepped, 1, &n), SH_ERROR_INVALID_STATE);  // stopped
  EXPECT_EQ(n, 0u);
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  EXPECT_EQ(sh_tracker_step_source(t, paced, 1, &n), SH_ERROR_UNSUPPORTED);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("speed=step"), std::string::npos);
  EXPECT_EQ(sh_tracker_step_source(t, 12345, 1, &n), SH_ERROR_NOT_FOUND);
  EXPECT_EQ(sh_tracker_step_source(nullptr, stepped, 1, &n), SH_ERROR_INVALID_HANDLE);
  EXPECT_EQ(sh_tracker_step_source(t, stepped, 5, nullptr), SH_OK);  // count not wanted
  EXPECT_EQ(sh_tracker_step_source(t, stepped, 1000000, &n), SH_OK);
  EXPECT_EQ(n, 31u * 4u - 5u);  // the rest of the recording
  sh_tracker_destroy(t);
}
