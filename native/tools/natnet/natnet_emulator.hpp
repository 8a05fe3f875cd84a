// A NatNet server emulator ("Motive on loopback") for tests, benchmarks and the
// `steadyhand emulate natnet` command. Speaks the real protocol over real UDP sockets with
// its own encoder (natnet_server_encoder.hpp). One thread; every public method is thread safe.
//
// Sockets (as Motive): a command socket on (bind, command_port) receives every client message
// and sends every reply; a data socket on (bind, data_port) sends every frame — to each
// connected client in unicast, to group:data_port in multicast (IP_MULTICAST_IF = bind,
// TTL 1, loop on; use multicast only inside a private network namespace).
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "natnet/natnet_server_encoder.hpp"

namespace steadyhand::natnet_emu {

/// The emulated rigid body's pose at a time: tracking frame (right-handed, Y up, metres).
struct ScenePose {
  std::array<double, 3> position_m{0.5, 1.25, -0.75};
  std::array<double, 4> orientation{0, 0.70710677, 0, 0.70710677};  ///< x, y, z, w
};
using PoseFn = std::function<ScenePose(double t_s)>;

struct EmulatorConfig {
  std::string bind_address = "127.0.0.1";
  uint16_t command_port = 1510;  ///< 0 = ephemeral (tests)
  uint16_t data_port = 1511;     ///< 0 = ephemeral (tests; unicast only)
  bool multicast = false;
  std::string group = "239.255.42.99";
  Ver natnet_version{4, 1, 0, 0};
  std::string app_name = "Motive";
  /// Motive version reported; {0,0,0,0} = the one matching natnet_version (3.x -> 2.3,
  /// 4.0 -> 3.0, 4.1 -> 3.1, 4.2+ -> 3.2).
  Ver app_version{0, 0, 0, 0};
  uint64_t clock_hz = 10000000;
  double rate_hz = 120;
  bool end_of_data = true;
  bool precision_in_4_0 = false;
  double client_timeout_s = 10;  ///< unicast: drop a client silent for this long
  std::string rigid_body_name = "Hand";
  int32_t rigid_body_id = 1;
  /// Rigid bodies streamed: the first as above; body k (k >= 1) has ID rigid_body_id + k, the
  /// name with " k+1" appended, no markers, and the scene pose moved 0.2 m along x per k.
  int rigid_bodies = 1;
  /// Markers of the rigid body (streamed as labeled markers, ID (rb << 16) | (k + 1)).
  /// Marker 1 sits at the golden offset (0.0625, 0, 0); more go round a 5 cm circle.
  int markers = 1;
  /// Camera latency model: mid-exposure = transmit - 3.5 ms, received = mid + 2 ms.
  double exposure_to_transmit_s = 0.0035;
  PoseFn pose;  ///< empty = the golden scene's fixed pose
  double mean_error_m = 0.0009765625;
};

enum class Fault {
  Truncate,            ///< datagram cut in half, header still declares the full size
  TruncateConsistent,  ///< cut, header patched to match (the frame body is incomplete)
  Oversize,            ///< 512 junk bytes appended, header unchanged
  OversizeConsistent,  ///< junk appended and counted in the header
  WrongVersion,        ///< frame encoded in the other layout (3.1 <-> 4.1)
  LyingCount,          ///< rigid-body count 0x7fffffff
  NegativeCount,       ///< rigid-body count -1
  BadSectionSize,      ///< 4.1: rigid-body section size off by +7
  UnknownMessage,      ///< a datagram with message id 77
  Garbage,             ///< 64 random bytes
  Empty,               ///< a zero-length datagram
};
const char* fault_name(Fault f);
bool parse_fault(const std::string& name, Fault& out);

struct EmulatorStats {
  uint64_t frames_sent = 0;
  uint64_t connects = 0;
  uint64_t keep_alives = 0;
  uint64_t model_def_requests = 0;
  uint64_t requests = 0;
  uint64_t disconnects = 0;
  uint64_t faults_sent = 0;
  uint64_t restarts = 0;
  size_t clients = 0;
  int32_t last_frame_number = 0;
};

class Emulator {
 public:
  explicit Emulator(EmulatorConfig config);
  ~Emulator();
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  /// Opens the sockets (throws std::runtime_error) and starts the thread.
  void start();
  void stop();

  uint16_t command_port() const { return command_port_.load(); }
  uint16_t data_port() const { return data_port_.load(); }
  /// The configuration as created (natnet_version / app_version as configured; see
  /// natnet_version() after a restart_with_version()).
  const EmulatorConfig& config() const { return config_; }
  /// The NatNet version the server speaks now: its frames and model definitions are encoded
  /// in it (the announced version may differ: set_announced_version).
  Ver natnet_version() const;

  /// Host CLOCK_MONOTONIC (ns) at scene time 0. Frame timestamps are scene seconds and the
  /// hi-res ticks count clock_hz from this instant, so a frame with mid-exposure tick k shows
  /// the pose at scene time k / clock_hz = host time start_ns + k / clock_hz.
  int64_t start_ns() const { return start_ns_; }
  /// The pose the emulator streams for scene time t.
  ScenePose truth_at(double t_s) const;
  /// Position of labeled marker k (0-based) at scene time t.
  std::array<double, 3> marker_truth_at(int k, double t_s) const;

  // Fault injection.
  void set_occluded(bool occluded);         ///< rigid body params 0, markers flagged occluded
  void set_streaming(bool streaming);       ///< false: a stopped stream (commands still answered)
  void inject(Fault fault, int count = 1);  ///< replaces the next `count` frames
  /// Closes both sockets, forgets every client and the frame numbering, stays silent for
  /// `down_s`, then comes back on the same ports.
  void restart(double down_s);
  /// A restart after which the server speaks another NatNet version (an upgrade or downgrade
  /// of Motive, e.g. 4.1 -> 3.1): its server info announces `natnet_version` (with the
  /// matching Motive version unless EmulatorConfig::app_version was given) and its frames,
  /// model definitions and Bitstream answer are encoded in it. The old session's sockets close
  /// first, so no frame of the new layout reaches a client of the old one.
  void restart_with_version(double down_s, const Ver& natnet_version);
  /// Speaks another NatNet version from the next frame on, without a restart: frames, model
  /// definitions and server info (announced and Motive version as in restart_with_version).
  /// What a client sees when it misses the restart (multicast, restart shorter than its
  /// timeout), or what a server would do that changed its bitstream under a running session.
  void set_natnet_version(const Ver& natnet_version);
  /// Sets the "models changed" frame flag once; the new model definitions rename the rigid
  /// body to `new_name` (if not empty).
  void change_models(const std::string& new_name);
  /// A server info naming another NatNet version (sent to future connects).
  void set_announced_version(const Ver& v);

  EmulatorStats stats() const;

  /// Golden-scene helpers, also used by tests and benchmarks.
  SceneDefs scene_defs() const;
  FrameOut make_frame(int32_t number, int64_t transmit_ns) const;
  ServerInfoOut server_info() const;

 private:
  struct Client;
  void run();
  void open_sockets();
  void close_sockets();
  void handle_command(const uint8_t* data, size_t size, uint32_t from_addr, uint16_t from_port);
  void send_frame(int64_t now_ns);
  void send_reply(uint32_t addr, uint16_t port, const Bytes& b);
  SceneDefs scene_defs_locked() const;
  ServerInfoOut server_info_locked() const;
  FrameOut make_frame_locked(int32_t number, int64_t transmit_ns) const;
  uint64_t ticks_at(int64_t host_ns) const;
  void apply_version_locked(const Ver& v);

  EmulatorConfig config_;
  int64_t start_ns_ = 0;
  std::atomic<uint16_t> command_port_{0}, data_port_{0};
  uint32_t bind_be_ = 0, group_be_ = 0;

  mutable std::mutex mu_;  // guards everything below
  std::condition_variable cv_;
  bool running_ = false;
  bool stop_ = false;
  std::thread thread_;
  struct Sockets;
  std::unique_ptr<Sockets> sockets_;
  std::vector<std::unique_ptr<Client>> clients_;
  bool occluded_ = false;
  bool streaming_ = true;
  std::vector<Fault> pending_faults_;
  double restart_down_s_ = -1;
  bool restart_new_version_ = false;
  Ver restart_version_{0, 0, 0, 0};
  Ver natnet_version_{0, 0, 0, 0};  ///< spoken now (frames, model definitions)
  Ver app_version_{0, 0, 0, 0};     ///< announced Motive version
  bool app_version_configured_ = false;
  bool models_changed_flag_ = false;
  std::string rigid_body_name_;
  Ver announced_version_{0, 0, 0, 0};
  int32_t frame_number_ = 0;
  uint32_t rng_ = 12345;
  EmulatorStats stats_;
};

}  // namespace steadyhand::natnet_emu
