// Shared helpers for the Yost end-to-end tests: an in-process emulator on pseudo-terminals,
// a tracker with one yost: source per sensor, and the truth to compare against.
#pragma once

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "steadyhand/steadyhand.h"
#include "yost_emulator.hpp"

namespace yost_test {

using steadyhand::yost_emu::Emulator;

inline const char* const kSegName[] = {"palm", "index_proximal", "index_intermediate"};
inline const sh_segment kSeg[] = {SH_SEGMENT_PALM, SH_SEGMENT_INDEX_PROXIMAL,
                                  SH_SEGMENT_INDEX_INTERMEDIATE};

inline double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Polls pred every 10 ms for up to timeout_s; returns the time it took, or -1.
inline double wait_until(const std::function<bool()>& pred, double timeout_s) {
  double t0 = now_s();
  while (now_s() - t0 < timeout_s) {
    if (pred()) return now_s() - t0;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred() ? now_s() - t0 : -1;
}

/// Process CPU time (user + system), seconds.
inline double process_cpu_s() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

/// Angle between two orientations, degrees.
inline double angle_deg(const sh_quat& a, const Eigen::Quaterniond& b) {
  double dot = std::fabs(a.x * b.x() + a.y * b.y() + a.z * b.z() + a.w * b.w());
  double n = std::sqrt(static_cast<double>(a.x * a.x + a.y * a.y + a.z * a.z + a.w * a.w));
  dot /= n;
  if (dot > 1) dot = 1;
  return 2.0 * std::acos(dot) * 180.0 / M_PI;
}

enum class Via { Termios, SerialPort };

struct Rig {
  std::string dir;
  std::unique_ptr<Emulator> emu;
  sh_tracker* tracker = nullptr;
  std::vector<sh_source_id> sources;

  explicit Rig(steadyhand::yost_emu::Config cfg) {
    char tmpl[] = "/tmp/steadyhand_yost_XXXXXX";
    const char* d = mkdtemp(tmpl);
    if (!d) std::abort();
    dir = d;
    cfg.link_dir = dir;
    emu = std::make_unique<Emulator>(cfg);
    emu->start();
  }
  ~Rig() {
    sh_tracker_destroy(tracker);
    emu->stop();
    ::rmdir(dir.c_str());
  }

  /// The port name handed to the driver. Through libserialport the test-only name trick of
  /// PLATFORM.md §2 is needed: "/dev/../../.." + DIR + "/imuN" (libserialport looks the name
  /// up under /sys/class/tty, where a pty has no entry).
  std::string port(int i, Via via) const {
    std::string p = dir + "/imu" + std::to_string(i);
    return via == Via::SerialPort ? "/dev/../../.." + p : p;
  }

  std::string uri(int i, Via via, const std::string& extra = "") const {
    std::string u = "yost:" + port(i, via) +
                    "?hand=right&segment=" + kSegName[Emulator::imu_of(i)] + "&rate_hz=200";
    u += via == Via::SerialPort ? "&transport=serialport" : "&transport=auto";
    return u + extra;
  }

  void make_tracker(sh_filter_mode mode = SH_FILTER_MODE_IMPROVED,
                    sh_convention conv = SH_CONVENTION_ENU) {
    sh_tracker_desc desc;
    sh_tracker_desc_init(&desc);
    desc.convention = conv;
    desc.filter_mode = mode;
    ASSERT_EQ(sh_tracker_create(&desc, &tracker), SH_OK) << sh_get_last_error_message();
  }

  void add_all(Via via, const std::string& extra = "") {
    for (int i = 0; i < emu->sensor_count(); ++i) {
      sh_source_id id = SH_INVALID_ID;
      std::string u = uri(i, via, extra);
      ASSERT_EQ(sh_tracker_add_source(tracker, u.c_str(), &id), SH_OK)
          << u << ": " << sh_get_last_error_message();
      sources.push_back(id);
    }
  }

  sh_source_status status(int i) const {
    sh_source_status s{};
    s.struct_size = sizeof s;
    sh_tracker_get_source_status(tracker, sources.at(static_cast<size_t>(i)), &s);
    return s;
  }

  sh_channel_id channel(int i) const {
    sh_channel_info infos[SH_MAX_CHANNELS];
    for (auto& c : infos) c.struct_size = sizeof c;
    uint32_t n = 0;
    sh_tracker_enumerate_channels(tracker, SH_MAX_CHANNELS, &n, infos);
    for (uint32_t k = 0; k < n; ++k) {
      if (infos[k].source == sources.at(static_cast<size_t>(i))) return infos[k].id;
    }
    return SH_INVALID_ID;
  }

  sh_channel_info channel_info(int i) const {
    sh_channel_info infos[SH_MAX_CHANNELS];
    for (auto& c : infos) c.struct_size = sizeof c;
    uint32_t n = 0;
    sh_tracker_enumerate_channels(tracker, SH_MAX_CHANNELS, &n, infos);
    for (uint32_t k = 0; k < n; ++k) {
      if (infos[k].source == sources.at(static_cast<size_t>(i))) return infos[k];
    }
    return sh_channel_info{};
  }

  sh_channel_state channel_state(int i) const {
    sh_channel_state st{};
    st.struct_size = sizeof st;
    sh_tracker_get_channel_state(tracker, channel(i), &st);
    return st;
  }

  bool all_in_state(sh_source_state want) const {
    for (size_t i = 0; i < sources.size(); ++i) {
      if (status(static_cast<int>(i)).state != want) return false;
    }
    return true;
  }

  std::vector<sh_event> drain_events() const {
    std::vector<sh_event> out;
    sh_event e{};
    while (sh_tracker_poll_event(tracker, &e) == SH_OK) out.push_back(e);
    return out;
  }
};

}  // namespace yost_test
