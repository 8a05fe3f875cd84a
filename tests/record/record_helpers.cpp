#include "record/record_helpers.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <thread>

#include <dirent.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/watch_tap.hpp"

namespace steadyhand::testing {

TempDir::TempDir() {
  const char* base = std::getenv("TMPDIR");
  std::string tmpl = std::string(base && *base ? base : "/tmp") + "/shrec-test-XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (!mkdtemp(buf.data())) throw std::runtime_error("mkdtemp failed");
  path_ = buf.data();
}

TempDir::~TempDir() {
  // Two levels are enough for these tests (files, and export directories of files).
  std::vector<std::string> dirs{path_};
  for (size_t i = 0; i < dirs.size(); ++i) {
    DIR* d = opendir(dirs[i].c_str());
    if (!d) continue;
    while (dirent* e = readdir(d)) {
      std::string n = e->d_name;
      if (n == "." || n == "..") continue;
      std::string p = dirs[i] + "/" + n;
      if (e->d_type == DT_DIR)
        dirs.push_back(p);
      else
        ::unlink(p.c_str());
    }
    closedir(d);
  }
  for (size_t i = dirs.size(); i-- > 0;) ::rmdir(dirs[i].c_str());
}

Capture run_captured(const std::vector<std::string>& uris, sh_filter_mode mode,
                     const std::string& record_path, const sh_filter_params* params,
                     sh_recording_status* out_status) {
  Capture cap;
  sh_tracker_desc desc;
  sh_tracker_desc_init(&desc);
  desc.filter_mode = mode;
  sh_tracker* t = nullptr;
  EXPECT_EQ(sh_tracker_create(&desc, &t), SH_OK);
  if (!t) return cap;
  std::mutex mu;
  std::map<sh_channel_id, std::string> names;
  sh_channel_id palm = SH_INVALID_ID;
  std::vector<sh_source_id> sources;
  for (const auto& u : uris) {
    sh_source_id id;
    EXPECT_EQ(sh_tracker_add_source(t, u.c_str(), &id), SH_OK)
        << u << ": " << sh_get_last_error_message();
    sources.push_back(id);
  }
  uint32_t n = 0;
  sh_channel_info infos[SH_MAX_CHANNELS];
  for (auto& i : infos) i.struct_size = sizeof(i);
  EXPECT_EQ(sh_tracker_enumerate_channels(t, SH_MAX_CHANNELS, &n, infos), SH_OK);
  for (uint32_t i = 0; i < n; ++i) {
    names[infos[i].id] = infos[i].name;
    if (infos[i].hand == SH_HAND_RIGHT && infos[i].segment == SH_SEGMENT_PALM) palm = infos[i].id;
  }
  if (params) {
    EXPECT_EQ(sh_tracker_set_filter_params(t, params), SH_OK) << sh_get_last_error_message();
  }
  Tracker& impl = t->impl;
  WatchTap watch([&](sh_channel_id id, const ChannelSnapshot& s) {
    std::lock_guard<std::mutex> lock(mu);
    cap.channels[names.count(id) ? names[id] : "?"].push_back(s);
    if (id == palm) {
      sh_hand_pose hp;
      impl.hand_pose(SH_HAND_RIGHT, hp);
      cap.palm_poses.push_back(hp);
    }
  });
  impl.attach_tap(watch);
  if (!record_path.empty()) {
    EXPECT_EQ(sh_tracker_start_recording(t, record_path.c_str(), "{\"subject\":\"T1\"}"), SH_OK)
        << sh_get_last_error_message();
  }
  EXPECT_EQ(sh_tracker_start(t), SH_OK);
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (;;) {
    bool done = true;
    for (sh_source_id id : sources) {
      sh_source_status st;
      st.struct_size = sizeof(st);
      EXPECT_EQ(sh_tracker_get_source_status(t, id, &st), SH_OK);
      EXPECT_NE(st.state, SH_SOURCE_FAILED) << st.last_error;
      if (st.state != SH_SOURCE_FINISHED && st.state != SH_SOURCE_FAILED) done = false;
    }
    if (done) break;
    if (std::chrono::steady_clock::now() > deadline) {
      ADD_FAILURE() << "sources did not finish within 60 s";
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(sh_tracker_stop(t), SH_OK);
  if (!record_path.empty()) {
    EXPECT_EQ(sh_tracker_stop_recording(t), SH_OK);
    if (out_status) {
      out_status->struct_size = sizeof(*out_status);
      EXPECT_EQ(sh_tracker_get_recording_status(t, out_status), SH_OK);
    }
  }
  impl.detach_tap(watch);
  sh_tracker_destroy(t);
  return cap;
}

namespace {
template <typename T, size_t N>
bool same(const T (&a)[N], const T (&b)[N]) {
  return std::memcmp(a, b, sizeof(a)) == 0;
}
}  // namespace

std::string diff_snapshots(const ChannelSnapshot& a, const ChannelSnapshot& b) {
#define SH_CMP_SCALAR(f) \
  if (std::memcmp(&a.f, &b.f, sizeof(a.f)) != 0) return #f;
#define SH_CMP_ARRAY(f) \
  if (!same(a.f, b.f)) return #f;
  SH_CMP_SCALAR(flags)
  SH_CMP_SCALAR(timestamp_ns)
  SH_CMP_SCALAR(samples)
  SH_CMP_ARRAY(q)
  SH_CMP_ARRAY(q_off)
  SH_CMP_ARRAY(q_truth)
  SH_CMP_ARRAY(q_truth_seg)
  SH_CMP_ARRAY(position)
  SH_CMP_ARRAY(position_truth)
  SH_CMP_ARRAY(rb_q)
  SH_CMP_SCALAR(last_tracked_ns)
  SH_CMP_ARRAY(prev_position)
  SH_CMP_SCALAR(prev_tracked_ns)
  SH_CMP_ARRAY(bias)
  SH_CMP_ARRAY(bias_truth)
  SH_CMP_ARRAY(gyro)
  SH_CMP_ARRAY(accel)
  SH_CMP_ARRAY(mag)
  SH_CMP_SCALAR(alpha)
  SH_CMP_SCALAR(corr_a)
  SH_CMP_SCALAR(corr_m)
#undef SH_CMP_SCALAR
#undef SH_CMP_ARRAY
  return "";
}

std::string diff_captures(const Capture& a, const Capture& b) {
  if (a.channels.size() != b.channels.size()) {
    return "channel count " + std::to_string(a.channels.size()) + " vs " +
           std::to_string(b.channels.size());
  }
  for (const auto& [name, sa] : a.channels) {
    auto it = b.channels.find(name);
    if (it == b.channels.end()) return "channel '" + name + "' missing";
    const auto& sb = it->second;
    if (sa.size() != sb.size()) {
      return "channel '" + name + "': " + std::to_string(sa.size()) + " vs " +
             std::to_string(sb.size()) + " samples";
    }
    for (size_t i = 0; i < sa.size(); ++i) {
      std::string d = diff_snapshots(sa[i], sb[i]);
      if (!d.empty()) return "channel '" + name + "' sample " + std::to_string(i) + ": " + d;
    }
  }
  if (a.palm_poses.size() != b.palm_poses.size()) return "palm pose count differs";
  for (size_t i = 0; i < a.palm_poses.size(); ++i) {
    if (std::memcmp(&a.palm_poses[i], &b.palm_poses[i], sizeof(sh_hand_pose)) != 0) {
      return "hand pose after palm sample " + std::to_string(i);
    }
  }
  return "";
}

std::vector<uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

}  // namespace steadyhand::testing
