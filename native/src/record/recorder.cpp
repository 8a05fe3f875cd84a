#include "record/recorder.hpp"

#include <cerrno>
#include <cstring>

#include "base/clock.hpp"
#include "base/error.hpp"
#include "base/os_file.hpp"
#include "base/thread_name.hpp"

namespace steadyhand::record {

Recorder::~Recorder() { stop({}); }

bool Recorder::open_or_active() const {
  std::lock_guard<std::mutex> lock(mu_);
  return fd_ >= 0;
}

void Recorder::open(const std::string& path, ErrorFn on_error) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (fd_ >= 0)
      throw Error(SH_ERROR_INVALID_STATE, "a recording is already running ('" + path_ + "')");
  }
  int fd = os::create_for_write(path);
  if (fd < 0) {
    throw Error(SH_ERROR_IO, "cannot create recording '" + path + "': " + std::strerror(errno));
  }
  uint8_t pre[kPreambleSize];
  encode_preamble(pre);
  long w = os::write_some(fd, pre, sizeof(pre));
  if (w != static_cast<long>(sizeof(pre))) {
    std::string why = w < 0 ? std::strerror(errno) : "short write";
    os::close_fd(fd);
    throw Error(SH_ERROR_IO, "cannot write recording '" + path + "': " + why);
  }
  std::lock_guard<std::mutex> lock(mu_);
  fd_ = fd;
  on_error_ = std::move(on_error);
  path_ = path;
  last_error_.clear();
  error_ = SH_OK;
  state_ = SH_RECORDING_ACTIVE;
  started_ns_ = monotonic_ns();
  stopping_ = false;
  queue_.clear();
  queue_.reserve(1u << 20);
  records_ = 0;
  samples_ = 0;
  dropped_ = 0;
  bytes_ = sizeof(pre);
  for (auto& c : per_source_) c.store(0);
  writer_ = std::thread([this] { writer_main(); });
  set_thread_name(writer_, "sh-recorder");
}

void Recorder::activate(const std::vector<uint8_t>& leading) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    queue_.insert(queue_.end(), leading.begin(), leading.end());
    active_.store(true, std::memory_order_release);
  }
  cv_.notify_one();
}

void Recorder::submit(uint16_t type, const void* payload, size_t size, int source_index) {
  if (!active()) return;
  uint8_t frame[kRecordHeaderSize + kMaxSamplePayload];
  const bool sample = source_index >= 0;
  std::vector<uint8_t> big;
  uint8_t* f = frame;
  if (kRecordHeaderSize + size > sizeof(frame)) {
    big.resize(kRecordHeaderSize + size);
    f = big.data();
  }
  size_t n = frame_record(f, type, payload, size);  // CRC outside the lock
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!active_.load(std::memory_order_relaxed)) return;
    if (sample && queue_.size() + n > kQueueLimit) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    queue_.insert(queue_.end(), f, f + n);
  }
  if (sample) {
    samples_.fetch_add(1, std::memory_order_relaxed);
    if (source_index < SH_MAX_SOURCES) {
      per_source_[static_cast<size_t>(source_index)].fetch_add(1, std::memory_order_relaxed);
    }
  }
  // The writer wakes on its own every kWriteIntervalNs; samples do not notify (cheap).
}

namespace {
/// The size of the whole records at the start of a buffer of records, up to `limit` bytes,
/// and how many they are.
size_t complete_prefix(const std::vector<uint8_t>& b, size_t limit, uint64_t& count) {
  size_t i = 0;
  count = 0;
  while (i + kRecordHeaderSize <= b.size()) {
    size_t n = kRecordHeaderSize + get_u32(&b[i + 4]);
    if (i + n > limit) break;
    i += n;
    ++count;
  }
  return i;
}
}  // namespace

bool Recorder::write_batch(const std::vector<uint8_t>& batch) {
  size_t done = 0;
  while (done < batch.size()) {
    long w = os::write_some(fd_, batch.data() + done, batch.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      int e = w < 0 ? errno : ENOSPC;
      // Keep every complete record that reached the file; cut a partly written one off so
      // that the file ends on a record boundary (the reader would skip it anyway).
      uint64_t kept = 0;
      size_t whole = complete_prefix(batch, done, kept);
      uint64_t good = bytes_.load() + whole;
      if (!os::truncate_to(fd_, good)) {
        // Nothing more to do: the reader reports the torn tail.
      }
      bytes_.store(good);
      records_.fetch_add(kept);
      std::lock_guard<std::mutex> lock(mu_);
      error_ = SH_ERROR_IO;
      last_error_ = "writing recording '" + path_ + "' failed after " + std::to_string(good) +
                    " bytes: " + std::strerror(e) +
                    "; the recording stopped, everything before is kept";
      return false;
    }
    done += static_cast<size_t>(w);
  }
  uint64_t count = 0;
  complete_prefix(batch, batch.size(), count);
  bytes_.fetch_add(batch.size());
  records_.fetch_add(count);
  return true;
}

void Recorder::writer_main() {
  std::vector<uint8_t> batch;
  batch.reserve(1u << 20);
  int64_t last_sync = monotonic_ns();
  bool failed = false;
  for (;;) {
    bool stopping;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait_for(lock, std::chrono::nanoseconds(kWriteIntervalNs), [this] { return stopping_; });
      stopping = stopping_;
      batch.swap(queue_);
    }
    if (!batch.empty() && !failed) {
      // One write per batch of whole records; on failure, back to the last complete one.
      if (!write_batch(batch)) failed = true;
    }
    batch.clear();
    if (failed) {
      active_.store(false, std::memory_order_release);
      std::string msg;
      {
        std::lock_guard<std::mutex> lock(mu_);
        state_ = SH_RECORDING_FAILED;
        msg = last_error_;
        queue_.clear();
      }
      os::sync_data(fd_);
      if (on_error_) on_error_(SH_ERROR_IO, msg);
      // Wait for stop (the tracker keeps running; only the recording ended).
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [this] { return stopping_; });
      return;
    }
    int64_t now = monotonic_ns();
    if (stopping || now - last_sync >= kSyncIntervalNs) {
      os::sync_data(fd_);
      last_sync = now;
    }
    if (stopping) return;
  }
}

void Recorder::stop(const std::vector<uint8_t>& end_payload) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (fd_ < 0) return;
    if (active_.load() && !end_payload.empty()) {
      append_record(queue_, kEnd, end_payload.data(), end_payload.size());
    }
    active_.store(false, std::memory_order_release);
    stopping_ = true;
  }
  cv_.notify_all();
  if (writer_.joinable()) writer_.join();
  std::lock_guard<std::mutex> lock(mu_);
  os::close_fd(fd_);
  fd_ = -1;
  if (state_ == SH_RECORDING_ACTIVE) state_ = SH_RECORDING_IDLE;
}

void Recorder::status(sh_recording_status& s) const {
  std::lock_guard<std::mutex> lock(mu_);
  s.state = state_;
  s.error = error_;
  s.records = records_.load();
  s.samples = samples_.load();
  s.dropped_samples = dropped_.load();
  s.bytes_written = bytes_.load();
  s.started_ns = started_ns_;
  std::snprintf(s.path, sizeof(s.path), "%s", path_.c_str());
  std::snprintf(s.last_error, sizeof(s.last_error), "%s", last_error_.c_str());
}

uint64_t Recorder::source_samples(int source_index) const {
  if (source_index < 0 || source_index >= SH_MAX_SOURCES) return 0;
  return per_source_[static_cast<size_t>(source_index)].load(std::memory_order_relaxed);
}

}  // namespace steadyhand::record
