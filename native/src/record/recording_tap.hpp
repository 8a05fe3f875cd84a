// The recording as a sample tap (base/sample_tap.hpp): attached to a tracker by the C API, it
// turns what the tap sees into records — the session, sources, channels and calibration as
// JSON, every raw sample encoded — and hands them to the recorder's writer thread. Format:
// docs/recording.md.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "base/sample_tap.hpp"
#include "record/recorder.hpp"

namespace steadyhand::record {

class RecordingTap final : public SampleTap {
 public:
  /// `on_error` runs on the writer thread when writing fails (the recording has stopped).
  explicit RecordingTap(Recorder::ErrorFn on_error) : on_error_(std::move(on_error)) {}
  ~RecordingTap() override { stop(); }
  RecordingTap(const RecordingTap&) = delete;
  RecordingTap& operator=(const RecordingTap&) = delete;

  /// Validates the metadata (a JSON object or empty: SH_ERROR_INVALID_ARGUMENT), refuses while
  /// a recording runs (SH_ERROR_INVALID_STATE), opens the file (SH_ERROR_IO naming it). Not
  /// recording yet: see begin(). One configuring thread at a time.
  void open(const std::string& path, const std::string& metadata_json);
  /// Writes the leading records from `state` and starts recording. Call it where the tracker
  /// describes its state (Tracker::describe), which orders it with channel registration.
  void begin(const TapState& state);
  /// Writes the end record, drains, fsyncs and closes. Idempotent.
  void stop();
  void status(sh_recording_status& out) const { recorder_.status(out); }
  uint64_t source_samples(int source_index) const { return recorder_.source_samples(source_index); }

  // SampleTap
  bool active() const override { return recorder_.active(); }
  void imu(int source_index, sh_channel_id channel, int64_t arrival_ns,
           const ImuSample& sample) override;
  void position(int source_index, sh_channel_id channel, int64_t arrival_ns,
                const PositionSample& sample) override;
  void source_changed(const TapSource& source) override;
  void channel_changed(const TapChannel& channel) override;
  void calibration_changed(const TapCalibration& calibration) override;

 private:
  void submit_json(uint16_t type, const nlohmann::json& j);

  Recorder::ErrorFn on_error_;
  Recorder recorder_;
  nlohmann::json metadata_;  ///< between open() and begin()
};

/// The JSON of each metadata record (docs/recording.md).
nlohmann::json session_json(const TapSession& session, const nlohmann::json& metadata);
nlohmann::json source_json(const TapSource& source);
nlohmann::json channel_json(const TapChannel& channel);
nlohmann::json calibration_json(const TapCalibration& calibration);

}  // namespace steadyhand::record
