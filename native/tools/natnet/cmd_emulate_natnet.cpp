// `steadyhand emulate natnet [options]`: a NatNet server (Motive stand-in) on loopback.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "cli_args.hpp"
#include "commands.hpp"
#include "drivers/natnet/natnet_protocol.hpp"
#include "natnet/natnet_emulator.hpp"
#include "natnet/natnet_glove_scene.hpp"

namespace steadyhand::cli {
namespace {

const char* kUsage =
    "usage: steadyhand emulate natnet [options]\n"
    "A NatNet server on loopback streaming the simulated glove's wrist as rigid body 'Hand'\n"
    "(and its markers as labeled markers) at 120 Hz. Point a client at\n"
    "natnet://127.0.0.1:PORT. Stop with Ctrl-C.\n"
    "  --bind ADDR          IPv4 address to serve on (127.0.0.1)\n"
    "  --port N             command port (1510; 0 = any free port, printed)\n"
    "  --data-port N        data port advertised in server info (1511; 0 = any)\n"
    "  --version X.Y        NatNet version: 3.0, 3.1, 4.0, 4.1 (default), 4.2 ...\n"
    "  --app-version X.Y    Motive version reported (default matches --version)\n"
    "  --multicast          stream to --group instead of each client (use inside a private\n"
    "                       network namespace, e.g. 'unshare -n' with lo up)\n"
    "  --group ADDR         multicast group (239.255.42.99)\n"
    "  --rate HZ            frame rate (120)\n"
    "  --duration S         stop after S seconds (0 = until Ctrl-C)\n"
    "  --motion NAME        simulator motion: static, slow_rotation, fast_rotation,\n"
    "                       fast_motion, flex, reach, demo (default)\n"
    "  --hand left|right    simulated hand (right)\n"
    "  --seed N             simulator seed (1)\n"
    "  --fixed              stream the fixed golden pose instead of the simulator\n"
    "  --rigid-body NAME    rigid body name (Hand);  --id N  its streaming id (1)\n"
    "  --markers N          markers on the rigid body, streamed as labeled markers (1)\n"
    "  --no-eod             omit the end-of-data tag (tolerance tests)\n"
    "  --precision-4-0      4.0 frames with precision timestamps (Python-SDK variant)\n"
    "  --fault NAME         inject a fault every --fault-period seconds (repeat for a list\n"
    "                       used in turn): truncate, truncate-consistent, oversize,\n"
    "                       oversize-consistent, wrong-version, lying-count, negative-count,\n"
    "                       bad-section-size, unknown-message, garbage, empty (one bad\n"
    "                       datagram each); occlude, stop (for --fault-duration s); restart\n"
    "                       (server down for --fault-duration s)\n"
    "  --fault-period S     (2)    --fault-duration S (1)\n"
    "  --quiet              no status line\n";

bool parse_version(const std::string& s, natnet_emu::Ver& out) {
  natnet::Version v;
  if (!natnet::Version::parse(s, v)) return false;
  out = {v.major, v.minor, v.build, v.revision};
  return true;
}

bool parse_uint(const std::string& s, long lo, long hi, long& out) {
  char* end = nullptr;
  long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || v < lo || v > hi) return false;
  out = v;
  return true;
}

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "steadyhand emulate natnet: %s\n%s", msg.c_str(), kUsage);
  return 2;
}

/// The server's configuration from the options; an empty string, or what is wrong.
std::string parse_config(Args& a, natnet_emu::EmulatorConfig& c) {
  c.bind_address = a.get("bind", "127.0.0.1");
  long v = 0;
  if (!parse_uint(a.get("port", "1510"), 0, 65535, v)) return "--port needs 0..65535";
  c.command_port = static_cast<uint16_t>(v);
  if (!parse_uint(a.get("data-port", "1511"), 0, 65535, v)) return "--data-port needs 0..65535";
  c.data_port = static_cast<uint16_t>(v);
  if (!parse_version(a.get("version", "4.1"), c.natnet_version)) return "--version needs X.Y";
  if (a.has("app-version") && !parse_version(a.get("app-version", ""), c.app_version)) {
    return "--app-version needs X.Y";
  }
  c.multicast = a.has("multicast");
  c.group = a.get("group", c.group);
  c.rate_hz = a.get_double("rate", 120);
  if (!a.ok) return a.error;
  c.rigid_body_name = a.get("rigid-body", "Hand");
  if (!parse_uint(a.get("id", "1"), 0, 0x7fff, v)) return "--id needs 0..32767";
  c.rigid_body_id = static_cast<int32_t>(v);
  if (!parse_uint(a.get("markers", "1"), 0, 200, v)) return "--markers needs 0..200";
  c.markers = static_cast<int>(v);
  c.end_of_data = !a.has("no-eod");
  c.precision_in_4_0 = a.has("precision-4-0");
  if (a.has("fixed")) return "";

  sim::GloveConfig g;
  std::string motion = a.get("motion", "demo");
  bool found = false;
  for (int i = 0; i < 7; ++i) {
    if (motion == sim::kMotionNames[i]) {
      g.motion = static_cast<sim::Motion>(i);
      found = true;
    }
  }
  if (!found) return "unknown --motion '" + motion + "'";
  std::string hand = a.get("hand", "right");
  if (hand != "left" && hand != "right") return "--hand needs left or right";
  g.hand = hand == "left" ? SH_HAND_LEFT : SH_HAND_RIGHT;
  if (!parse_uint(a.get("seed", "1"), 0, 0x7fffffff, v)) return "--seed needs a number";
  g.seed = static_cast<uint64_t>(v);
  c.pose = natnet_emu::make_glove_pose(g);
  return "";
}

/// One entry of the fault schedule: a bad datagram, or occlude / stop / restart.
struct FaultStep {
  std::string name;
  bool is_packet;
  natnet_emu::Fault fault;
};

/// The --fault list in order; an empty string, or what is wrong.
std::string parse_faults(const Args& a, std::vector<FaultStep>& steps) {
  for (const auto& [k, val] : a.options) {
    if (k != "fault") continue;
    FaultStep s{val, false, natnet_emu::Fault::Garbage};
    if (natnet_emu::parse_fault(val, s.fault)) {
      s.is_packet = true;
    } else if (val != "occlude" && val != "stop" && val != "restart") {
      return "unknown --fault '" + val + "'";
    }
    steps.push_back(s);
  }
  return "";
}

struct Schedule {
  double duration_s, fault_period_s, fault_duration_s;
  bool quiet;
};

/// Serves until Ctrl-C or the duration: the faults in turn, a status line every second.
void serve(natnet_emu::Emulator& emu, const std::vector<FaultStep>& steps, const Schedule& sc) {
  volatile int* interrupted = install_interrupt_flag();
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  double next_fault = sc.fault_period_s, next_status = 1.0, fault_end = -1;
  size_t step = 0;
  std::string active;
  while (!*interrupted && (sc.duration_s <= 0 || elapsed() < sc.duration_s)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const double t = elapsed();
    if (fault_end >= 0 && t >= fault_end) {
      if (active == "occlude") emu.set_occluded(false);
      if (active == "stop") emu.set_streaming(true);
      fault_end = -1;
      active.clear();
    }
    if (!steps.empty() && t >= next_fault && fault_end < 0) {
      const FaultStep& s = steps[step++ % steps.size()];
      if (s.is_packet) {
        emu.inject(s.fault);
      } else if (s.name == "occlude") {
        emu.set_occluded(true);
        fault_end = t + sc.fault_duration_s;
      } else if (s.name == "stop") {
        emu.set_streaming(false);
        fault_end = t + sc.fault_duration_s;
      } else {
        emu.restart(sc.fault_duration_s);
      }
      active = s.name;
      if (!sc.quiet) std::printf("fault: %s\n", s.name.c_str());
      next_fault = t + sc.fault_period_s;
    }
    if (!sc.quiet && t >= next_status) {
      natnet_emu::EmulatorStats st = emu.stats();
      std::printf("t=%.0f s frames %llu clients %zu connects %llu keep-alives %llu faults %llu\n",
                  t, static_cast<unsigned long long>(st.frames_sent), st.clients,
                  static_cast<unsigned long long>(st.connects),
                  static_cast<unsigned long long>(st.keep_alives),
                  static_cast<unsigned long long>(st.faults_sent));
      std::fflush(stdout);
      next_status += 1.0;
    }
  }
}

}  // namespace

int cmd_emulate_natnet(int argc, char** argv) {
  Args a = parse_args(
      argc, argv,
      {"bind", "port", "data-port", "version", "app-version", "group", "rate", "duration", "motion",
       "hand", "seed", "rigid-body", "id", "markers", "fault", "fault-period", "fault-duration"},
      {"multicast", "fixed", "no-eod", "precision-4-0", "quiet", "help"});
  if (!a.ok) return usage_error(a.error);
  if (a.has("help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (!a.positional.empty()) return usage_error("unexpected argument '" + a.positional[0] + "'");

  natnet_emu::EmulatorConfig c;
  Schedule sc{};
  sc.duration_s = a.get_double("duration", 0);
  sc.fault_period_s = a.get_double("fault-period", 2);
  sc.fault_duration_s = a.get_double("fault-duration", 1);
  sc.quiet = a.has("quiet");
  std::vector<FaultStep> steps;
  std::string bad = parse_config(a, c);
  if (bad.empty()) bad = parse_faults(a, steps);
  if (!bad.empty()) return usage_error(bad);
  if (!steps.empty() && !(sc.fault_period_s > 0.05)) {
    return usage_error("--fault-period must be > 0.05 s");
  }

  std::unique_ptr<natnet_emu::Emulator> emu;
  try {
    emu = std::make_unique<natnet_emu::Emulator>(c);
    emu->start();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "steadyhand emulate natnet: %s\n", e.what());
    return 1;
  }
  const auto& cfg = emu->config();
  std::printf("NatNet emulator: %s %d.%d, NatNet %d.%d, command %s:%u, data port %u, %s, %.0f Hz\n",
              cfg.app_name.c_str(), cfg.app_version[0], cfg.app_version[1], cfg.natnet_version[0],
              cfg.natnet_version[1], cfg.bind_address.c_str(), emu->command_port(),
              emu->data_port(), cfg.multicast ? ("multicast " + cfg.group).c_str() : "unicast",
              cfg.rate_hz);
  std::printf("client URI: natnet://%s:%u\n", cfg.bind_address.c_str(), emu->command_port());
  std::fflush(stdout);
  serve(*emu, steps, sc);
  emu->stop();
  return 0;
}

}  // namespace steadyhand::cli
