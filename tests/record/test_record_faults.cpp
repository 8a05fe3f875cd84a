// Recording faults on real file systems: a disk that fills up mid-recording, a read-only
// target, a disk with no room even for the file's first bytes. CI runs as root, who ignores
// permission bits, so each case runs in a child process with a private mount namespace
// (unshare(CLONE_NEWNS)) where a tiny or read-only tmpfs is mounted; the mount goes away with
// the child. The child drives the public API and copies the faulted file out; the parent then
// checks that every sample recorded before the fault is in the file — the file's samples are
// exactly the first samples of the same deterministic session recorded without a fault.
#include <fcntl.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/robustness_log.hpp"
#include "record/format.hpp"
#include "record/reader.hpp"
#include "record/record_helpers.hpp"

using namespace steadyhand;
using steadyhand::testing::log_fault;
using steadyhand::testing::read_bytes;
using steadyhand::testing::TempDir;

namespace {

// Deterministic (simulated time, fixed seed): two runs record the same samples.
const char* kSession = "sim:?realtime=0&duration_s=4&motion=demo&seed=11";
constexpr int kSkipExit = 77;

/// What a child reports through its pipe: "fail <text>" lines and "<key> <value>" figures.
struct ChildReport {
  int exit_code = -1;
  std::vector<std::string> failures;
  std::map<std::string, std::string> figures;
  std::string skip_reason;
};

/// Writes lines to the parent; usable after fork (no locks, one write per line).
struct ChildPipe {
  int fd;
  void line(const std::string& s) const {
    std::string l = s + "\n";
    ssize_t n = ::write(fd, l.data(), l.size());
    (void)n;
  }
  void fail(const std::string& s) const { line("fail " + s); }
  void figure(const std::string& key, const std::string& value) const { line(key + " " + value); }
  bool check(bool ok, const std::string& what) const {
    if (!ok) fail(what);
    return ok;
  }
};

/// Runs `body` in a child process whose mount namespace is private, with a tmpfs mounted at
/// `mount_point` (mount flags and options as given). Returns what the child reported.
ChildReport in_private_mount(const std::string& mount_point, unsigned long flags,
                             const std::string& options,
                             const std::function<void(const ChildPipe&)>& body) {
  ChildReport rep;
  int p[2];
  if (::pipe(p) != 0) {
    rep.failures.push_back("pipe failed");
    return rep;
  }
  pid_t pid = ::fork();
  if (pid < 0) {
    rep.failures.push_back("fork failed");
    return rep;
  }
  if (pid == 0) {
    ::close(p[0]);
    ChildPipe out{p[1]};
    if (::unshare(CLONE_NEWNS) != 0) {
      out.line(std::string("skip unshare(CLONE_NEWNS) failed: ") + std::strerror(errno));
      _exit(kSkipExit);
    }
    // Nothing mounted here propagates back to the machine's namespace.
    if (::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) {
      out.line(std::string("skip making / private failed: ") + std::strerror(errno));
      _exit(kSkipExit);
    }
    if (::mount("steadyhand-test", mount_point.c_str(), "tmpfs", flags, options.c_str()) != 0) {
      out.line(std::string("skip mounting a tmpfs failed: ") + std::strerror(errno));
      _exit(kSkipExit);
    }
    body(out);
    ::umount2(mount_point.c_str(), MNT_DETACH);
    _exit(0);
  }
  ::close(p[1]);
  std::string text;
  char buf[4096];
  for (;;) {
    ssize_t n = ::read(p[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    text.append(buf, static_cast<size_t>(n));
  }
  ::close(p[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  rep.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::istringstream lines(text);
  std::string l;
  while (std::getline(lines, l)) {
    auto sp = l.find(' ');
    std::string key = l.substr(0, sp), value = sp == std::string::npos ? "" : l.substr(sp + 1);
    if (key == "fail")
      rep.failures.push_back(value);
    else if (key == "skip")
      rep.skip_reason = value;
    else
      rep.figures[key] = value;
  }
  return rep;
}

/// Fails the test for the child's failures; skips (outside CI) if no namespace could be made.
/// Returns true if the child ran its checks.
bool accept(const ChildReport& rep) {
  if (rep.exit_code == kSkipExit) {
    const char* ci = std::getenv("CI");
    if (ci && std::string(ci) == "true") {
      ADD_FAILURE() << "CI=true but no private mount namespace: " << rep.skip_reason;
      return false;
    }
    std::printf("SKIPPED: needs a private mount namespace (root or CAP_SYS_ADMIN): %s\n",
                rep.skip_reason.c_str());
    return false;
  }
  for (const auto& f : rep.failures) ADD_FAILURE() << "in the child: " << f;
  EXPECT_EQ(rep.exit_code, 0) << "the child process did not end normally";
  return rep.exit_code == 0;
}

sh_tracker* new_tracker() {
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  sh_tracker* t = nullptr;
  return sh_tracker_create(&desc, &t) == SH_OK ? t : nullptr;
}

sh_recording_status recording_status(sh_tracker* t) {
  sh_recording_status st{};
  st.struct_size = sizeof st;
  sh_tracker_get_recording_status(t, &st);
  return st;
}

bool all_finished(sh_tracker* t, sh_source_id id) {
  sh_source_status s{};
  s.struct_size = sizeof s;
  return sh_tracker_get_source_status(t, id, &s) == SH_OK && s.state == SH_SOURCE_FINISHED;
}

/// Records kSession to `path` until the session ends or the recording fails. Returns the
/// status; `recording_error_events` counts SH_EVENT_RECORDING_ERROR with SH_ERROR_IO.
sh_recording_status record_session(sh_tracker* t, const std::string& path,
                                   int* recording_error_events, sh_result* start_result) {
  sh_source_id id = SH_INVALID_ID;
  sh_tracker_add_source(t, kSession, &id);
  *start_result = sh_tracker_start_recording(t, path.c_str(), "{\"test\":\"record_fault\"}");
  sh_tracker_start(t);
  *recording_error_events = 0;
  sh_recording_status st{};
  for (int i = 0; i < 3000; ++i) {
    sh_event e;
    while (sh_tracker_poll_event(t, &e) == SH_OK) {
      if (e.type == SH_EVENT_RECORDING_ERROR && e.result == SH_ERROR_IO) ++*recording_error_events;
    }
    st = recording_status(t);
    if (st.state == SH_RECORDING_FAILED && *recording_error_events > 0) break;
    if (all_finished(t, id) && st.state != SH_RECORDING_ACTIVE) break;
    if (all_finished(t, id) && i > 40) break;  // finished and written for 200 ms
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return st;
}

/// The sample records (IMU and optical) of a file, in order, without the arrival time stamp
/// (bytes 4..11 of the payload), which is the only field that depends on the run.
std::vector<std::vector<uint8_t>> samples_of(const record::ReadAll& all) {
  std::vector<std::vector<uint8_t>> out;
  for (const auto& r : all.records) {
    if (r.type != record::kImu && r.type != record::kPosition) continue;
    std::vector<uint8_t> s = r.payload;
    if (s.size() >= 12) std::fill(s.begin() + 4, s.begin() + 12, 0);
    s.insert(s.begin(), static_cast<uint8_t>(r.type));
    out.push_back(std::move(s));
  }
  return out;
}

bool copy_file(const std::string& from, const std::string& to) {
  std::vector<uint8_t> b = read_bytes(from);
  steadyhand::testing::write_bytes(to, b);
  return read_bytes(to) == b;
}

/// The same session recorded without a fault, for comparison.
record::ReadAll reference_recording(const TempDir& dir) {
  sh_tracker* t = new_tracker();
  EXPECT_NE(t, nullptr);
  int events = 0;
  sh_result started = SH_OK;
  std::string path = dir.file("reference.shrec");
  sh_recording_status st = record_session(t, path, &events, &started);
  EXPECT_EQ(started, SH_OK);
  EXPECT_EQ(st.dropped_samples, 0u);
  sh_tracker_stop_recording(t);
  sh_tracker_destroy(t);
  return record::read_all(path);
}

}  // namespace

// The disk fills up in the middle of a recording (a 16 KiB tmpfs): the recording stops with
// SH_ERROR_IO, SH_RECORDING_FAILED, one SH_EVENT_RECORDING_ERROR and a message naming the file
// and "No space left on device"; the tracker keeps running, a new recording elsewhere works,
// and the file holds exactly the session's first samples, ending on a record boundary.
TEST(RecordFaults, DiskFullMidRecordingKeepsEverySampleBeforeTheFault) {
  TempDir dir;
  const std::string mnt = dir.file("small");
  ASSERT_EQ(::mkdir(mnt.c_str(), 0755), 0);
  const std::string copy = dir.file("full-copy.shrec");
  const std::string after = dir.file("after.shrec");
  ChildReport rep = in_private_mount(mnt, 0, "size=16k", [&](const ChildPipe& out) {
    const std::string path = mnt + "/session.shrec";
    sh_tracker* t = new_tracker();
    if (!out.check(t != nullptr, "tracker")) return;
    int events = 0;
    sh_result started = SH_ERROR_INTERNAL;
    sh_recording_status st = record_session(t, path, &events, &started);
    out.check(started == SH_OK, std::string("start_recording: ") + sh_result_string(started));
    out.check(st.state == SH_RECORDING_FAILED,
              "state " + std::to_string(st.state) + ", not FAILED");
    out.check(st.error == SH_ERROR_IO, std::string("error ") + sh_result_string(st.error));
    out.check(events == 1, std::to_string(events) + " recording-error events, not 1");
    std::string msg = st.last_error;
    out.check(msg.find("No space left on device") != std::string::npos, "message: " + msg);
    out.check(msg.find(path) != std::string::npos, "message does not name the file: " + msg);
    out.check(sh_tracker_is_running(t) == 1, "the tracker stopped with the recording");
    out.figure("records", std::to_string(st.records));
    out.figure("bytes", std::to_string(st.bytes_written));
    out.figure("samples_accepted", std::to_string(st.samples));
    out.figure("message", msg);
    out.check(sh_tracker_stop_recording(t) == SH_OK, "stop_recording after the fault");
    struct stat sb {};
    out.check(
        ::stat(path.c_str(), &sb) == 0 && static_cast<uint64_t>(sb.st_size) == st.bytes_written,
        "file size differs from bytes_written");
    out.check(copy_file(path, copy), "copying the file out");
    // The tracker still works: a new recording on a disk with room, of a new source.
    out.check(sh_tracker_start_recording(t, after.c_str(), nullptr) == SH_OK,
              std::string("recording again elsewhere: ") + sh_get_last_error_message());
    sh_source_id id2 = SH_INVALID_ID;
    out.check(sh_tracker_add_source(t, "sim:?realtime=0&duration_s=0.5&seed=2", &id2) == SH_OK,
              "new source");
    for (int i = 0; i < 1000 && !all_finished(t, id2); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    out.check(sh_tracker_stop_recording(t) == SH_OK, "stopping the second recording");
    sh_recording_status st2 = recording_status(t);
    out.check(st2.state == SH_RECORDING_IDLE && st2.samples > 0,
              "second recording: state " + std::to_string(st2.state) + ", samples " +
                  std::to_string(st2.samples));
    sh_tracker_destroy(t);
  });
  if (!accept(rep)) return;

  record::ReadAll full = record::read_all(copy);
  EXPECT_TRUE(full.issues.empty()) << record::Reader::describe(full.issues[0]);
  EXPECT_EQ(std::to_string(full.records.size()), rep.figures["records"]);
  const size_t size = read_bytes(copy).size();
  EXPECT_EQ(std::to_string(size), rep.figures["bytes"]);
  EXPECT_LE(size, 16u * 1024u);
  record::ReadAll ref = reference_recording(dir);
  auto got = samples_of(full), want = samples_of(ref);
  ASSERT_GT(got.size(), 20u) << "too few samples reached the file to check anything";
  ASSERT_LT(got.size(), want.size()) << "the disk did not fill up";
  // The file's samples are the session's first samples, in order, none missing, none changed.
  size_t matching = 0;
  while (matching < got.size() && got[matching] == want[matching]) ++matching;
  EXPECT_EQ(matching, got.size()) << "sample " << matching << " differs from the session's";
  const int64_t lost = static_cast<int64_t>(got.size() - matching);
  record::ReadAll after_all = record::read_all(after);
  EXPECT_TRUE(after_all.issues.empty());
  EXPECT_EQ(after_all.records.back().type, record::kEnd);
  std::printf(
      "disk full (16 KiB tmpfs): %zu records in %zu bytes kept, the first %zu of %zu samples, "
      "none lost; message: %s\n",
      full.records.size(), size, got.size(), want.size(), rep.figures["message"].c_str());
  log_fault(
      "recording", "disk full mid-recording (16 KiB tmpfs)", 1, matching == got.size() ? 1 : 0,
      "SH_RECORDING_FAILED, SH_ERROR_IO, one RECORDING_ERROR event, tracker running, new recording "
      "works",
      std::to_string(got.size()) + " samples / " + std::to_string(full.records.size()) +
          " records kept in " + std::to_string(size) + " bytes: '" + rep.figures["message"] + "'",
      lost);
}

// A read-only target: start_recording fails at once with SH_ERROR_IO and a message naming
// the file and the OS error; nothing changes state; recording elsewhere still works.
TEST(RecordFaults, ReadOnlyTargetIsRefusedAtStart) {
  TempDir dir;
  const std::string mnt = dir.file("ro");
  ASSERT_EQ(::mkdir(mnt.c_str(), 0755), 0);
  const std::string elsewhere = dir.file("ok.shrec");
  ChildReport rep = in_private_mount(mnt, MS_RDONLY, "size=64k", [&](const ChildPipe& out) {
    const std::string path = mnt + "/session.shrec";
    sh_tracker* t = new_tracker();
    if (!out.check(t != nullptr, "tracker")) return;
    sh_source_id id = SH_INVALID_ID;
    sh_tracker_add_source(t, "sim:?realtime=0&duration_s=0.5", &id);
    sh_result r = sh_tracker_start_recording(t, path.c_str(), nullptr);
    std::string msg = sh_get_last_error_message();
    out.check(r == SH_ERROR_IO, std::string("result ") + sh_result_string(r));
    out.check(msg.find("Read-only file system") != std::string::npos, "message: " + msg);
    out.check(msg.find(path) != std::string::npos, "message does not name the file: " + msg);
    out.figure("message", msg);
    sh_recording_status st = recording_status(t);
    out.check(st.state == SH_RECORDING_IDLE,
              "state " + std::to_string(st.state) + " after a refused start");
    out.check(sh_tracker_start_recording(t, elsewhere.c_str(), nullptr) == SH_OK,
              "recording elsewhere");
    out.check(sh_tracker_start(t) == SH_OK, "start");
    for (int i = 0; i < 1000 && !all_finished(t, id); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    out.check(sh_tracker_stop_recording(t) == SH_OK, "stop_recording");
    out.check(recording_status(t).samples > 0, "the recording elsewhere got no samples");
    sh_tracker_destroy(t);
  });
  if (!accept(rep)) return;
  record::ReadAll ok = record::read_all(elsewhere);
  EXPECT_TRUE(ok.issues.empty());
  ASSERT_FALSE(ok.records.empty());
  EXPECT_EQ(ok.records.back().type, record::kEnd);
  std::printf("read-only target refused: %s\n", rep.figures["message"].c_str());
  log_fault(
      "recording", "read-only target (read-only tmpfs)", 1, rep.failures.empty() ? 1 : 0,
      "start_recording -> SH_ERROR_IO naming the file, state stays IDLE, recording elsewhere works",
      "'" + rep.figures["message"] + "'", 0);
}

// A disk with no room at all (a tmpfs filled to the last byte): start_recording fails with
// SH_ERROR_IO ("No space left on device"), or, if the OS took the first bytes, the recording
// fails at its first write — either way the documented error, an event, and nothing hangs.
TEST(RecordFaults, NoRoomForTheFirstBytes) {
  TempDir dir;
  const std::string mnt = dir.file("fullfs");
  ASSERT_EQ(::mkdir(mnt.c_str(), 0755), 0);
  ChildReport rep = in_private_mount(mnt, 0, "size=16k", [&](const ChildPipe& out) {
    // Fill the file system.
    int fd = ::open((mnt + "/filler").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (!out.check(fd >= 0, "filler")) return;
    std::vector<uint8_t> chunk(512, 0x55);
    while (::write(fd, chunk.data(), chunk.size()) > 0) {}
    uint8_t one = 1;
    while (::write(fd, &one, 1) > 0) {}
    ::close(fd);
    const std::string path = mnt + "/session.shrec";
    sh_tracker* t = new_tracker();
    if (!out.check(t != nullptr, "tracker")) return;
    int events = 0;
    sh_result started = SH_OK;
    sh_recording_status st = record_session(t, path, &events, &started);
    std::string msg =
        started == SH_OK ? std::string(st.last_error) : std::string(sh_get_last_error_message());
    if (started == SH_OK) {
      out.check(st.state == SH_RECORDING_FAILED && st.error == SH_ERROR_IO && events == 1,
                "started, but did not fail with one event: state " + std::to_string(st.state));
      out.figure("when", "at the first write");
    } else {
      out.check(started == SH_ERROR_IO, std::string("start result ") + sh_result_string(started));
      out.figure("when", "at start");
    }
    out.check(msg.find("No space left on device") != std::string::npos, "message: " + msg);
    out.check(sh_tracker_is_running(t) == 1, "tracker not running");
    out.figure("message", msg);
    sh_tracker_destroy(t);
  });
  if (!accept(rep)) return;
  std::printf("no room: refused %s: %s\n", rep.figures["when"].c_str(),
              rep.figures["message"].c_str());
  log_fault("recording", "no room for the file (full tmpfs)", 1, rep.failures.empty() ? 1 : 0,
            "SH_ERROR_IO 'No space left on device' at start or at the first write, tracker running",
            "refused " + rep.figures["when"] + ": '" + rep.figures["message"] + "'", 0);
}
