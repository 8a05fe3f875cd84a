// A Yost Labs 3-Space 2.x sensor emulator on pseudo-terminals, byte-exact to the fact sheet's
// emulator contract (section 13). Its data come from the simulator's glove model, so tests
// know the truth. It encodes with its own code (yost_emulator.cpp), never the driver's codec.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "drivers/sim/glove_model.hpp"

namespace steadyhand::yost_emu {

/// Fault injection (fact sheet 13.8). Stream-packet faults hit every `fault_every`-th packet,
/// cycling through the enabled kinds (garbage, checksum, drop) so faults never touch
/// neighbouring packets; `fault_limit` caps their total (0 = no cap).
struct Faults {
  bool stream_at_open = false;  ///< already streaming headerless 0x25 at 100 Hz when created
  uint32_t fault_every = 0;     ///< 0 = no packet faults
  bool garbage = false;         ///< a burst of 1..garbage_max random bytes after a packet
  uint32_t garbage_max = 24;
  bool checksum = false;  ///< one flipped bit in a packet's data (bad checksum)
  bool drop = false;      ///< one non-zero data byte of a packet left out
  uint32_t fault_limit = 0;
  uint32_t stall_every_ms = 0;  ///< output stops for stall_ms every stall_every_ms (0 = off)
  uint32_t stall_ms = 0;
  uint32_t reply_delay_ms = 0;  ///< every command reply comes this late (<= 500 ms)
  bool v3_firmware = false;     ///< answers as a 3-Space 3.0 device instead
  /// A sensor that never answers: the pty is there and takes bytes, but every byte is read
  /// and thrown away (counted in Stats::ignored_bytes), no command is executed, no reply and
  /// no stream packet goes out (a stream already running is held, like a stall; replies not
  /// yet sent are lost). Turned off with set_faults, the sensor answers again.
  bool mute = false;
};

struct Config {
  int sensors = 3;                     ///< 1..32 pseudo-terminals
  sim::GloveConfig glove;              ///< motion, seed, hand, noise
  uint32_t first_serial = 0x12345678;  ///< sensor i: first_serial + i
  std::string firmware = "01Jan2016E00";
  std::string hardware = "TSS-USB";  ///< padded with spaces to 32
  std::string link_dir;              ///< if set: symlinks link_dir/imu0, imu1, ...
  uint32_t clock_start_us = 0;       ///< preload the µs clocks (e.g. near 0xFFFFFFFF)
  double accel_sign = 1.0;           ///< +1: +1 g up at rest (specific force); -1: gravity
  uint32_t reset_silence_ms = 2000;  ///< silence after 0xE2 software reset
  Faults faults;
};

/// Counts per sensor (cumulative since creation).
struct Stats {
  uint64_t commands = 0;         ///< well-formed commands executed
  uint64_t bad_commands = 0;     ///< start bytes whose packet failed the checksum
  uint64_t packets = 0;          ///< stream packets handed to the pty (faulty ones included)
  uint64_t session_packets = 0;  ///< ... since the last start-streaming command
  uint64_t garbage_bursts = 0, garbage_bytes = 0;
  uint64_t checksum_faults = 0;
  uint64_t drop_faults = 0;
  uint64_t stalls = 0;
  uint64_t overflow_drops = 0;  ///< packets not written because nobody read the pty
  uint64_t starts = 0;          ///< start-streaming commands
  uint64_t ignored_bytes = 0;   ///< host bytes read and thrown away while mute
  bool streaming = false;
  bool plugged = true;
};

/// Raw counts per unit for 0x40..0x43 (documented; the driver must be told them).
inline constexpr double kRawPerRadS = 939.65;  ///< 16.4 LSB per deg/s
inline constexpr double kRawPerG = 8192.0;
inline constexpr double kRawPerGauss = 1090.0;

class Emulator {
 public:
  explicit Emulator(Config config);
  ~Emulator();
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  /// Creates the pseudo-terminals and starts the emulator thread. Throws std::runtime_error.
  void start();
  void stop();

  int sensor_count() const { return static_cast<int>(sensors_.size()); }
  /// The current slave path (/dev/pts/N); "" while unplugged.
  std::string slave_path(int sensor) const;
  /// link_dir/imuN, or "" without link_dir.
  std::string link_path(int sensor) const;
  uint32_t serial(int sensor) const { return cfg_.first_serial + static_cast<uint32_t>(sensor); }
  /// Which glove IMU a sensor carries (0 palm, 1 index proximal, 2 index intermediate).
  static int imu_of(int sensor) { return sensor % sim::kImuCount; }

  /// Unplug: the pty goes away (the host sees a hang-up), the symlink is removed.
  void unplug(int sensor);
  /// Replug: a new pty (possibly another /dev/pts number), the symlink points at it; the
  /// sensor powers up with its committed settings, not streaming, clock at 0.
  void replug(int sensor);
  void set_faults(int sensor, const Faults& faults);
  /// Holds stream output (no packets are generated) without the host knowing; for tests
  /// that compare counts at a quiet moment.
  void pause_stream(int sensor, bool paused);
  Stats stats(int sensor) const;
  /// Benchmarks: record the host time (ns) at which each stream packet is written.
  void record_writes(bool on);
  /// Write time of the n-th stream packet (1-based, Stats::packets numbering); 0 if unknown.
  int64_t write_time_ns(int sensor, uint64_t n) const;

  /// Host monotonic time (ns) at which the glove model's time is 0.
  int64_t epoch_ns() const { return epoch_ns_; }
  double model_time_s(int64_t host_ns) const;
  /// The glove's truth at a host monotonic time.
  sim::GloveTruth truth_at_host_ns(int64_t host_ns) const;

 private:
  struct Sensor;
  void thread_main();
  void open_pty(Sensor& s);
  void close_pty(Sensor& s);
  void power_on(Sensor& s, int64_t now);
  void on_input(Sensor& s, int64_t now);
  void parse(Sensor& s, int64_t now);
  struct Answer;
  void execute(Sensor& s, uint8_t start, uint8_t cmd, const uint8_t* args, int64_t now);
  // The command groups execute hands a command to; each returns false for one not its own.
  bool identity_command(Sensor& s, uint8_t cmd, const uint8_t* args, Answer& out);
  bool streaming_command(Sensor& s, uint8_t start, uint8_t cmd, const uint8_t* args, int64_t now,
                         Answer& out);
  bool configuration_command(Sensor& s, uint8_t cmd, const uint8_t* args, int64_t now, Answer& out);
  bool system_command(Sensor& s, uint8_t cmd, const uint8_t* args, int64_t now, Answer& out);
  void answer_as_v3(Sensor& s, uint8_t cmd, int64_t now);
  void respond(Sensor& s, uint8_t start, uint8_t cmd, Answer& answer, int64_t now);
  void emit_due(Sensor& s, int64_t now);
  void reply(Sensor& s, std::vector<uint8_t> bytes, int64_t now);
  void flush_tx(Sensor& s);
  std::vector<uint8_t> command_data(Sensor& s, uint8_t cmd, int64_t at_ns, bool* ok);
  uint32_t clock_us(const Sensor& s, int64_t at_ns) const;
  void wake();

  Config cfg_;
  int64_t epoch_ns_ = 0;
  mutable std::mutex mu_;
  std::unique_ptr<sim::GloveModel> model_;
  std::vector<std::unique_ptr<Sensor>> sensors_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  int wake_fd_ = -1;
  bool record_writes_ = false;
};

}  // namespace steadyhand::yost_emu
