// The `steadyhand` tool's commands. Each command is a function taking the arguments after
// its name and returning the process exit code (0 ok, 1 failure, 2 usage error).
#pragma once

namespace steadyhand::cli {

using CommandFn = int (*)(int argc, char** argv);

struct Command {
  const char* name;     ///< "stream", "emulate yost" is name "emulate" + sub-dispatch
  const char* summary;  ///< one line for `steadyhand help`
  CommandFn run;
};

int cmd_stream(int argc, char** argv);
int cmd_serve(int argc, char** argv);    // the pose outputs: vmc, osc
int cmd_emulate(int argc, char** argv);  // dispatches "yost" / "natnet" (emulate.cpp)

// Issue 3 (Yost): defined in tools/yost/.
int cmd_list(int argc, char** argv);
int cmd_probe(int argc, char** argv);
int cmd_emulate_yost(int argc, char** argv);
// Issue 4 (NatNet): defined in tools/natnet/.
int cmd_decode(int argc, char** argv);
int cmd_emulate_natnet(int argc, char** argv);

// Issue 5 (recording): defined in tools/record/ (compiled with SH_CLI_WITH_RECORD).
int cmd_record(int argc, char** argv);
int cmd_export(int argc, char** argv);
// Issue 5/6 (experiments): defined in tools/experiments/ (SH_CLI_WITH_EXPERIMENTS).
int cmd_static_test(int argc, char** argv);
int cmd_cube_stats(int argc, char** argv);

}  // namespace steadyhand::cli
