/* One side of the ABI version test (tests/abi/CMakeLists.txt): a caller compiled with today's
 * header or with the "future" one (every growable struct with fields appended), run against a
 * library built from either. It loads the library by path (dlopen), so one binary runs
 * against both, and checks the struct_size rules of steadyhand.h from the caller's side: a
 * library writes at most struct_size bytes (a canary after the written bytes stays intact),
 * reports the bytes written in struct_size, reads an older caller's short struct with the
 * missing tail taken as the defaults, and ignores a newer caller's unknown tail.
 *
 *     abi_caller LIBRARY LABEL       exit 0 when every check holds
 */
#include <dlfcn.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "steadyhand/steadyhand.h"

#define CANARY 0xA5
#define TAIL 32

static int failures = 0;
static const char* label = "";

static void check(int ok, const char* what) {
  if (!ok) {
    ++failures;
    printf("[%s] FAIL %s\n", label, what);
  } else {
    printf("[%s] ok   %s\n", label, what);
  }
}

/* The library's entry points, by name. */
static struct {
  sh_result (*desc_init_sized)(sh_tracker_desc*, uint32_t);
  sh_result (*desc_init)(sh_tracker_desc*);
  sh_result (*tracker_create)(const sh_tracker_desc*, sh_tracker**);
  void (*tracker_destroy)(sh_tracker*);
  sh_result (*add_source)(sh_tracker*, const char*, sh_source_id*);
  sh_result (*start)(sh_tracker*);
  sh_result (*stop)(sh_tracker*);
  sh_result (*enumerate)(const sh_tracker*, uint32_t, uint32_t*, sh_channel_info*);
  sh_result (*channel_state)(const sh_tracker*, sh_channel_id, sh_channel_state*);
  sh_result (*source_status)(const sh_tracker*, sh_source_id, sh_source_status*);
  sh_result (*recording_status)(const sh_tracker*, sh_recording_status*);
  sh_result (*channel_statistics)(const sh_tracker*, sh_channel_id, sh_channel_statistics*);
  sh_result (*add_output)(sh_tracker*, const char*, sh_output_id*);
  sh_result (*output_status)(const sh_tracker*, sh_output_id, sh_output_status*);
  sh_result (*cube_desc_init_sized)(sh_cube_task_desc*, uint32_t);
  sh_result (*cube_create)(const sh_cube_task_desc*, sh_cube_task**);
  void (*cube_destroy)(sh_cube_task*);
  sh_result (*cube_update)(sh_cube_task*, const sh_hand_pose*);
  sh_result (*cube_handle_event)(sh_cube_task*, const sh_event*);
  sh_result (*cube_state)(const sh_cube_task*, sh_cube_task_state*);
  sh_result (*cube_trial)(const sh_cube_task*, uint32_t, sh_cube_trial*);
  sh_result (*cube_summary)(const sh_cube_task*, sh_cube_summary*);
  sh_result (*t_set_params)(sh_tracker*, const sh_filter_params*);
  sh_result (*t_get_params)(const sh_tracker*, sh_filter_params*);
  sh_result (*params_init_sized)(sh_filter_params*, uint32_t);
  sh_result (*params_init)(sh_filter_params*);
  sh_result (*filter_create)(const sh_filter_params*, sh_filter**);
  void (*filter_destroy)(sh_filter*);
  sh_result (*filter_update)(sh_filter*, const float*, const float*, const float*, double);
  sh_result (*filter_get_params)(const sh_filter*, sh_filter_params*);
  sh_result (*filter_get_state)(const sh_filter*, sh_filter_state*);
  sh_result (*serial_ports)(uint32_t, uint32_t*, sh_serial_port_info*);
  uint32_t (*struct_size)(sh_struct_type);
  const char* (*last_error)(void);
} api;

static int load(const char* path) {
  void* lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    printf("[%s] FAIL dlopen %s: %s\n", label, path, dlerror());
    return 0;
  }
  int ok = 1;
#define SYM(field, name)                                    \
  do {                                                      \
    *(void**)(&api.field) = dlsym(lib, name);               \
    if (!api.field) {                                       \
      printf("[%s] FAIL missing symbol %s\n", label, name); \
      ok = 0;                                               \
    }                                                       \
  } while (0)
  SYM(desc_init_sized, "sh_tracker_desc_init_sized");
  SYM(desc_init, "sh_tracker_desc_init");
  SYM(tracker_create, "sh_tracker_create");
  SYM(tracker_destroy, "sh_tracker_destroy");
  SYM(add_source, "sh_tracker_add_source");
  SYM(start, "sh_tracker_start");
  SYM(stop, "sh_tracker_stop");
  SYM(enumerate, "sh_tracker_enumerate_channels");
  SYM(serial_ports, "sh_enumerate_serial_ports");
  SYM(channel_state, "sh_tracker_get_channel_state");
  SYM(source_status, "sh_tracker_get_source_status");
  SYM(recording_status, "sh_tracker_get_recording_status");
  SYM(channel_statistics, "sh_tracker_get_channel_statistics");
  SYM(add_output, "sh_tracker_add_output");
  SYM(output_status, "sh_tracker_get_output_status");
  SYM(cube_desc_init_sized, "sh_cube_task_desc_init_sized");
  SYM(cube_create, "sh_cube_task_create");
  SYM(cube_destroy, "sh_cube_task_destroy");
  SYM(cube_update, "sh_cube_task_update");
  SYM(cube_handle_event, "sh_cube_task_handle_event");
  SYM(cube_state, "sh_cube_task_get_state");
  SYM(cube_trial, "sh_cube_task_get_trial");
  SYM(cube_summary, "sh_cube_task_get_summary");
  SYM(t_set_params, "sh_tracker_set_filter_params");
  SYM(t_get_params, "sh_tracker_get_filter_params");
  SYM(params_init_sized, "sh_filter_params_init_sized");
  SYM(params_init, "sh_filter_params_init");
  SYM(filter_create, "sh_filter_create");
  SYM(filter_destroy, "sh_filter_destroy");
  SYM(filter_update, "sh_filter_update");
  SYM(filter_get_params, "sh_filter_get_params");
  SYM(filter_get_state, "sh_filter_get_state");
  SYM(struct_size, "sh_get_struct_size");
  SYM(last_error, "sh_get_last_error_message");
#undef SYM
  return ok;
}

/* Every byte of buf[from, to) is the canary. */
static int intact(const void* buf, size_t from, size_t to) {
  const unsigned char* b = (const unsigned char*)buf;
  size_t i;
  for (i = from; i < to; ++i) {
    if (b[i] != CANARY) return 0;
  }
  return 1;
}

static uint32_t min_u32(uint32_t a, uint32_t b) { return a < b ? a : b; }

/* The first released layouts (docs/abi.md): every library accepts these. */
enum {
  MIN_DESC = 40,
  MIN_CHANNEL_INFO = 120,
  MIN_CHANNEL_STATE = 184,
  MIN_SOURCE_STATUS = 736,
  MIN_FILTER_PARAMS = 96,
  MIN_FILTER_STATE = 128,
  MIN_RECORDING_STATUS = 568,
  MIN_CHANNEL_STATISTICS = 280,
  MIN_OUTPUT_STATUS = 600,
  MIN_CUBE_TASK_DESC = 88
};

/* An output struct of the caller's size in a canary-filled buffer; after `call`, the library
 * wrote min(caller, library) bytes, said so in struct_size, and left the rest alone. */
#define CHECK_OUTPUT(T, type_enum, call_expr, what)                                \
  do {                                                                             \
    struct {                                                                       \
      T s;                                                                         \
      unsigned char tail[TAIL];                                                    \
    } buf;                                                                         \
    uint32_t lib = api.struct_size(type_enum);                                     \
    uint32_t written;                                                              \
    memset(&buf, CANARY, sizeof buf);                                              \
    buf.s.struct_size = (uint32_t)sizeof(T);                                       \
    {                                                                              \
      T* out = &buf.s;                                                             \
      sh_result r = (call_expr);                                                   \
      check(r == SH_OK, what ": returns SH_OK");                                   \
      if (r != SH_OK) printf("    %s\n", api.last_error());                        \
    }                                                                              \
    written = min_u32((uint32_t)sizeof(T), lib);                                   \
    check(buf.s.struct_size == written, what ": struct_size = the bytes written"); \
    check(intact(&buf, written, sizeof buf), what ": nothing written past them");  \
  } while (0)

static void test_filter(void) {
  uint32_t lib = api.struct_size(SH_STRUCT_FILTER_PARAMS);
  struct {
    sh_filter_params p;
    unsigned char tail[TAIL];
  } b;
  sh_filter* f = NULL;
  float g[3] = {0.01f, 0, 0}, a[3] = {0, 0, 9.81f}, m[3] = {20, 0, -40};
  int i;

  memset(&b, CANARY, sizeof b);
  check(api.params_init_sized(&b.p, (uint32_t)sizeof b.p) == SH_OK, "params_init_sized");
  check(b.p.struct_size == min_u32((uint32_t)sizeof b.p, lib), "params_init_sized: struct_size");
  check(intact(&b, min_u32((uint32_t)sizeof b.p, lib), sizeof b), "params_init_sized: canary");
  check(b.p.mode == SH_FILTER_MODE_IMPROVED, "params_init_sized: default mode");

  memset(&b, CANARY, sizeof b);
  check(api.params_init(&b.p) == SH_OK && b.p.struct_size == MIN_FILTER_PARAMS,
        "params_init (0.1 symbol): the first released layout");
  check(intact(&b, MIN_FILTER_PARAMS, sizeof b), "params_init (0.1 symbol): canary");

  memset(&b, CANARY, sizeof b);
  api.params_init_sized(&b.p, (uint32_t)sizeof b.p);
  b.p.struct_size = (uint32_t)sizeof b.p; /* the caller's whole struct, canary tail or not */
#ifdef SH_ABI_FUTURE
  b.p.future_u32 = 0xDEADBEEFu; /* a newer caller's field: an older library ignores it */
  b.p.future_f32 = 7.0f;
#endif
  b.p.bias_window_s = 0.5f;
  check(api.filter_create(&b.p, &f) == SH_OK, "filter_create with the caller's struct");
  if (!f) return;
  for (i = 0; i < 200; ++i) api.filter_update(f, g, a, m, 0.01);
  {
    struct {
      sh_filter_params p;
      unsigned char tail[TAIL];
    } o;
    memset(&o, CANARY, sizeof o);
    o.p.struct_size = (uint32_t)sizeof o.p;
    check(api.filter_get_params(f, &o.p) == SH_OK && o.p.bias_window_s == 0.5f,
          "filter_get_params: the value set");
    check(o.p.struct_size == min_u32((uint32_t)sizeof o.p, lib), "filter_get_params: struct_size");
    check(intact(&o, min_u32((uint32_t)sizeof o.p, lib), sizeof o), "filter_get_params: canary");
#ifdef SH_ABI_FUTURE
    if (lib >= sizeof o.p) {
      check(o.p.future_u32 == 0xDEADBEEFu, "future field round-trips through a future library");
    }
#endif
  }
  CHECK_OUTPUT(sh_filter_state, SH_STRUCT_FILTER_STATE, api.filter_get_state(f, out),
               "filter_get_state");
  api.filter_destroy(f);

#ifdef SH_ABI_FUTURE
  /* An older caller, emulated: struct_size is the first released layout and the bytes after it
   * (the future fields, to an older caller someone else's memory) hold the canary. The
   * library reads only the first 96 bytes: the future fields are the defaults (0). */
  memset(&b, CANARY, sizeof b);
  api.params_init_sized(&b.p, MIN_FILTER_PARAMS);
  b.p.bias_window_s = 0.5f;
  check(b.p.struct_size == MIN_FILTER_PARAMS, "short init: struct_size 96");
  check(intact(&b, MIN_FILTER_PARAMS, sizeof b), "short init: nothing written past 96");
  f = NULL;
  check(api.filter_create(&b.p, &f) == SH_OK, "filter_create with an older caller's struct");
  if (f) {
    sh_filter_params o;
    memset(&o, CANARY, sizeof o);
    o.struct_size = (uint32_t)sizeof o;
    api.filter_get_params(f, &o);
    check(o.bias_window_s == 0.5f, "older caller's value kept");
    if (lib >= sizeof o) {
      check(o.future_u32 == 0 && o.future_f32 == 0.0f, "older caller's missing tail = defaults");
    }
    api.filter_destroy(f);
  }
#endif
  {
    sh_filter_params s;
    memset(&s, 0, sizeof s);
    api.params_init_sized(&s, (uint32_t)sizeof s);
    s.struct_size = MIN_FILTER_PARAMS - 4;
    f = NULL;
    check(api.filter_create(&s, &f) == SH_ERROR_STRUCT_SIZE && f == NULL,
          "below the first released layout: SH_ERROR_STRUCT_SIZE");
  }
}

/* The cube task: its descriptor in and its three output structs out, across versions; one
 * synthetic trial (a pose at the origin, six flexes at the cube centres the state gives). */
/* The serial ports with the caller's stride. A machine may have none: then only the count. */
static void test_serial_ports(void) {
  struct entry {
    sh_serial_port_info p;
  } list[16];
  uint32_t n = 0, i,
           written = min_u32((uint32_t)sizeof(sh_serial_port_info),
                             api.struct_size(SH_STRUCT_SERIAL_PORT_INFO));
  int strides = 1;
  sh_result r;
  memset(list, CANARY, sizeof list);
  for (i = 0; i < 16; ++i) list[i].p.struct_size = (uint32_t)sizeof(sh_serial_port_info);
  r = api.serial_ports(16, &n, &list[0].p);
  check(r == SH_OK || r == SH_ERROR_SIZE_INSUFFICIENT, "enumerate_serial_ports");
  if (r != SH_OK && r != SH_ERROR_SIZE_INSUFFICIENT) printf("    %s\n", api.last_error());
  for (i = 0; i < n && i < 16; ++i) {
    if (list[i].p.struct_size != written ||
        !intact(&list[i], written, sizeof(sh_serial_port_info)) || list[i].p.path[0] == 0)
      strides = 0;
  }
  printf("[%s]      %u serial port(s)\n", label, n);
  check(strides, "enumerate_serial_ports: each entry written up to its struct_size only");
}

static void test_cube_task(void) {
  struct {
    sh_cube_task_desc d;
    unsigned char tail[TAIL];
  } b;
  uint32_t lib = api.struct_size(SH_STRUCT_CUBE_TASK_DESC);
  sh_cube_task* task = NULL;
  sh_hand_pose pose;
  sh_event e;
  int i;

  memset(&b, CANARY, sizeof b);
  check(api.cube_desc_init_sized(&b.d, (uint32_t)sizeof b.d) == SH_OK, "cube_desc_init_sized");
  check(b.d.struct_size == min_u32((uint32_t)sizeof b.d, lib), "cube_desc_init_sized: size");
  check(intact(&b, min_u32((uint32_t)sizeof b.d, lib), sizeof b), "cube_desc_init_sized: canary");
  check(b.d.trials == 3 && b.d.cube_edge_m == 0.10f, "cube_desc_init_sized: defaults");
  b.d.struct_size = (uint32_t)sizeof b.d;
#ifdef SH_ABI_FUTURE
  b.d.future_u32 = 0xDEADBEEFu; /* a newer caller's field: an older library ignores it */
  b.d.future_f32 = 7.0f;
#endif
  b.d.trials = 1;
  check(api.cube_create(&b.d, &task) == SH_OK && task, "cube_create with the caller's struct");
  if (!task) return;
  memset(&pose, 0, sizeof pose);
  pose.segments[SH_SEGMENT_INDEX_PROXIMAL].flags =
      SH_POSE_POSITION_VALID | SH_POSE_ORIENTATION_VALID;
  pose.segments[SH_SEGMENT_INDEX_PROXIMAL].position_m.y = 1.0f;
  memset(&e, 0, sizeof e);
  e.type = SH_EVENT_FLEX_BEGIN;
  e.hand = SH_HAND_RIGHT;
  for (i = 0; i < 6; ++i) {
    sh_cube_task_state s;
    memset(&s, 0, sizeof s);
    s.struct_size = (uint32_t)sizeof s;
    check(api.cube_update(task, &pose) == SH_OK, "cube_update");
    api.cube_state(task, &s);
    pose.segments[SH_SEGMENT_INDEX_PROXIMAL].position_m = s.cube_centre_m;
    pose.segments[SH_SEGMENT_INDEX_PROXIMAL].timestamp_ns += 1000000000;
    check(api.cube_update(task, &pose) == SH_OK, "cube_update at the cube");
    e.timestamp_ns = pose.segments[SH_SEGMENT_INDEX_PROXIMAL].timestamp_ns;
    check(api.cube_handle_event(task, &e) == SH_OK, "cube_handle_event");
  }
  CHECK_OUTPUT(sh_cube_task_state, SH_STRUCT_CUBE_TASK_STATE, api.cube_state(task, out),
               "cube_task_get_state");
  CHECK_OUTPUT(sh_cube_trial, SH_STRUCT_CUBE_TRIAL, api.cube_trial(task, 0, out),
               "cube_task_get_trial");
  CHECK_OUTPUT(sh_cube_summary, SH_STRUCT_CUBE_SUMMARY, api.cube_summary(task, out),
               "cube_task_get_summary");
  {
    sh_cube_summary s;
    memset(&s, 0, sizeof s);
    s.struct_size = (uint32_t)sizeof s;
    check(api.cube_summary(task, &s) == SH_OK && s.trials == 1 && s.total.n == 1 &&
              s.cube[0].mean_s > 0.99 && s.cube[0].mean_s < 1.01,
          "cube_task_get_summary: one trial of 1 s a cube");
  }
  api.cube_destroy(task);
  b.d.struct_size = MIN_CUBE_TASK_DESC - 4;
  task = NULL;
  check(api.cube_create(&b.d, &task) == SH_ERROR_STRUCT_SIZE && task == NULL,
        "cube desc below the first released layout: SH_ERROR_STRUCT_SIZE");
}

static void test_tracker(void) {
  struct {
    sh_tracker_desc d;
    unsigned char tail[TAIL];
  } b;
  uint32_t lib = api.struct_size(SH_STRUCT_TRACKER_DESC);
  sh_tracker* t = NULL;
  sh_source_id src = SH_INVALID_ID;
  struct timespec wait = {0, 300 * 1000 * 1000};

  memset(&b, CANARY, sizeof b);
  check(api.desc_init_sized(&b.d, (uint32_t)sizeof b.d) == SH_OK, "desc_init_sized");
  check(b.d.struct_size == min_u32((uint32_t)sizeof b.d, lib), "desc_init_sized: struct_size");
  check(intact(&b, min_u32((uint32_t)sizeof b.d, lib), sizeof b), "desc_init_sized: canary");
  memset(&b, CANARY, sizeof b);
  check(
      api.desc_init(&b.d) == SH_OK && b.d.struct_size == MIN_DESC && intact(&b, MIN_DESC, sizeof b),
      "desc_init (0.1 symbol): the first released layout only");
  memset(&b, CANARY, sizeof b);
  api.desc_init_sized(&b.d, (uint32_t)sizeof b.d);
  b.d.struct_size = (uint32_t)sizeof b.d;
#ifdef SH_ABI_FUTURE
  b.d.future_u32 = 0xDEADBEEFu;
#endif
  check(api.tracker_create(&b.d, &t) == SH_OK, "tracker_create with the caller's struct");
  if (!t) return;
  check(api.add_source(t, "sim:?rate_hz=100", &src) == SH_OK, "add a simulated glove");
  check(api.start(t) == SH_OK, "start");
  nanosleep(&wait, NULL);
  {
    /* The array's stride is the caller's struct size. */
    struct entry {
      sh_channel_info c;
    } list[8];
    uint32_t n = 0, i,
             written = min_u32((uint32_t)sizeof(sh_channel_info),
                               api.struct_size(SH_STRUCT_CHANNEL_INFO));
    int names = 1, strides = 1;
    memset(list, CANARY, sizeof list);
    for (i = 0; i < 8; ++i) list[i].c.struct_size = (uint32_t)sizeof(sh_channel_info);
    check(api.enumerate(t, 8, &n, &list[0].c) == SH_OK && n >= 3 && n <= 8,
          "enumerate_channels with the caller's stride");
    for (i = 0; i < n; ++i) {
      uint32_t j;
      if (list[i].c.name[0] == 0 || list[i].c.kind > SH_CHANNEL_RIGID_BODY) names = 0;
      for (j = 0; j < i; ++j) {
        if (list[j].c.id == list[i].c.id) names = 0;
      }
      if (list[i].c.struct_size != written || !intact(&list[i], written, sizeof(sh_channel_info))) {
        strides = 0;
      }
    }
    check(names, "enumerate_channels: every entry at its place");
    check(strides, "enumerate_channels: each entry written up to its struct_size only");
    if (n > 0) {
      CHECK_OUTPUT(sh_channel_state, SH_STRUCT_CHANNEL_STATE,
                   api.channel_state(t, list[0].c.id, out), "get_channel_state");
      CHECK_OUTPUT(sh_channel_statistics, SH_STRUCT_CHANNEL_STATISTICS,
                   api.channel_statistics(t, list[0].c.id, out), "get_channel_statistics");
    }
  }
  CHECK_OUTPUT(sh_source_status, SH_STRUCT_SOURCE_STATUS, api.source_status(t, src, out),
               "get_source_status");
  CHECK_OUTPUT(sh_recording_status, SH_STRUCT_RECORDING_STATUS, api.recording_status(t, out),
               "get_recording_status");
  {
    /* An OSC output to a loopback port nobody listens on (UDP: nothing is refused). */
    sh_output_id o = SH_INVALID_ID;
    check(api.add_output(t, "osc://127.0.0.1:9?rate_hz=100", &o) == SH_OK, "add_output");
    CHECK_OUTPUT(sh_output_status, SH_STRUCT_OUTPUT_STATUS, api.output_status(t, o, out),
                 "get_output_status");
  }
  api.stop(t);
  {
    sh_filter_params p;
    api.params_init_sized(&p, (uint32_t)sizeof p);
    p.struct_size = (uint32_t)sizeof p;
    p.bias_window_s = 0.75f;
    check(api.t_set_params(t, &p) == SH_OK, "tracker set_filter_params");
    CHECK_OUTPUT(sh_filter_params, SH_STRUCT_FILTER_PARAMS, api.t_get_params(t, out),
                 "tracker get_filter_params");
  }
  api.tracker_destroy(t);
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: abi_caller LIBRARY LABEL\n");
    return 2;
  }
  label = argv[2];
  if (!load(argv[1])) return 1;
  printf("[%s] caller's sh_filter_params %u bytes, library's %u\n", label,
         (unsigned)sizeof(sh_filter_params), api.struct_size(SH_STRUCT_FILTER_PARAMS));
  test_filter();
  test_tracker();
  test_cube_task();
  test_serial_ports();
  printf("[%s] %d failure(s)\n", label, failures);
  return failures ? 1 : 0;
}
