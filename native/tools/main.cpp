// The `steadyhand` command-line tool.
#include <cstdio>
#include <cstring>
#include <string>

#include "commands.hpp"
#include "steadyhand/steadyhand.h"

namespace steadyhand::cli {
namespace {

int cmd_help(int, char**);

const Command kCommands[] = {
    {"stream", "stream URI...            live poses of every segment", &cmd_stream},
    {"serve", "serve vmc|osc URI... --to HOST:PORT   stream the hands to VMC/OSC receivers",
     &cmd_serve},
#ifdef SH_CLI_WITH_YOST
    {"list", "list                     serial ports, Yost 3-Space sensors marked", &cmd_list},
    {"probe", "probe PORT               print a 3-Space sensor's identity", &cmd_probe},
#endif
#ifdef SH_CLI_WITH_NATNET
    {"decode", "decode natnet FILE --version X.Y   a captured NatNet datagram as JSON",
     &cmd_decode},
#endif
#ifdef SH_CLI_WITH_RECORD
    {"record", "record URI... -o FILE [--duration S]   capture every raw sample", &cmd_record},
    {"export", "export FILE --csv DIR   a recording as plain CSV files", &cmd_export},
#endif
#ifdef SH_CLI_WITH_EXPERIMENTS
    {"static-test", "static-test [URI...|--replay FILE] --minutes M   the paper's static test",
     &cmd_static_test},
    {"cube-stats", "cube-stats RESULTS.csv...   the paper's Table 1 from cube-task results",
     &cmd_cube_stats},
#endif
#if defined(SH_CLI_WITH_YOST) || defined(SH_CLI_WITH_NATNET)
    {"emulate", "emulate yost|natnet ...  device emulators for testing without hardware",
     &cmd_emulate},
#endif
    {"help", "help                     this list", &cmd_help},
};

int cmd_help(int, char**) {
  std::printf("steadyhand %s: IMU hand tracking\nusage: steadyhand COMMAND [args]\n\n",
              sh_get_version_string());
  for (const Command& c : kCommands) std::printf("  %s\n", c.summary);
  std::printf("\n'steadyhand COMMAND --help' describes a command.\n");
  return 0;
}

}  // namespace

#if defined(SH_CLI_WITH_YOST) || defined(SH_CLI_WITH_NATNET)
int cmd_emulate(int argc, char** argv) {
  if (argc >= 1) {
#  ifdef SH_CLI_WITH_YOST
    if (std::strcmp(argv[0], "yost") == 0) return cmd_emulate_yost(argc - 1, argv + 1);
#  endif
#  ifdef SH_CLI_WITH_NATNET
    if (std::strcmp(argv[0], "natnet") == 0) return cmd_emulate_natnet(argc - 1, argv + 1);
#  endif
  }
  std::fprintf(stderr, "usage: steadyhand emulate yost|natnet [options] (--help for each)\n");
  return 2;
}
#endif

}  // namespace steadyhand::cli

int main(int argc, char** argv) {
  using namespace steadyhand::cli;
  if (argc < 2) {
    cmd_help(0, nullptr);
    return 2;
  }
  for (const Command& c : kCommands) {
    if (std::strcmp(argv[1], c.name) == 0) return c.run(argc - 2, argv + 2);
  }
  if (std::strcmp(argv[1], "--version") == 0) {
    std::printf("steadyhand %s\n", sh_get_version_string());
    return 0;
  }
  std::fprintf(stderr, "steadyhand: unknown command '%s' (try 'steadyhand help')\n", argv[1]);
  return 2;
}
