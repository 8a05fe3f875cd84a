#include "source_panel.hpp"

#include <cstdio>
#include <cstring>

#include <imgui.h>

namespace demo {
namespace {

/// The segment picker's entries: the bindable segments by their URI names.
const std::vector<sh_segment>& picker_segments() {
  static const std::vector<sh_segment> v = [] {
    std::vector<sh_segment> s;
    for (int i = 0; i < SH_SEGMENT_COUNT; ++i) s.push_back(static_cast<sh_segment>(i));
    return s;
  }();
  return v;
}

int palm_index() {
  const auto& s = picker_segments();
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == SH_SEGMENT_PALM) return static_cast<int>(i);
  }
  return 0;
}

const char* segment_label(int i) {
  const char* n = sh_segment_name(picker_segments()[static_cast<size_t>(i)]);
  return n ? n : "?";
}

/// A segment combo (width in pixels); true when changed.
bool segment_combo(const char* id, int* index, float width) {
  ImGui::SetNextItemWidth(width);
  return ImGui::Combo(
      id, index,
      [](void*, int i, const char** out) {
        *out = segment_label(i);
        return true;
      },
      nullptr, static_cast<int>(picker_segments().size()));
}

const ImVec4 kErrorColour(1.0f, 0.5f, 0.4f, 1.0f);

}  // namespace

SourcePanel::SourcePanel(const std::string& out_dir) {
  port_segment_ = palm_index();
  std::snprintf(record_path_, sizeof record_path_, "%s/session.shrec", out_dir.c_str());
  refresh_ports();
}

void SourcePanel::result(const char* what, sh_result r) {
  message_is_error_ = SH_FAILED(r);
  message_ = message_is_error_ ? std::string(what) + ": " + sh_result_string(r) + ": " +
                                     sh_get_last_error_message()
                               : std::string(what) + ": done";
}

void SourcePanel::add(Tracking& t, const std::string& uri) {
  std::string e;
  message_is_error_ = !t.add_source(uri, &e);
  message_ = message_is_error_ ? e : "added " + uri;
}

void SourcePanel::refresh_ports() {
  last_refresh_ = std::chrono::steady_clock::now();
  uint32_t n = 0;
  std::vector<sh_serial_port_info> info(16);
  for (int attempt = 0; attempt < 2; ++attempt) {
    for (auto& p : info) {
      p = sh_serial_port_info{};
      p.struct_size = sizeof p;
    }
    sh_result r = sh_enumerate_serial_ports(static_cast<uint32_t>(info.size()), &n, info.data());
    if (r == SH_ERROR_SIZE_INSUFFICIENT && attempt == 0) {
      info.resize(n);
      continue;
    }
    if (SH_FAILED(r)) {
      ports_error_ =
          std::string("serial ports: ") + sh_result_string(r) + ": " + sh_get_last_error_message();
      return;
    }
    break;
  }
  ports_error_.clear();
  std::vector<Port> found;
  for (uint32_t i = 0; i < n && i < info.size(); ++i) {
    Port p;
    p.path = info[i].path;
    p.description = info[i].description;
    p.serial = info[i].serial_number;
    p.yost = (info[i].flags & SH_SERIAL_PORT_YOST) != 0;
    p.yost_v3 = (info[i].flags & SH_SERIAL_PORT_YOST_V3) != 0;
    p.usb = (info[i].flags & SH_SERIAL_PORT_USB) != 0;
    p.vid = info[i].usb_vid;
    p.pid = info[i].usb_pid;
    p.segment = palm_index();
    for (const auto& old : ports_) {
      if (old.path == p.path) p.segment = old.segment;  // keep the user's choice
    }
    found.push_back(p);
  }
  ports_ = found;
}

void SourcePanel::draw_ports(Tracking& t, LayoutReport& report) {
  ImGui::Text("Serial ports: %zu found", ports_.size());
  ImGui::SameLine();
  if (ImGui::SmallButton("refresh")) refresh_ports();
  if (!ports_error_.empty()) ImGui::TextColored(kErrorColour, "%s", ports_error_.c_str());
  std::string hand = t.hand() == SH_HAND_LEFT ? "&hand=left" : "";
  for (size_t i = 0; i < ports_.size(); ++i) {
    Port& p = ports_[i];
    ImGui::PushID(static_cast<int>(i));
    if (p.yost_v3)
      ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.3f, 1), "YOST 3.0 (not supported)");
    else if (p.yost)
      ImGui::TextColored(ImVec4(0.4f, 0.9f, 0.5f, 1), "YOST");
    else
      ImGui::TextDisabled("port");
    ImGui::SameLine();
    ImGui::Text("%s", p.path.c_str());
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip("%s%s%s  usb %04x:%04x", p.description.c_str(),
                        p.serial.empty() ? "" : "  serial ", p.serial.c_str(), p.vid, p.pid);
    }
    ImGui::SameLine();
    segment_combo("##segment", &p.segment, 120);
    report.widget(("segment " + p.path).c_str());
    ImGui::SameLine();
    if (ImGui::Button("connect")) {
      add(t, "yost:" + p.path + "?segment=" + segment_label(p.segment) + hand);
    }
    report.widget(("connect " + p.path).c_str());
    ImGui::PopID();
  }
  // A path typed in: pseudo-terminals (emulators) are never enumerated.
  ImGui::TextUnformatted("port path");
  ImGui::SameLine(90);
  ImGui::SetNextItemWidth(150);
  ImGui::InputTextWithHint("##port path", "/dev/pts/N", port_path_, sizeof port_path_);
  report.widget("port path");
  ImGui::SameLine();
  segment_combo("##path segment", &port_segment_, 120);
  report.widget("segment");
  ImGui::SameLine();
  if (ImGui::Button("connect##path")) {
    if (port_path_[0] == '\0') {
      message_is_error_ = true;
      message_ = "port path: type a device path first";
    } else {
      add(t, std::string("yost:") + port_path_ + "?segment=" + segment_label(port_segment_) + hand);
    }
  }
  report.widget("connect");
}

void SourcePanel::draw_network_and_files(Tracking& t, LayoutReport& report) {
  ImGui::TextUnformatted("NatNet");
  ImGui::SameLine(90);
  ImGui::SetNextItemWidth(150);
  ImGui::InputTextWithHint("##natnet server", "server address", natnet_, sizeof natnet_);
  report.widget("natnet server");
  ImGui::SameLine();
  if (ImGui::Button("connect##natnet")) {
    std::string s = natnet_;
    std::string uri = s.rfind("natnet://", 0) == 0 ? s : "natnet://" + s;
    if (t.hand() == SH_HAND_LEFT)
      uri += (uri.find('?') == std::string::npos ? "?" : "&") + std::string("hand=left");
    add(t, uri);
  }
  report.widget("natnet connect");

  ImGui::TextUnformatted("replay");
  ImGui::SameLine(90);
  ImGui::SetNextItemWidth(150);
  ImGui::InputTextWithHint("##recording path", "session.shrec", replay_path_, sizeof replay_path_);
  report.widget("recording path");
  ImGui::SameLine();
  if (ImGui::Button("open recording")) add(t, std::string("replay:") + replay_path_);
  report.widget("open recording");

  const RecordingRow& rec = t.recording();
  ImGui::TextUnformatted("record to");
  ImGui::SameLine(90);
  ImGui::SetNextItemWidth(150);
  ImGui::InputText("##record path", record_path_, sizeof record_path_);
  report.widget("record path");
  ImGui::SameLine();
  if (ImGui::Button(rec.active ? "stop##record" : "record##record")) {
    if (rec.active || rec.failed)
      result("stop recording", sh_tracker_stop_recording(t.tracker()));
    else
      result("record", sh_tracker_start_recording(t.tracker(), record_path_, nullptr));
  }
  report.widget("record");
  if (rec.active) {
    ImGui::Text("recording %s: %llu samples", rec.path.c_str(),
                static_cast<unsigned long long>(rec.samples));
  } else if (rec.failed) {
    ImGui::TextColored(kErrorColour, "recording failed: %s", rec.last_error.c_str());
  } else if (!rec.path.empty()) {
    ImGui::TextDisabled("recorded %s: %llu samples", rec.path.c_str(),
                        static_cast<unsigned long long>(rec.samples));
  }
}

void SourcePanel::draw_sources(Tracking& t) {
  // One line per source, as the layout JSON's "sources" says it.
  sh_source_id remove = SH_INVALID_ID;
  for (const SourceRow& s : t.source_rows()) {
    ImGui::PushID(static_cast<int>(s.id));
    if (ImGui::SmallButton("x")) remove = s.id;
    ImGui::SameLine();
    // Long URIs shortened here (the whole one in the tooltip).
    std::string uri = s.uri.size() > 28 ? s.uri.substr(0, 25) + "..." : s.uri;
    ImGui::Text("%s  %s %.0f Hz %llu samples %llu errors", uri.c_str(), s.state.c_str(), s.rate_hz,
                static_cast<unsigned long long>(s.samples),
                static_cast<unsigned long long>(s.errors));
    bool hovered = ImGui::IsItemHovered();
    if (!s.last_error.empty()) {
      ImGui::SameLine();
      ImGui::TextColored(kErrorColour, "%s", s.last_error.c_str());
      hovered = hovered || ImGui::IsItemHovered();
    }
    if (hovered) ImGui::SetTooltip("%s\n%s", s.uri.c_str(), s.last_error.c_str());
    ImGui::PopID();
  }
  if (t.source_rows().empty()) ImGui::TextDisabled("no sources: connect one above");
  if (remove != SH_INVALID_ID) {
    std::string e;
    message_is_error_ = !t.remove_source(remove, &e);
    message_ = message_is_error_ ? e : "source removed";
  }
}

void SourcePanel::draw_calibration(Tracking& t, LayoutReport& report) {
  if (ImGui::Button("tare (flat hand)"))
    result("tare", sh_tracker_calibrate_flat_hand(t.tracker(), t.hand(), 1));
  report.widget("tare");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("hold the hand flat, palm down, pointing forward");
  ImGui::SameLine();
  if (ImGui::Button("align heading (rigid body)"))
    result("align heading", sh_tracker_align_heading_to_rigid_body(t.tracker(), t.hand()));
  report.widget("align heading");
  ImGui::SameLine();
  if (ImGui::Button("reset heading"))
    result("reset heading", sh_tracker_set_heading_alignment(t.tracker(), 0.0f));
}

void SourcePanel::draw(Tracking& t, const PanelPlace& place, LayoutReport& report) {
  if (std::chrono::steady_clock::now() - last_refresh_ > std::chrono::seconds(3)) refresh_ports();
  place_next_window(place);
  ImGui::Begin("Sources");
  draw_ports(t, report);
  draw_network_and_files(t, report);
  ImGui::Separator();
  draw_sources(t);
  ImGui::Separator();
  draw_calibration(t, report);
  if (!message_.empty()) {
    if (message_is_error_)
      ImGui::TextColored(kErrorColour, "%s", message_.c_str());
    else
      ImGui::TextDisabled("%s", message_.c_str());
  }
  ImGui::End();
}

}  // namespace demo
