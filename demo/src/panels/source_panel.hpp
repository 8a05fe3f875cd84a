// The "Sources" panel: the serial ports found (sh_enumerate_serial_ports, Yost sensors marked)
// each with a segment picker and "connect", a free port path (pseudo-terminals are never
// listed), a NatNet server, "open recording" (replay) and "record" (the file and its sample
// count), one line per source (state, rate, samples, errors, last error, remove), tare and
// heading alignment. Everything through the public C API; its errors are shown here.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "../layout_report.hpp"
#include "../tracking.hpp"
#include "panel_layout.hpp"

namespace demo {

class SourcePanel {
 public:
  /// `out_dir`: where "record" writes by default.
  explicit SourcePanel(const std::string& out_dir);
  void draw(Tracking& tracking, const PanelPlace& place, LayoutReport& report);
  /// The last message (an API error, or what a button did).
  const std::string& message() const { return message_; }

 private:
  struct Port {
    std::string path, description, serial;
    bool yost = false, yost_v3 = false, usb = false;
    unsigned vid = 0, pid = 0;
    int segment = 0;  // index into the segment picker
  };
  void refresh_ports();
  void draw_ports(Tracking& t, LayoutReport& report);
  void draw_network_and_files(Tracking& t, LayoutReport& report);
  void draw_sources(Tracking& t);
  void draw_calibration(Tracking& t, LayoutReport& report);
  void add(Tracking& t, const std::string& uri);
  void result(const char* what, sh_result r);

  std::vector<Port> ports_;
  std::string ports_error_;
  std::chrono::steady_clock::time_point last_refresh_{};
  char port_path_[256] = {};
  int port_segment_ = 0;
  char natnet_[128] = "127.0.0.1";
  char replay_path_[256] = {};
  char record_path_[256] = {};
  std::string message_;
  bool message_is_error_ = false;
};

}  // namespace demo
