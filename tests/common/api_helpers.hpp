// Helpers for tests of the public C API.
#pragma once

#ifdef _WIN32
#  include <windows.h>
// (after windows.h, which defines its types)
#  include <tlhelp32.h>
#else
#  include <dirent.h>
#endif
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "steadyhand/steadyhand.h"

namespace steadyhand::testing {

/// steadyhand's threads in this process: tasks named "sh-..." (the library names every
/// thread it starts). Sanitizer runtimes add threads of their own; those are not counted.
inline int thread_count() {
  int n = 0;
#ifdef _WIN32
  // The threads of this process whose description (SetThreadDescription) starts with "sh-".
  using GetDescriptionFn = HRESULT(WINAPI*)(HANDLE, PWSTR*);
  FARPROC p = GetProcAddress(GetModuleHandleW(L"kernel32.dll"), "GetThreadDescription");
  GetDescriptionFn get = nullptr;
  std::memcpy(&get, &p, sizeof get);
  HANDLE snap = CreateToolhelp32Snapshot(TH32CS_SNAPTHREAD, 0);
  if (!get || snap == INVALID_HANDLE_VALUE) return 0;
  THREADENTRY32 te{};
  te.dwSize = sizeof te;
  for (BOOL ok = Thread32First(snap, &te); ok; ok = Thread32Next(snap, &te)) {
    if (te.th32OwnerProcessID != GetCurrentProcessId()) continue;
    HANDLE h = OpenThread(THREAD_QUERY_LIMITED_INFORMATION, FALSE, te.th32ThreadID);
    if (!h) continue;
    PWSTR desc = nullptr;
    if (SUCCEEDED(get(h, &desc)) && desc) {
      if (desc[0] == L's' && desc[1] == L'h' && desc[2] == L'-') ++n;
      LocalFree(desc);
    }
    CloseHandle(h);
  }
  CloseHandle(snap);
#else
  if (DIR* d = opendir("/proc/self/task")) {
    while (dirent* e = readdir(d)) {
      if (e->d_name[0] == '.') continue;
      std::string path = std::string("/proc/self/task/") + e->d_name + "/comm";
      if (FILE* f = std::fopen(path.c_str(), "r")) {
        char comm[32] = {};
        if (std::fgets(comm, sizeof(comm), f) && std::strncmp(comm, "sh-", 3) == 0) ++n;
        std::fclose(f);
      }
    }
    closedir(d);
  }
#endif
  return n;
}

/// A tracker made with the default descriptor (and an optional convention / mode; the
/// library's default mode unless one is named).
inline sh_tracker* make_tracker(sh_convention c = SH_CONVENTION_RIGHT_HANDED_Y_UP,
                                sh_filter_mode mode = SH_FILTER_MODE_MAX_ENUM) {
  sh_tracker_desc d;
  EXPECT_EQ(sh_tracker_desc_init(&d), SH_OK);
  d.convention = c;
  if (mode != SH_FILTER_MODE_MAX_ENUM) d.filter_mode = mode;
  sh_tracker* t = nullptr;
  EXPECT_EQ(sh_tracker_create(&d, &t), SH_OK) << sh_get_last_error_message();
  return t;
}

inline sh_source_status status_of(sh_tracker* t, sh_source_id id) {
  sh_source_status s{};
  s.struct_size = sizeof(s);
  EXPECT_EQ(sh_tracker_get_source_status(t, id, &s), SH_OK) << sh_get_last_error_message();
  return s;
}

/// Every channel of the tracker, in id order.
inline std::vector<sh_channel_info> channels_of(const sh_tracker* t) {
  std::vector<sh_channel_info> ch(SH_MAX_CHANNELS);
  for (auto& c : ch) c.struct_size = sizeof(c);
  uint32_t n = 0;
  EXPECT_EQ(sh_tracker_enumerate_channels(t, SH_MAX_CHANNELS, &n, ch.data()), SH_OK);
  ch.resize(n);
  return ch;
}

inline sh_channel_state channel_state_of(const sh_tracker* t, sh_channel_id id) {
  sh_channel_state s{};
  s.struct_size = sizeof(s);
  EXPECT_EQ(sh_tracker_get_channel_state(t, id, &s), SH_OK) << sh_get_last_error_message();
  return s;
}

inline sh_pose segment_pose_of(const sh_tracker* t, sh_hand hand, sh_segment segment) {
  sh_pose p{};
  EXPECT_EQ(sh_tracker_get_segment_pose(t, hand, segment, &p), SH_OK)
      << sh_get_last_error_message();
  return p;
}

/// Waits (at most timeout) until the source reaches `state`.
inline bool wait_for_state(sh_tracker* t, sh_source_id id, sh_source_state state,
                           std::chrono::milliseconds timeout = std::chrono::seconds(60)) {
  auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (status_of(t, id).state == state) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

/// Waits until a predicate on the tracker holds.
template <typename F>
bool wait_until(F&& pred, std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
  auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

/// Angle of the rotation between two orientations (accurate for small angles too).
inline double quat_angle_deg(const sh_quat& a, const sh_quat& b) {
  // r = a^-1 b, computed in double.
  double aw = a.w, ax = -double(a.x), ay = -double(a.y), az = -double(a.z);
  double rw = aw * b.w - ax * b.x - ay * b.y - az * b.z;
  double rx = aw * b.x + ax * b.w + ay * b.z - az * b.y;
  double ry = aw * b.y - ax * b.z + ay * b.w + az * b.x;
  double rz = aw * b.z + ax * b.y - ay * b.x + az * b.w;
  double v = std::sqrt(rx * rx + ry * ry + rz * rz);
  return 2.0 * std::atan2(v, std::abs(rw)) * 180.0 / M_PI;
}

}  // namespace steadyhand::testing
