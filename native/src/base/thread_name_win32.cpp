// SetThreadDescription is looked up at run time: it is not in every kernel32 the DLL may meet.
#include <windows.h>

#include <pthread.h>

#include "base/thread_name.hpp"

namespace steadyhand {
namespace {

using SetDescriptionFn = HRESULT(WINAPI*)(HANDLE, PCWSTR);

SetDescriptionFn set_description() noexcept {
  HMODULE k = GetModuleHandleW(L"kernel32.dll");
  if (!k) return nullptr;
  FARPROC p = GetProcAddress(k, "SetThreadDescription");
  SetDescriptionFn fn = nullptr;
  static_assert(sizeof fn == sizeof p, "function pointer sizes");
  __builtin_memcpy(&fn, &p, sizeof fn);  // no cast between unrelated function types
  return fn;
}

}  // namespace

void set_thread_name(std::thread& thread, const std::string& name) noexcept {
  static const SetDescriptionFn fn = set_description();
  if (!fn || !thread.joinable()) return;
  // std::thread of the mingw-w64 "posix" GCC is a winpthreads thread.
  HANDLE h = static_cast<HANDLE>(pthread_gethandle(thread.native_handle()));
  if (!h) return;
  std::wstring wide(name.begin(), name.end());  // the names are ASCII
  fn(h, wide.c_str());
}

}  // namespace steadyhand
