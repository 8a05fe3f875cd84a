// `steadyhand probe PORT`, `steadyhand emulate yost ...` (issue 3); `list` is in cmd_list.cpp.
// On Windows, `emulate yost` is in cmd_yost_win32.cpp; `probe` is the same.
#ifndef _WIN32
#  include <sys/stat.h>
#endif

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "cli_args.hpp"
#include "commands.hpp"
#include "drivers/yost/device.hpp"
#ifndef _WIN32
#  include "yost_emulator.hpp"
#endif

namespace steadyhand::cli {

int cmd_probe(int argc, char** argv) {
  Args a = parse_args(argc, argv, {"transport", "baud", "timeout-ms"}, {"help"});
  if (!a.ok || a.has("help") || a.positional.size() != 1) {
    if (!a.ok) std::fprintf(stderr, "steadyhand probe: %s\n", a.error.c_str());
    std::fprintf(a.has("help") ? stdout : stderr,
                 "usage: steadyhand probe PORT [--transport auto|serialport|pty] [--baud B] "
                 "[--timeout-ms MS]\nStops any stream, reads the sensor's serial number, "
                 "firmware and hardware version.\n");
    return a.has("help") ? 0 : 2;
  }
  std::string t = a.get("transport", "auto");
  yost::TransportKind kind = t == "pty"          ? yost::TransportKind::Pty
                             : t == "serialport" ? yost::TransportKind::SerialPort
                                                 : yost::TransportKind::Auto;
  if (t != "auto" && t != "pty" && t != "serialport") {
    std::fprintf(stderr, "steadyhand probe: --transport must be auto, serialport or pty\n");
    return 2;
  }
  int baud = static_cast<int>(a.get_double("baud", 115200));
  int timeout = static_cast<int>(a.get_double("timeout-ms", 1000));
  const std::string port = a.positional[0];
  try {
    std::string resolved;
    auto tr = yost::open_transport(port, kind, baud, &resolved);
    yost::FrameDecoder dec;
    yost::Device dev(*tr, dec, timeout, nullptr);
    dev.stop_and_flush();
    yost::Identity id = dev.identify();
    std::printf("port      %s (%s, %s)\n", port.c_str(), resolved.c_str(), tr->name());
    std::printf("serial    %s\n", id.serial_hex.c_str());
    std::printf("firmware  %s\n", id.firmware.c_str());
    std::printf("hardware  %s\n", id.hardware.c_str());
    std::printf("family    %s\n", id.family.c_str());
    int vid = 0, pid = 0;
    if (tr->usb_ids(vid, pid)) std::printf("usb       %04x:%04x\n", vid, pid);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "steadyhand probe: %s: %s\n", port.c_str(), e.what());
    return 1;
  }
}

#ifndef _WIN32
namespace {

const char* const kEmulateYostUsage =
    "usage: steadyhand emulate yost [options]\n"
    "Emulates Yost 3-Space 2.x USB sensors on pseudo-terminals (data from the glove model).\n"
    "  --sensors N          sensors (default 3: palm, index_proximal, index_intermediate)\n"
    "  --rate HZ            initial stream rate if a host starts without setting timing\n"
    "  --motion NAME        static|slow_rotation|fast_rotation|fast_motion|flex|reach|demo\n"
    "  --seed S             noise seed (default 1)\n"
    "  --link-dir DIR       also create DIR/imu0, DIR/imu1, ... symlinks (stable names)\n"
    "  --serial HEX         first serial number (default 12345678; +1 per sensor)\n"
    "  --firmware STR       12-character firmware string (default 01Jan2016E00)\n"
    "  --clock-start US     preload the microsecond clocks (e.g. 4294000000: wraps soon)\n"
    "  --accel-sign 1|-1    +1 g up at rest (default) or the gravity direction\n"
    "faults:\n"
    "  --stream-at-open     already streaming (headerless, with a backlog) when created\n"
    "  --fault-every N      fault every N-th stream packet, cycling the kinds below\n"
    "  --garbage / --checksum / --drop   random bytes after / a flipped bit in / a byte\n"
    "                       missing from a packet;  --garbage-max N, --fault-limit N\n"
    "  --stall-every-ms T --stall-ms S   output stops for S ms every T ms\n"
    "  --reply-delay-ms D   command replies come D ms late (<= 500)\n"
    "  --unplug-at S [--replug-at S2]    unplug every sensor at S s (and replug at S2)\n"
    "  --v3                 answer as a 3-Space 3.0 device (the driver must refuse it)\n"
    "  --mute [--unmute-at S]  a sensor that never answers: input is read and thrown away,\n"
    "                       no reply, no stream (until S s, then every sensor answers again)\n"
    "  --duration S         exit after S seconds (default: until Ctrl-C)\n";

/// When the emulator unplugs, replugs and starts answering, and when it exits (s; < 0: never).
struct YostTimeline {
  double unplug_at = -1, replug_at = -1, unmute_at = -1, duration = -1;
};

/// The emulator's configuration from the options; an empty string, or what is wrong.
std::string parse_yost_config(Args& a, yost_emu::Config& cfg, YostTimeline& tl) {
  cfg.sensors = static_cast<int>(a.get_double("sensors", 3));
  cfg.glove.seed = static_cast<uint64_t>(a.get_double("seed", 1));
  std::string motion = a.get("motion", "demo");
  bool found = false;
  for (int i = 0; i < 7; ++i) {
    if (motion == sim::kMotionNames[i]) {
      cfg.glove.motion = static_cast<sim::Motion>(i);
      found = true;
    }
  }
  if (!found) return "unknown --motion '" + motion + "'";
  cfg.link_dir = a.get("link-dir", "");
  if (!cfg.link_dir.empty()) ::mkdir(cfg.link_dir.c_str(), 0755);
  cfg.first_serial = static_cast<uint32_t>(std::stoul(a.get("serial", "12345678"), nullptr, 16));
  cfg.firmware = a.get("firmware", cfg.firmware);
  cfg.hardware = a.get("hardware", cfg.hardware);
  cfg.clock_start_us = static_cast<uint32_t>(a.get_double("clock-start", 0));
  cfg.accel_sign = a.get_double("accel-sign", 1) < 0 ? -1.0 : 1.0;
  yost_emu::Faults& f = cfg.faults;
  f.stream_at_open = a.has("stream-at-open");
  f.fault_every = static_cast<uint32_t>(a.get_double("fault-every", 0));
  f.garbage = a.has("garbage");
  f.checksum = a.has("checksum");
  f.drop = a.has("drop");
  f.garbage_max = static_cast<uint32_t>(a.get_double("garbage-max", 24));
  f.fault_limit = static_cast<uint32_t>(a.get_double("fault-limit", 0));
  f.stall_every_ms = static_cast<uint32_t>(a.get_double("stall-every-ms", 0));
  f.stall_ms = static_cast<uint32_t>(a.get_double("stall-ms", 0));
  f.reply_delay_ms = static_cast<uint32_t>(a.get_double("reply-delay-ms", 0));
  f.v3_firmware = a.has("v3");
  f.mute = a.has("mute");
  // --rate is accepted and checked, not used: the host sets the rate with command 0x52, and
  // 100 Hz is the device default.
  (void)a.get_double("rate", 100);
  tl.unplug_at = a.get_double("unplug-at", -1);
  tl.replug_at = a.get_double("replug-at", -1);
  tl.unmute_at = a.get_double("unmute-at", -1);
  tl.duration = a.get_double("duration", -1);
  if (!a.ok) return a.error;
  if (f.reply_delay_ms > 500) f.reply_delay_ms = 500;
  return "";
}

/// Runs the timeline until Ctrl-C or its duration, saying what happens.
void serve_yost(yost_emu::Emulator& emu, const yost_emu::Faults& f, const YostTimeline& tl) {
  volatile int* stop = install_interrupt_flag();
  const auto t0 = std::chrono::steady_clock::now();
  bool unplugged = false, replugged = false, unmuted = false;
  while (!*stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (tl.unplug_at >= 0 && !unplugged && t >= tl.unplug_at) {
      for (int i = 0; i < emu.sensor_count(); ++i) emu.unplug(i);
      unplugged = true;
      std::printf("unplugged at %.2f s\n", t);
      std::fflush(stdout);
    }
    if (unplugged && tl.replug_at >= 0 && !replugged && t >= tl.replug_at) {
      for (int i = 0; i < emu.sensor_count(); ++i) {
        emu.replug(i);
        std::printf("sensor %d replugged: %s\n", i, emu.slave_path(i).c_str());
      }
      replugged = true;
      std::fflush(stdout);
    }
    if (f.mute && tl.unmute_at >= 0 && !unmuted && t >= tl.unmute_at) {
      yost_emu::Faults answering = f;
      answering.mute = false;
      for (int i = 0; i < emu.sensor_count(); ++i) emu.set_faults(i, answering);
      unmuted = true;
      std::printf("answering again at %.2f s\n", t);
      std::fflush(stdout);
    }
    if (tl.duration >= 0 && t >= tl.duration) break;
  }
}

void print_yost_stats(const yost_emu::Emulator& emu, bool mute) {
  for (int i = 0; i < emu.sensor_count(); ++i) {
    yost_emu::Stats s = emu.stats(i);
    std::printf(
        "sensor %d: %llu commands, %llu packets, %llu faults", i,
        static_cast<unsigned long long>(s.commands), static_cast<unsigned long long>(s.packets),
        static_cast<unsigned long long>(s.garbage_bursts + s.checksum_faults + s.drop_faults));
    if (mute) {
      std::printf(", %llu bytes ignored while mute",
                  static_cast<unsigned long long>(s.ignored_bytes));
    }
    std::printf("\n");
  }
}

}  // namespace

int cmd_emulate_yost(int argc, char** argv) {
  Args a = parse_args(
      argc, argv, {"sensors",     "rate",        "motion",         "seed",        "link-dir",
                   "serial",      "firmware",    "hardware",       "clock-start", "fault-every",
                   "garbage-max", "fault-limit", "stall-every-ms", "stall-ms",    "reply-delay-ms",
                   "unplug-at",   "replug-at",   "unmute-at",      "duration",    "accel-sign"},
      {"help", "stream-at-open", "garbage", "checksum", "drop", "v3", "mute"});
  if (!a.ok || a.has("help") || !a.positional.empty()) {
    if (!a.ok) std::fprintf(stderr, "steadyhand emulate yost: %s\n", a.error.c_str());
    std::fprintf(a.has("help") ? stdout : stderr, "%s", kEmulateYostUsage);
    return a.has("help") ? 0 : 2;
  }
  yost_emu::Config cfg;
  YostTimeline tl;
  std::string bad = parse_yost_config(a, cfg, tl);
  if (!bad.empty()) {
    std::fprintf(stderr, "steadyhand emulate yost: %s\n", bad.c_str());
    return 2;
  }
  try {
    yost_emu::Emulator emu(cfg);
    emu.start();
    for (int i = 0; i < emu.sensor_count(); ++i) {
      std::string path = emu.link_path(i).empty() ? emu.slave_path(i) : emu.link_path(i);
      std::printf("sensor %d: %s  serial %08X  %s\n", i, emu.slave_path(i).c_str(), emu.serial(i),
                  emu.link_path(i).c_str());
      static const char* const kSeg[] = {"palm", "index_proximal", "index_intermediate"};
      std::printf("  source: yost:%s?segment=%s\n", path.c_str(),
                  kSeg[yost_emu::Emulator::imu_of(i)]);
    }
    std::fflush(stdout);
    serve_yost(emu, cfg.faults, tl);
    print_yost_stats(emu, cfg.faults.mute);
    emu.stop();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "steadyhand emulate yost: %s\n", e.what());
    return 1;
  }
  return 0;
}
#endif  // !_WIN32

}  // namespace steadyhand::cli
