// Names a thread the library starts ("sh-..."), so users, debuggers and tests can tell them
// apart. POSIX: pthread_setname_np (15 characters). Windows: SetThreadDescription where the
// system has it (Windows 10 1607 and later, Wine); elsewhere the thread stays unnamed.
#pragma once

#include <string>
#include <thread>

namespace steadyhand {

/// Best effort: never fails, never throws.
void set_thread_name(std::thread& thread, const std::string& name) noexcept;

}  // namespace steadyhand
