/* Uses a shipped steadyhand library the way an engine does: dlopen() it from the artifact's
 * folder (this program links nothing of steadyhand's; it includes the public header for the
 * types only), then
 *   - runs a sim: source and reads a pose;
 *   - opens the Yost emulator through libserialport (yost:...&transport=serialport) and waits
 *     for samples; the pty shim (tests/drivers/yost/pty_shim.c, linked in) must have been hit,
 *     which proves libserialport was on the path, and the libserialport mapped into this
 *     process must be the artifact's (from the library's own folder).
 * Usage:
 *   artifact_probe LIB PORT          all of the above (PORT: the emulator's link, e.g. DIR/imu0)
 *   artifact_probe LIB PORT --no-serialport
 *                                    libserialport is absent: sim: still works and
 *                                    transport=serialport is refused with SH_ERROR_UNSUPPORTED
 *   artifact_probe --load LIB...     only dlopen(RTLD_NOW) each file (an engine extension)
 *   artifact_probe --system-serialport-hidden
 *                                    exits 0 if dlopen("libserialport.so.0") fails here
 * Prints one line per check; exits non-zero on the first failure. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "steadyhand/steadyhand.h"

unsigned long steadyhand_pty_shim_hits(void);

static void* lib;

static void* need(const char* name) {
  void* f = dlsym(lib, name);
  if (!f) {
    printf("FAIL: %s not exported: %s\n", name, dlerror());
    exit(1);
  }
  return f;
}

/* p_<name>: the library's <name>, looked up with dlsym (memcpy: ISO C has no cast from an
 * object pointer to a function pointer). */
#define FN(ret, name, args)                \
  ret(SH_CALL* p_##name) args;             \
  {                                        \
    void* sym_ = need(#name);              \
    memcpy(&p_##name, &sym_, sizeof sym_); \
  }

static void sleep_ms(int ms) {
  struct timespec t = {ms / 1000, (long)(ms % 1000) * 1000000L};
  nanosleep(&t, NULL);
}

/* The path of the libserialport mapped into this process ("" if none). */
static void mapped_serialport(char* out, size_t cap) {
  FILE* f = fopen("/proc/self/maps", "r");
  char line[4096];
  out[0] = 0;
  if (!f) return;
  while (fgets(line, sizeof line, f)) {
    char* p = strchr(line, '/');
    if (p && strstr(p, "libserialport")) {
      p[strcspn(p, "\n")] = 0;
      snprintf(out, cap, "%s", p);
      break;
    }
  }
  fclose(f);
}

int main(int argc, char** argv) {
  if (argc >= 2 && strcmp(argv[1], "--system-serialport-hidden") == 0) {
    void* h = dlopen("libserialport.so.0", RTLD_NOW | RTLD_LOCAL);
    printf("%s: the system's libserialport.so.0 %s\n", h ? "FAIL" : "ok",
           h ? "still loads" : "cannot be loaded here");
    return h ? 1 : 0;
  }
  if (argc >= 3 && strcmp(argv[1], "--load") == 0) {
    for (int i = 2; i < argc; ++i) {
      void* h = dlopen(argv[i], RTLD_NOW | RTLD_LOCAL);
      if (!h) {
        printf("FAIL: dlopen %s: %s\n", argv[i], dlerror());
        return 1;
      }
      printf("ok: dlopen %s\n", argv[i]);
    }
    return 0;
  }
  if (argc < 3) {
    fprintf(stderr, "usage: artifact_probe LIB PORT [--no-serialport] | --load LIB...\n");
    return 2;
  }
  int no_serial = argc >= 4 && strcmp(argv[3], "--no-serialport") == 0;
  lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    printf("FAIL: dlopen %s: %s\n", argv[1], dlerror());
    return 1;
  }
  FN(const char*, sh_get_version_string, (void));
  FN(const char*, sh_get_last_error_message, (void));
  FN(sh_result, sh_tracker_desc_init, (sh_tracker_desc*));
  FN(sh_result, sh_tracker_create, (const sh_tracker_desc*, sh_tracker**));
  FN(void, sh_tracker_destroy, (sh_tracker*));
  FN(sh_result, sh_tracker_add_source, (sh_tracker*, const char*, sh_source_id*));
  FN(sh_result, sh_tracker_start, (sh_tracker*));
  FN(sh_result, sh_tracker_stop, (sh_tracker*));
  FN(sh_result, sh_tracker_get_segment_pose, (const sh_tracker*, sh_hand, sh_segment, sh_pose*));
  FN(sh_result, sh_tracker_get_source_status, (const sh_tracker*, sh_source_id, sh_source_status*));
  printf("ok: loaded %s (steadyhand %s)\n", argv[1], p_sh_get_version_string());

  /* sim: */
  sh_tracker_desc desc;
  sh_tracker* t = NULL;
  p_sh_tracker_desc_init(&desc);
  if (p_sh_tracker_create(&desc, &t) != SH_OK) {
    printf("FAIL: create: %s\n", p_sh_get_last_error_message());
    return 1;
  }
  sh_source_id sim = SH_INVALID_ID;
  if (p_sh_tracker_add_source(t, "sim:", &sim) != SH_OK || p_sh_tracker_start(t) != SH_OK) {
    printf("FAIL: sim: %s\n", p_sh_get_last_error_message());
    return 1;
  }
  int posed = 0;
  for (int i = 0; i < 300 && !posed; ++i) {
    sh_pose p;
    memset(&p, 0, sizeof p);
    sleep_ms(10);
    posed = p_sh_tracker_get_segment_pose(t, SH_HAND_RIGHT, SH_SEGMENT_PALM, &p) == SH_OK &&
            p.flags != 0;
  }
  p_sh_tracker_stop(t);
  p_sh_tracker_destroy(t);
  if (!posed) {
    printf("FAIL: sim: no pose of the right palm within 3 s\n");
    return 1;
  }
  printf("ok: sim: gives poses\n");

  /* yost: through libserialport (the name trick of PLATFORM.md section 2). */
  char uri[1024];
  snprintf(uri, sizeof uri, "yost:/dev/../../..%s?hand=right&segment=palm&transport=serialport",
           argv[2]);
  t = NULL;
  p_sh_tracker_create(&desc, &t);
  sh_source_id y = SH_INVALID_ID;
  sh_result r = p_sh_tracker_add_source(t, uri, &y);
  if (no_serial) {
    const char* m = p_sh_get_last_error_message();
    int ok = r == SH_ERROR_UNSUPPORTED && strstr(m, "libserialport not found") != NULL;
    printf("%s: without libserialport transport=serialport gives %d: %s\n", ok ? "ok" : "FAIL",
           (int)r, m);
    p_sh_tracker_destroy(t);
    return ok ? 0 : 1;
  }
  if (r != SH_OK || p_sh_tracker_start(t) != SH_OK) {
    printf("FAIL: %s: %s\n", uri, p_sh_get_last_error_message());
    return 1;
  }
  sh_source_status st;
  int streaming = 0;
  for (int i = 0; i < 500 && !streaming; ++i) {
    sleep_ms(10);
    memset(&st, 0, sizeof st);
    st.struct_size = sizeof st;
    streaming = p_sh_tracker_get_source_status(t, y, &st) == SH_OK &&
                st.state == SH_SOURCE_CONNECTED && st.packets > 10;
  }
  char mapped[4096];
  mapped_serialport(mapped, sizeof mapped);
  p_sh_tracker_stop(t);
  p_sh_tracker_destroy(t);
  if (!streaming) {
    printf("FAIL: the Yost emulator did not stream within 5 s (state %d, last error: %s)\n",
           (int)st.state, st.last_error);
    return 1;
  }
  printf("ok: yost: transport=serialport streams (%llu packets, device %s)\n",
         (unsigned long long)st.packets, st.device);
  unsigned long hits = steadyhand_pty_shim_hits();
  if (hits == 0) {
    printf("FAIL: the pty shim was never hit: libserialport was not on the path\n");
    return 1;
  }
  printf("ok: pty shim hits %lu (libserialport was used)\n", hits);
  char dir[4096];
  snprintf(dir, sizeof dir, "%s", argv[1]);
  char* slash = strrchr(dir, '/');
  if (slash) slash[1] = 0;
  if (strncmp(mapped, dir, strlen(dir)) != 0) {
    printf("FAIL: libserialport mapped from '%s', not from the artifact's folder %s\n", mapped,
           dir);
    return 1;
  }
  printf("ok: libserialport loaded from the artifact: %s\n", mapped);
  return 0;
}
