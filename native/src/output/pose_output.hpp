// A pose output: its own thread reads both hands at a fixed rate, encodes them (vmc:// or
// osc://) and sends them as UDP datagrams. It only reads published snapshots (wait-free), so
// it never blocks the driver threads or the readers; its socket is non-blocking, so a full
// send buffer is a counted send error, never a stall. Ticks are scheduled at start + n/rate;
// a tick the thread wakes too late for is skipped and counted, never sent in a burst.
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "base/log.hpp"
#include "base/udp_socket.hpp"
#include "output/frame_encoder.hpp"
#include "output/output_config.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand::output {

/// Reads one hand's pose, in the tracker's convention (any thread, never blocks).
using HandReader = std::function<void(sh_hand, sh_hand_pose&)>;

class PoseOutput {
 public:
  /// Opens the socket and starts the thread. Throws Error(SH_ERROR_DEVICE) if the socket
  /// cannot be opened. `read` and `logger` must outlive the output.
  PoseOutput(sh_output_id id, OutputConfig config, sh_convention convention, HandReader read,
             const Logger& logger);
  /// Stops and joins the thread (within one tick).
  ~PoseOutput();
  PoseOutput(const PoseOutput&) = delete;
  PoseOutput& operator=(const PoseOutput&) = delete;

  sh_output_id id() const { return id_; }
  /// Any thread.
  void status(sh_output_status& out) const;

 private:
  void run();
  void tick(uint64_t n);
  void record_error(const std::string& message);

  const sh_output_id id_;
  const OutputConfig config_;
  const sh_convention convention_;
  const HandReader read_;
  const Logger& logger_;
  net::UdpSocket socket_;
  FrameEncoder encoder_;
  OutputFrame frame_;
  std::array<osc::Writer, kMaxPackets> packets_;
  int64_t start_mono_ns_ = 0;
  int64_t start_unix_ns_ = 0;

  std::atomic<uint64_t> ticks_{0};
  std::atomic<uint64_t> missed_ticks_{0};
  std::atomic<uint64_t> messages_{0};
  std::atomic<uint64_t> datagrams_{0};
  std::atomic<uint64_t> bytes_{0};
  std::atomic<uint64_t> send_errors_{0};
  std::atomic<int64_t> last_send_ns_{0};
  mutable std::mutex error_mu_;
  std::string last_error_;  ///< error_mu_
  sh_result last_result_ = SH_OK;

  std::mutex stop_mu_;
  std::condition_variable stop_cv_;
  bool stop_ = false;  ///< stop_mu_
  std::thread thread_;
};

}  // namespace steadyhand::output
