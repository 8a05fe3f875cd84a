#include "layout_report.hpp"

#include <cmath>
#include <cstdio>

#include <imgui.h>
#include <imgui_internal.h>

namespace demo {
namespace {

std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (c == '\n') {
      o += "\\n";
    } else if (u < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", u);
      o += b;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string rect_fields(const ScreenRect& r) {
  return "\"x\":" + num(std::round(r.x)) + ",\"y\":" + num(std::round(r.y)) +
         ",\"w\":" + num(std::round(r.w)) + ",\"h\":" + num(std::round(r.h));
}

}  // namespace

void LayoutReport::begin_frame() {
  windows_.clear();
  widgets_.clear();
  labels_.clear();
  panes_.clear();
}

void LayoutReport::widget(const char* name) {
  ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  widgets_.push_back({name, {a.x, a.y, b.x - a.x, b.y - a.y}, 0});
}

void LayoutReport::label(const std::string& name, const std::string& text, ScreenRect r,
                         const unsigned char colour[3]) {
  Label l{name, text, r, 0, {colour[0], colour[1], colour[2]}};
  labels_.push_back(l);
}

void LayoutReport::pane(const ModeView& v, ScreenRect r) {
  panes_.push_back({v.name, r, v.has_data, v.has_truth, v.has_drift, v.error_deg, v.drift_deg});
}

void LayoutReport::resolve_order() {
  // Every window drawn this frame, popups and tooltips included, in ImGui's display order
  // (back to front), with the rect it was drawn at.
  ImGuiContext& g = *ImGui::GetCurrentContext();
  windows_.clear();
  int z = 0;
  for (ImGuiWindow* w : g.Windows) {
    if (!w->Active || w->Hidden || (w->Flags & ImGuiWindowFlags_ChildWindow)) continue;
    if (w->DrawList->CmdBuffer.Size == 0 || w->DrawList->VtxBuffer.Size == 0) continue;
    std::string name = w->Name;
    size_t hash = name.find("##");
    if (hash != std::string::npos && hash > 0) name.resize(hash);
    windows_.push_back({name, {w->Pos.x, w->Pos.y, w->Size.x, w->Size.y}, z++});
  }
  for (auto& l : labels_) l.z = z++;  // the foreground layer, over every window
}

std::string LayoutReport::json(int width, int height, const std::vector<SourceRow>& sources,
                               const RecordingRow& recording, const std::string& view) const {
  std::string o = "{\"width\":" + std::to_string(width) + ",\"height\":" + std::to_string(height);
  o += ",\n \"windows\":[";
  for (size_t i = 0; i < windows_.size(); ++i) {
    const auto& w = windows_[i];
    o += (i ? ",\n   " : "") + std::string("{\"name\":") + quoted(w.name) + "," + rect_fields(w.r) +
         ",\"z\":" + std::to_string(w.z) + "}";
  }
  o += "],\n \"labels\":[";
  for (size_t i = 0; i < labels_.size(); ++i) {
    const auto& l = labels_[i];
    o += (i ? ",\n   " : "") + std::string("{\"name\":") + quoted(l.name) +
         ",\"text\":" + quoted(l.text) + "," + rect_fields(l.r) + ",\"z\":" + std::to_string(l.z) +
         ",\"colour\":[" + std::to_string(l.colour[0]) + "," + std::to_string(l.colour[1]) + "," +
         std::to_string(l.colour[2]) + "]}";
  }
  o += "],\n \"panes\":[";
  for (size_t i = 0; i < panes_.size(); ++i) {
    const auto& p = panes_[i];
    double shown = !p.has_data ? NAN : p.has_truth ? p.error_deg : p.drift_deg;
    o += (i ? ",\n   " : "") + std::string("{\"mode\":") + quoted(p.mode) + "," + rect_fields(p.r) +
         ",\"error_deg\":" + num(shown) + ",\"has_truth\":" + (p.has_truth ? "true" : "false") +
         ",\"drift_deg\":" + num(p.has_drift ? p.drift_deg : NAN) + "}";
  }
  o += "],\n \"widgets\":[";
  for (size_t i = 0; i < widgets_.size(); ++i) {
    const auto& w = widgets_[i];
    o += (i ? ",\n   " : "") + std::string("{\"name\":") + quoted(w.name) + "," + rect_fields(w.r) +
         "}";
  }
  o += "],\n \"sources\":[";
  for (size_t i = 0; i < sources.size(); ++i) {
    const auto& s = sources[i];
    o += (i ? ",\n   " : "") + std::string("{\"uri\":") + quoted(s.uri) +
         ",\"state\":" + quoted(s.state) + ",\"rate_hz\":" + num(s.rate_hz) +
         ",\"samples\":" + std::to_string(s.samples) + ",\"errors\":" + std::to_string(s.errors) +
         ",\"last_error\":" + quoted(s.last_error) + "}";
  }
  o += "],\n \"recording\":{\"path\":" + quoted(recording.path) +
       ",\"active\":" + (recording.active ? "true" : "false") +
       ",\"samples\":" + std::to_string(recording.samples) + "}";
  o += ",\n \"view\":" + quoted(view) + "}\n";
  return o;
}

bool LayoutReport::write_file(const std::string& path, const std::string& text) {
  std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return false;
  bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  ok = std::fclose(f) == 0 && ok;
  return ok && std::rename(tmp.c_str(), path.c_str()) == 0;
}

}  // namespace demo
