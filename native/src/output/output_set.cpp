#include "output/output_set.hpp"

#include <algorithm>

#include "base/error.hpp"

namespace steadyhand::output {

OutputSet::OutputSet(sh_convention convention, HandReader read, const Logger& logger)
    : convention_(convention), read_(std::move(read)), logger_(logger) {}

OutputSet::~OutputSet() {
  std::vector<std::unique_ptr<PoseOutput>> outputs;
  {
    std::lock_guard<std::mutex> lock(mu_);
    outputs.swap(outputs_);
  }
  outputs.clear();  // joins, outside the lock
}

sh_output_id OutputSet::add(const std::string& uri) {
  OutputConfig config = parse_output_uri(uri);
  std::lock_guard<std::mutex> lock(mu_);
  if (outputs_.size() >= SH_MAX_OUTPUTS) {
    throw Error(SH_ERROR_LIMIT,
                "too many pose outputs (at most " + std::to_string(SH_MAX_OUTPUTS) + ")");
  }
  const sh_output_id id = next_id_;
  outputs_.push_back(
      std::make_unique<PoseOutput>(id, std::move(config), convention_, read_, logger_));
  ++next_id_;
  logger_.log(SH_LOG_INFO, "output " + std::to_string(id) + ": sending to '" + uri + "'");
  return id;
}

void OutputSet::remove(sh_output_id id) {
  std::unique_ptr<PoseOutput> gone;
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = std::find_if(outputs_.begin(), outputs_.end(),
                           [id](const std::unique_ptr<PoseOutput>& o) { return o->id() == id; });
    if (it == outputs_.end()) throw Error(SH_ERROR_NOT_FOUND, "no output " + std::to_string(id));
    gone = std::move(*it);
    outputs_.erase(it);
  }
  gone.reset();  // joins, outside the lock
}

void OutputSet::status(sh_output_id id, sh_output_status& out) const {
  std::lock_guard<std::mutex> lock(mu_);
  for (const auto& o : outputs_) {
    if (o->id() == id) {
      o->status(out);
      return;
    }
  }
  throw Error(SH_ERROR_NOT_FOUND, "no output " + std::to_string(id));
}

size_t OutputSet::size() const {
  std::lock_guard<std::mutex> lock(mu_);
  return outputs_.size();
}

}  // namespace steadyhand::output
