// `steadyhand list` and `steadyhand emulate yost` on Windows: ports from the registry and the
// object manager (serial_win32.cpp); the emulator needs a pseudo-terminal, which Windows lacks.
#include <cstdio>
#include <string>

#include "cli_args.hpp"
#include "commands.hpp"
#include "drivers/yost/transport.hpp"

namespace steadyhand::cli {

int cmd_list(int argc, char** argv) {
  Args a = parse_args(argc, argv, {}, {"help"});
  if (!a.ok || a.has("help") || !a.positional.empty()) {
    std::fprintf(a.has("help") ? stdout : stderr,
                 "usage: steadyhand list\n"
                 "Lists the COM ports (HKLM\\HARDWARE\\DEVICEMAP\\SERIALCOMM and QueryDosDevice). "
                 "Open one with\nyost:COM5 (or yost:\\\\.\\COM5). USB ids are not shown on "
                 "Windows: probe a port to identify\nthe sensor.\n");
    return a.has("help") ? 0 : 2;
  }
  auto ports = yost::list_serial_ports();
  for (const auto& p : ports) std::printf("%s\n", p.c_str());
  std::printf("%d port(s)\n", static_cast<int>(ports.size()));
  return 0;
}

int cmd_emulate_yost(int argc, char** argv) {
  (void)argc;
  (void)argv;
  std::fprintf(stderr,
               "steadyhand emulate yost: needs a pseudo-terminal, so it runs on Linux only. Under "
               "Wine, run\nthe Linux tool and link its pty into the prefix as a COM port "
               "(docs/windows.md).\n");
  return 2;
}

}  // namespace steadyhand::cli
