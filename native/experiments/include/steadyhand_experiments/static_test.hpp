// The paper's static test (§4.1, Figs. 11 and 12): the sensors lie still for N minutes; the
// orientation of every IMU is recorded with correction off and on, side by side, and the drift
// (the angle turned since the start) is reported per segment. One piece of code for the
// `steadyhand static-test` command, the demo and the tests. Public C API only.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "steadyhand/steadyhand.h"
#include "steadyhand_experiments/static_plot_layout.hpp"

namespace steadyhand::experiments {

struct StaticTestOptions {
  double duration_s = 300.0;     ///< length of the test (sample time)
  double record_period_s = 1.0;  ///< one row per channel and mode this often
  double settle_s = 3.0;         ///< after a channel's first valid sample: drift reference
};

/// One time series: one IMU channel (segment) in one filter mode.
struct StaticSeries {
  std::string segment;  ///< "palm", "index_proximal", ... or the channel's name if unbound
  sh_filter_mode mode = SH_FILTER_MODE_OFF;
  std::vector<double> t_s;              ///< since the test's first sample
  std::vector<std::array<float, 4>> q;  ///< x, y, z, w
  std::vector<double> drift_deg;        ///< angle from the orientation at the reference
  std::vector<double> error_deg;        ///< to the ground truth (NaN when unknown)
};

const char* mode_name(sh_filter_mode mode);  ///< "OFF", "PAPER", "IMPROVED"

/// Observes running trackers. `primary` gives its own mode (channel state `orientation`) and
/// mode OFF (`orientation_uncorrected`, run alongside). `second` (may be NULL) is another
/// tracker on the same data in another mode (IMPROVED when primary is PAPER); only its
/// `orientation` is recorded. Its IMU channels are matched to the primary's in order.
class StaticTest {
 public:
  StaticTest(const sh_tracker* primary, sh_filter_mode primary_mode, const sh_tracker* second,
             sh_filter_mode second_mode, const StaticTestOptions& options);

  /// Reads every IMU channel's state and records what is due. Call it often (every frame,
  /// or in a loop). Returns false once the test is over: the duration is reached or every
  /// source has finished or failed.
  bool poll();
  bool done() const { return done_; }
  double elapsed_s() const { return elapsed_s_; }
  const StaticTestOptions& options() const { return options_; }
  const std::vector<StaticSeries>& series() const { return series_; }
  /// Index of the series of `segment` in `mode`, or -1.
  int find(const std::string& segment, sh_filter_mode mode) const;

  /// CSV: "t_s,segment,mode,qx,qy,qz,qw,drift_deg,error_deg" (error empty when unknown).
  bool write_csv(const std::string& path, std::string* error) const;
  /// PNG in the style of Figs. 11/12: a row per segment, a column per mode, the quaternion
  /// components over time.
  bool write_png(const std::string& path, int width, int height, std::string* error) const;
  /// What write_png lays out at that size: rows, columns, final drifts, time span.
  StaticPlotInput plot_input(int width, int height) const;
  /// One line per series: final drift and (if known) error, degrees.
  std::string summary() const;

 private:
  struct Tracked {
    const sh_tracker* tracker;
    sh_channel_id channel;
    int series_mode[2];  ///< series index for orientation, orientation_uncorrected (-1: none)
    bool started = false;
    int64_t first_ns = 0;
    double next_t = 0;
    double last_t = 0;  ///< time of its last sample seen, s since its tracker's first
    bool have_ref[2] = {false, false};
    std::array<float, 4> ref[2];
  };
  void discover();
  const sh_tracker* primary_;
  const sh_tracker* second_;
  sh_filter_mode primary_mode_, second_mode_;
  StaticTestOptions options_;
  std::vector<Tracked> tracked_;
  std::vector<StaticSeries> series_;
  std::vector<std::pair<const sh_tracker*, sh_source_id>> sources_;
  bool have_t0_[2] = {false, false};
  double elapsed_k_[2] = {0, 0};
  int64_t t0_ns_[2] = {0, 0};
  double elapsed_s_ = 0;
  bool done_ = false;
  uint32_t known_channels_[2] = {0, 0};
  uint64_t polls_ = 0;
  bool finishing_ = false;
};

/// Owns the trackers of a static test opened from URIs: one in PAPER mode (with OFF alongside)
/// and, when `with_improved` and every URI can be opened twice (sim:, replay:), a second one
/// in IMPROVED mode on the same data.
class StaticTestSession {
 public:
  StaticTestSession() = default;
  ~StaticTestSession();
  StaticTestSession(const StaticTestSession&) = delete;
  StaticTestSession& operator=(const StaticTestSession&) = delete;

  /// Creates and starts the trackers. On failure returns false with a message.
  bool open(const std::vector<std::string>& uris, bool with_improved,
            const StaticTestOptions& options, std::string* error);
  StaticTest* test() { return test_.get(); }
  bool has_improved() const { return trackers_[1] != nullptr; }
  /// Steps every stepped source (replay:FILE?speed=step) of each tracker by one sample, so
  /// that the next StaticTest::poll sees it; false when there is none left to step.
  bool step();

 private:
  sh_tracker* trackers_[2] = {nullptr, nullptr};
  std::vector<std::pair<sh_tracker*, sh_source_id>> stepped_;
  std::unique_ptr<StaticTest> test_;
};

/// True if a URI can be opened by two trackers at once (simulated or recorded data).
bool uri_is_reproducible(const std::string& uri);

}  // namespace steadyhand::experiments
