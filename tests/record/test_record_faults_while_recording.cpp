// Driver faults while a recording runs: three emulated Yost sensors on pseudo-terminals and an
// emulated NatNet server on 127.0.0.1 feed one tracker that records. One after another: stream
// garbage and bad checksums, a stalled sensor, an unplugged and replugged sensor, hostile NatNet
// packets, a NatNet server restart. Each fault must show its documented status, and every
// sample the tracker received before it (indeed, every sample it received while recording) must
// be in the file, in order — nothing recorded is lost to a fault of a driver.
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/api_helpers.hpp"
#include "common/robustness_log.hpp"
#include "common/run_process.hpp"
#include "natnet/natnet_emulator.hpp"
#include "natnet/natnet_glove_scene.hpp"
#include "record/format.hpp"
#include "record/reader.hpp"
#include "yost_rig.hpp"

using namespace steadyhand;
using steadyhand::testing::log_fault;
using steadyhand::testing::status_of;
using yost_test::Rig;
using yost_test::Via;
using yost_test::wait_until;

namespace {

struct Channel {
  sh_channel_id id = SH_INVALID_ID;
  sh_source_id source = SH_INVALID_ID;
  std::string name;
};

uint64_t received(sh_tracker* t, sh_channel_id id) {
  sh_channel_state s{};
  s.struct_size = sizeof s;
  sh_tracker_get_channel_state(t, id, &s);
  return s.samples;
}

}  // namespace

TEST(FaultsWhileRecording, NoRecordedSampleIsLostToADriverFault) {
  steadyhand::testing::TempDir dir("faults-rec");
  const std::string file = dir / "faults.shrec";

  steadyhand::yost_emu::Config ycfg;
  ycfg.sensors = 3;
  ycfg.glove.motion = steadyhand::sim::Motion::SlowRotation;
  Rig rig(ycfg);
  rig.make_tracker();
  sh_tracker* t = rig.tracker;
  rig.add_all(Via::Termios, "&stall_s=0.3");

  natnet_emu::EmulatorConfig ncfg;
  ncfg.command_port = 0;
  ncfg.data_port = 0;
  ncfg.natnet_version = natnet_emu::Ver{4, 1, 0, 0};
  sim::GloveConfig g;
  g.motion = sim::Motion::Demo;
  ncfg.pose = natnet_emu::make_glove_pose(g);
  natnet_emu::Emulator nat(ncfg);
  nat.start();
  const std::string nuri = "natnet://127.0.0.1:" + std::to_string(nat.command_port()) +
                           "?rigid_body=Hand&hand=right&timeout_s=0.5";
  sh_source_id nsrc = SH_INVALID_ID;
  ASSERT_EQ(sh_tracker_add_source(t, nuri.c_str(), &nsrc), SH_OK) << sh_get_last_error_message();

  std::vector<Channel> channels;
  {
    sh_channel_info infos[SH_MAX_CHANNELS];
    for (auto& i : infos) i.struct_size = sizeof i;
    uint32_t n = 0;
    ASSERT_EQ(sh_tracker_enumerate_channels(t, SH_MAX_CHANNELS, &n, infos), SH_OK);
    for (uint32_t i = 0; i < n; ++i)
      channels.push_back({infos[i].id, infos[i].source, infos[i].name});
  }
  ASSERT_EQ(channels.size(), 4u);

  ASSERT_EQ(sh_tracker_start_recording(t, file.c_str(), "{\"test\":\"faults while recording\"}"),
            SH_OK)
      << sh_get_last_error_message();
  ASSERT_EQ(sh_tracker_start(t), SH_OK);
  ASSERT_GE(wait_until(
                [&] {
                  return rig.all_in_state(SH_SOURCE_CONNECTED) &&
                         status_of(t, nsrc).state == SH_SOURCE_CONNECTED &&
                         received(t, channels[3].id) > 30;
                },
                10),
            0)
      << rig.status(0).last_error << " / " << status_of(t, nsrc).last_error;

  // Before each fault: what every channel had received. The file must hold at least that.
  struct Injection {
    std::string fault;
    std::string expected;
    std::string observed;
    bool behaved = false;
    std::map<sh_channel_id, uint64_t> before;
  };
  std::vector<Injection> injections;
  auto begin = [&](const std::string& fault, const std::string& expected) {
    Injection in;
    in.fault = fault;
    in.expected = expected;
    for (const Channel& c : channels) in.before[c.id] = received(t, c.id);
    injections.push_back(in);
    return injections.size() - 1;
  };
  char buf[256];

  // 1. Garbage and bad checksums on sensor 1's stream.
  {
    size_t k = begin("Yost stream garbage, bad checksums, dropped bytes",
                     "each fault counted (resyncs), source stays CONNECTED");
    steadyhand::yost_emu::Faults f;
    f.fault_every = 10;
    f.garbage = f.checksum = f.drop = true;
    f.fault_limit = 12;
    rig.emu->set_faults(1, f);
    bool done = wait_until(
                    [&] {
                      auto s = rig.emu->stats(1);
                      return s.garbage_bursts + s.checksum_faults + s.drop_faults >= 12;
                    },
                    10) >= 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    sh_source_status s = rig.status(1);
    injections[k].behaved = done && s.state == SH_SOURCE_CONNECTED && s.resyncs >= 12;
    std::snprintf(buf, sizeof buf, "12 faults, %llu resyncs counted, state %d",
                  (unsigned long long)s.resyncs, s.state);
    injections[k].observed = buf;
  }
  // 2. Sensor 2 stalls for 1.2 s (stall_s=0.3): re-armed, streaming again.
  {
    size_t k = begin("Yost stream stall (1.2 s)",
                     "stall detected and the stream re-armed; samples resume");
    steadyhand::yost_emu::Faults f;
    f.stall_every_ms = 200;
    f.stall_ms = 1200;
    rig.emu->set_faults(2, f);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    rig.emu->set_faults(2, steadyhand::yost_emu::Faults{});
    const uint64_t p0 = rig.status(2).packets;
    double back = wait_until([&] { return rig.status(2).packets > p0 + 100; }, 10);
    injections[k].behaved = back >= 0;
    std::snprintf(buf, sizeof buf, "streaming again after %.2f s", back);
    injections[k].observed = buf;
  }
  // 3. Sensor 0 unplugged, then replugged.
  {
    size_t k =
        begin("Yost unplug and replug", "DISCONNECTED ('unplugged'), then CONNECTED, 1 reconnect");
    rig.emu->unplug(0);
    double gone = wait_until([&] { return rig.status(0).state == SH_SOURCE_DISCONNECTED; }, 5);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    rig.emu->replug(0);
    const uint64_t p0 = rig.status(0).packets;
    double back = wait_until(
        [&] {
          return rig.status(0).state == SH_SOURCE_CONNECTED && rig.status(0).packets > p0 + 20;
        },
        10);
    injections[k].behaved = gone >= 0 && back >= 0 && rig.status(0).reconnects == 1;
    std::snprintf(buf, sizeof buf, "detected in %.2f s, streaming %.2f s after the replug", gone,
                  back);
    injections[k].observed = buf;
  }
  // 4. Hostile NatNet packets: one of each kind.
  {
    size_t k = begin("NatNet hostile packets (11 kinds)",
                     "each counted as malformed; source stays CONNECTED");
    const natnet_emu::Fault kinds[] = {
        natnet_emu::Fault::Truncate,       natnet_emu::Fault::TruncateConsistent,
        natnet_emu::Fault::Oversize,       natnet_emu::Fault::OversizeConsistent,
        natnet_emu::Fault::WrongVersion,   natnet_emu::Fault::LyingCount,
        natnet_emu::Fault::NegativeCount,  natnet_emu::Fault::BadSectionSize,
        natnet_emu::Fault::UnknownMessage, natnet_emu::Fault::Garbage,
        natnet_emu::Fault::Empty};
    const uint64_t m0 = status_of(t, nsrc).malformed_packets;
    for (auto f : kinds) nat.inject(f, 1);
    bool counted =
        wait_until([&] { return status_of(t, nsrc).malformed_packets >= m0 + 11; }, 5) >= 0;
    sh_source_status s = status_of(t, nsrc);
    injections[k].behaved = counted && s.state == SH_SOURCE_CONNECTED;
    std::snprintf(buf, sizeof buf, "%llu malformed counted, state %d",
                  (unsigned long long)(s.malformed_packets - m0), s.state);
    injections[k].observed = buf;
  }
  // 5. The NatNet server restarts (down 1 s).
  {
    size_t k =
        begin("NatNet server restart (1 s down)", "DISCONNECTED, then CONNECTED with a reconnect");
    const uint64_t r0 = status_of(t, nsrc).reconnects;
    nat.restart(1.0);
    double gone = wait_until([&] { return status_of(t, nsrc).state == SH_SOURCE_DISCONNECTED; }, 5);
    const uint64_t n0 = received(t, channels[3].id);
    double back = wait_until(
        [&] {
          return status_of(t, nsrc).state == SH_SOURCE_CONNECTED &&
                 received(t, channels[3].id) > n0 + 30;
        },
        10);
    injections[k].behaved = gone >= 0 && back >= 0 && status_of(t, nsrc).reconnects > r0;
    std::snprintf(buf, sizeof buf, "disconnect seen after %.2f s, frames again after %.2f s", gone,
                  back);
    injections[k].observed = buf;
  }

  // A quiet moment (no new samples), so the counts compare exactly, then the recording stops.
  for (int i = 0; i < 3; ++i) rig.emu->pause_stream(i, true);
  nat.set_streaming(false);
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  std::map<sh_channel_id, uint64_t> total;
  for (const Channel& c : channels) total[c.id] = received(t, c.id);
  sh_recording_status rs{};
  rs.struct_size = sizeof rs;
  ASSERT_EQ(sh_tracker_get_recording_status(t, &rs), SH_OK);
  EXPECT_EQ(rs.state, SH_RECORDING_ACTIVE) << rs.last_error;
  EXPECT_EQ(rs.dropped_samples, 0u);
  ASSERT_EQ(sh_tracker_stop_recording(t), SH_OK);
  sh_tracker_destroy(t);
  rig.tracker = nullptr;
  nat.stop();

  // The file: every channel's samples, in time order.
  record::ReadAll all = record::read_all(file);
  EXPECT_TRUE(all.issues.empty()) << record::Reader::describe(all.issues[0]);
  std::map<uint32_t, std::vector<int64_t>> times, device_times;
  for (const auto& r : all.records) {
    if (r.type == record::kImu) {
      record::ImuRecord s;
      ASSERT_TRUE(record::decode_imu(r.payload.data(), r.payload.size(), s));
      times[s.channel].push_back(s.sample.time_ns);
      device_times[s.channel].push_back(s.sample.device_time_ns);
    } else if (r.type == record::kPosition) {
      record::PositionRecord s;
      ASSERT_TRUE(record::decode_position(r.payload.data(), r.payload.size(), s));
      times[s.channel].push_back(s.sample.time_ns);
      device_times[s.channel].push_back(s.sample.device_time_ns);
    }
  }
  int64_t lost_total = 0;
  for (const Channel& c : channels) {
    const auto& v = times[c.id];
    EXPECT_EQ(v.size(), total[c.id])
        << c.name << ": the tracker received " << total[c.id] << " samples";
    EXPECT_TRUE(std::is_sorted(v.begin(), v.end()))
        << c.name << ": samples out of order in the file";
    lost_total +=
        std::max<int64_t>(0, static_cast<int64_t>(total[c.id]) - static_cast<int64_t>(v.size()));
    std::printf("%-28s received %6llu, in the file %6zu\n", c.name.c_str(),
                (unsigned long long)total[c.id], v.size());
  }
  // The devices' own clocks are recorded too: on them, a channel's samples are one device
  // period apart (200 Hz Yost sensors, a 120 Hz NatNet server) — the median step, since faults
  // drop packets and a replug or a server restart starts the clock again — and go forward.
  for (const Channel& c : channels) {
    const auto& d = device_times[c.id];
    ASSERT_GT(d.size(), 100u) << c.name;
    const double period_ns = c.source == nsrc ? 1e9 / 120.0 : 1e9 / 200.0;
    std::vector<int64_t> steps;
    size_t forward = 0;
    for (size_t i = 1; i < d.size(); ++i) {
      steps.push_back(d[i] - d[i - 1]);
      forward += d[i] > d[i - 1];
    }
    std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2),
                     steps.end());
    const double median_ns = static_cast<double>(steps[steps.size() / 2]);
    EXPECT_NEAR(median_ns, period_ns, 0.1 * period_ns) << c.name << ": device time steps";
    EXPECT_GE(forward, steps.size() * 95 / 100) << c.name << ": device time going backwards";
  }
  for (const Injection& in : injections) {
    int64_t lost = 0;  // samples received before this fault that are not in the file
    for (const Channel& c : channels) {
      lost += std::max<int64_t>(
          0, static_cast<int64_t>(in.before.at(c.id)) - static_cast<int64_t>(times[c.id].size()));
    }
    EXPECT_TRUE(in.behaved) << in.fault << ": " << in.observed;
    EXPECT_EQ(lost, 0) << in.fault;
    std::printf("%-50s %s; lost before it: %lld\n", in.fault.c_str(), in.observed.c_str(),
                (long long)lost);
    log_fault("recording+drivers", in.fault + ", while recording", 1,
              in.behaved && lost == 0 ? 1 : 0,
              in.expected + "; every sample received before it in the file", in.observed, lost);
  }
  EXPECT_EQ(lost_total, 0);
}
