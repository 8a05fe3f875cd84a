// `steadyhand emulate yost` on Windows: the emulator needs a pseudo-terminal, which Windows
// lacks (`list` is in cmd_list.cpp, for both platforms).
#include <cstdio>
#include <string>

#include "cli_args.hpp"
#include "commands.hpp"
#include "drivers/yost/transport.hpp"

namespace steadyhand::cli {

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
