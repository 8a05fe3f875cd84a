/* Test-only ioctl interposer (PLATFORM.md §2): libserialport 0.1.1 asks a port for its modem
 * lines (TIOCMGET/TIOCMSET/TIOCMBIS/TIOCMBIC), which pseudo-terminals answer with ENOTTY, and
 * then refuses to open it. Defined in the test executable, this ioctl() interposes for
 * libserialport.so too: every call passes through, and only those four requests failing with
 * ENOTTY are answered from a fake modem-bit word. Any other error (EIO after a hang-up) is
 * passed on as on real hardware. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdarg.h>
#include <stddef.h>

#define SHIM_TIOCMGET 0x5415u
#define SHIM_TIOCMBIS 0x5416u
#define SHIM_TIOCMBIC 0x5417u
#define SHIM_TIOCMSET 0x5418u

typedef int (*ioctl_fn)(int, unsigned long, ...);

static int fake_modem_bits = 0x002 | 0x004 | 0x100; /* DTR, RTS, DSR */
static unsigned long shim_hits = 0;

unsigned long steadyhand_pty_shim_hits(void) {
  return __atomic_load_n(&shim_hits, __ATOMIC_RELAXED);
}

int ioctl(int fd, unsigned long request, ...) {
  static ioctl_fn real = NULL;
  ioctl_fn f = __atomic_load_n(&real, __ATOMIC_ACQUIRE);
  va_list ap;
  void* arg;
  int r;
  if (f == NULL) {
    void* sym = dlsym(RTLD_NEXT, "ioctl");
    *(void**)(&f) = sym;
    __atomic_store_n(&real, f, __ATOMIC_RELEASE);
  }
  va_start(ap, request);
  arg = va_arg(ap, void*);
  va_end(ap);
  r = f(fd, request, arg);
  if (r == -1 && errno == ENOTTY) {
    unsigned req = (unsigned)request;
    int* bits = (int*)arg;
    if (req == SHIM_TIOCMGET || req == SHIM_TIOCMSET || req == SHIM_TIOCMBIS ||
        req == SHIM_TIOCMBIC) {
      __atomic_add_fetch(&shim_hits, 1, __ATOMIC_RELAXED);
      if (req == SHIM_TIOCMGET) {
        *bits = __atomic_load_n(&fake_modem_bits, __ATOMIC_RELAXED);
      } else if (req == SHIM_TIOCMSET) {
        __atomic_store_n(&fake_modem_bits, *bits, __ATOMIC_RELAXED);
      } else if (req == SHIM_TIOCMBIS) {
        __atomic_or_fetch(&fake_modem_bits, *bits, __ATOMIC_RELAXED);
      } else {
        __atomic_and_fetch(&fake_modem_bits, ~*bits, __ATOMIC_RELAXED);
      }
      errno = 0;
      return 0;
    }
  }
  return r;
}
