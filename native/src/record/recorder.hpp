// The tracker's recorder: driver threads hand it encoded records (a memcpy under a short
// lock, never disk I/O); a writer thread appends them to the file. Flush and fsync policy,
// drops and errors: docs/recording.md.
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "record/format.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand::record {

class Recorder {
 public:
  /// Bound of the queue between the driver threads and the writer (bytes not yet written).
  static constexpr size_t kQueueLimit = 16u << 20;
  /// The writer hands queued records to the OS at least this often ...
  static constexpr int64_t kWriteIntervalNs = 50'000'000;
  /// ... and forces them to the disk (fdatasync) at least this often, and at stop.
  static constexpr int64_t kSyncIntervalNs = 1'000'000'000;

  /// Called on the writer thread when writing fails (the recording has stopped).
  using ErrorFn = std::function<void(sh_result code, const std::string& message)>;

  Recorder() = default;
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Opens (creates or truncates) the file and writes the preamble. Throws Error(SH_ERROR_IO)
  /// naming the path and the OS error. Not active yet: see activate().
  void open(const std::string& path, ErrorFn on_error);
  /// Queues the leading records and starts accepting samples (call under the caller's lock
  /// that orders it with channel registration).
  void activate(const std::vector<uint8_t>& leading_records);
  /// Writes the end record, drains, fsyncs, closes, joins the writer. Idempotent. The
  /// status keeps the last recording's figures.
  void stop(const std::vector<uint8_t>& end_payload);
  /// True between activate() and stop() or a write failure. Any thread, wait-free.
  bool active() const { return active_.load(std::memory_order_acquire); }
  bool open_or_active() const;

  /// Any thread: queue one framed record. Sample records count toward the source's samples
  /// (source_index >= 0) and are dropped (and counted) when the queue is full.
  void submit(uint16_t type, const void* payload, size_t size, int source_index = -1);

  void status(sh_recording_status& out) const;
  uint64_t source_samples(int source_index) const;

 private:
  void writer_main();
  /// Writes a batch of whole records; false on failure (message set, file cut back to the
  /// last complete record).
  bool write_batch(const std::vector<uint8_t>& batch);

  mutable std::mutex mu_;  // queue_, state strings
  std::condition_variable cv_;
  std::vector<uint8_t> queue_;
  bool stopping_ = false;
  std::atomic<bool> active_{false};
  std::thread writer_;
  int fd_ = -1;
  ErrorFn on_error_;

  // Status (mu_ for strings and state; counters atomic).
  sh_recording_state state_ = SH_RECORDING_IDLE;
  sh_result error_ = SH_OK;
  std::string path_, last_error_;
  int64_t started_ns_ = 0;
  std::atomic<uint64_t> records_{0}, samples_{0}, dropped_{0}, bytes_{0};
  std::array<std::atomic<uint64_t>, SH_MAX_SOURCES> per_source_{};
};

}  // namespace steadyhand::record
