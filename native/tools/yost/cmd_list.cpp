// `steadyhand list`: the serial ports, through the public C API (sh_enumerate_serial_ports),
// the way the demo's source panel lists them. Yost sensors are marked by their USB vendor id.
#include <cstdio>
#include <string>
#include <vector>

#include "cli_args.hpp"
#include "commands.hpp"
#include "steadyhand/steadyhand.h"
#ifndef _WIN32
#  include "drivers/yost/serialport_api.hpp"
#endif

namespace steadyhand::cli {

int cmd_list(int argc, char** argv) {
  Args a = parse_args(argc, argv, {}, {"help"});
  if (!a.ok || a.has("help") || !a.positional.empty()) {
    std::fprintf(a.has("help") ? stdout : stderr,
#ifdef _WIN32
                 "usage: steadyhand list\n"
                 "Lists the COM ports (HKLM\\HARDWARE\\DEVICEMAP\\SERIALCOMM and QueryDosDevice). "
                 "Open one with\nyost:COM5 (or yost:\\\\.\\COM5). USB ids are not shown on "
                 "Windows: probe a port to identify\nthe sensor.\n"
#else
                 "usage: steadyhand list\n"
                 "Lists serial ports (libserialport; exit code 3 if it is not found). Ports with "
                 "Yost Labs' USB vendor id 0x2476 are marked,\nwith the generation told by the "
                 "product id. Pseudo-terminals (the emulator) are never listed.\n"
#endif
    );
    return a.has("help") ? 0 : 2;
  }
  uint32_t count = 0;
  sh_result r = sh_enumerate_serial_ports(0, &count, nullptr);
  std::vector<sh_serial_port_info> ports;
  while (SH_SUCCEEDED(r) || r == SH_ERROR_SIZE_INSUFFICIENT) {  // ports may come and go
    ports.assign(count + 4, sh_serial_port_info{});
    for (auto& p : ports) p.struct_size = sizeof p;
    r = sh_enumerate_serial_ports(static_cast<uint32_t>(ports.size()), &count, ports.data());
    if (SH_SUCCEEDED(r)) break;
  }
  if (SH_FAILED(r)) {
    std::fprintf(stderr, "steadyhand list: %s\n", sh_get_last_error_message());
    return r == SH_ERROR_UNSUPPORTED ? 3 : 1;
  }
  ports.resize(count);
  int yost_count = 0;
  for (const auto& p : ports) {
    std::string line = std::string(p.path) + "  " + p.description;
    if (p.flags & SH_SERIAL_PORT_USB) {
      char ids[32];
      std::snprintf(ids, sizeof ids, "  usb %04x:%04x", p.usb_vid, p.usb_pid);
      line += ids;
    }
    if (p.flags & SH_SERIAL_PORT_YOST) {
      ++yost_count;
      line += (p.flags & SH_SERIAL_PORT_YOST_V3) ? "  [Yost 3-Space 3.0: not supported]"
                                                 : "  [Yost 3-Space 2.x]";
    }
    if (p.serial_number[0]) line += std::string("  serial ") + p.serial_number;
    std::printf("%s\n", line.c_str());
  }
  std::printf("%d port(s), %d Yost sensor(s)\n", static_cast<int>(ports.size()), yost_count);
#ifndef _WIN32
  std::printf("libserialport: %s\n", yost::serialport_loaded_from().c_str());
#endif
  return 0;
}

}  // namespace steadyhand::cli
