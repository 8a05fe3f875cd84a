/* Compiles the public header as strict C99 (-std=c99 -pedantic-errors) and checks every
 * boundary struct's size and field offsets against the literal table in abi_layout.h, at
 * compile time and against the library's own sh_get_struct_size at run time. */
#include <stddef.h>
#include <stdio.h>

#include "steadyhand/steadyhand.h"

/* C99 has no static_assert: a negative array size fails the build. */
#define SH_CAT2(a, b) a##b
#define SH_CAT(a, b) SH_CAT2(a, b)
#define SH_ABI_SIZE(type, bytes) \
  typedef char SH_CAT(size_ok_, __LINE__)[sizeof(type) == (bytes) ? 1 : -1];
#define SH_ABI_FIELD(type, field, off) \
  typedef char SH_CAT(off_ok_, __LINE__)[offsetof(type, field) == (off) ? 1 : -1];
#include "abi_layout.h"
#undef SH_ABI_SIZE
#undef SH_ABI_FIELD

/* Every enum is 32 bits. */
typedef char enum_ok_1[sizeof(sh_result) == 4 ? 1 : -1];
typedef char enum_ok_2[sizeof(sh_segment) == 4 ? 1 : -1];
typedef char enum_ok_3[sizeof(sh_pose_flags) == 4 ? 1 : -1];
typedef char enum_ok_4[sizeof(sh_event_type) == 4 ? 1 : -1];

static int check(const char* name, unsigned expected, sh_struct_type type) {
  unsigned got = sh_get_struct_size(type);
  if (got != expected) {
    printf("FAIL %s: library says %u bytes, header %u\n", name, got, expected);
    return 1;
  }
  return 0;
}

int main(void) {
  int failures = 0;
  failures += check("sh_pose", (unsigned)sizeof(sh_pose), SH_STRUCT_POSE);
  failures += check("sh_hand_pose", (unsigned)sizeof(sh_hand_pose), SH_STRUCT_HAND_POSE);
  failures += check("sh_tracker_desc", (unsigned)sizeof(sh_tracker_desc), SH_STRUCT_TRACKER_DESC);
  failures += check("sh_channel_info", (unsigned)sizeof(sh_channel_info), SH_STRUCT_CHANNEL_INFO);
  failures +=
      check("sh_channel_state", (unsigned)sizeof(sh_channel_state), SH_STRUCT_CHANNEL_STATE);
  failures +=
      check("sh_source_status", (unsigned)sizeof(sh_source_status), SH_STRUCT_SOURCE_STATUS);
  failures += check("sh_event", (unsigned)sizeof(sh_event), SH_STRUCT_EVENT);
  failures +=
      check("sh_filter_params", (unsigned)sizeof(sh_filter_params), SH_STRUCT_FILTER_PARAMS);
  failures += check("sh_filter_state", (unsigned)sizeof(sh_filter_state), SH_STRUCT_FILTER_STATE);
  failures += check("sh_recording_status", (unsigned)sizeof(sh_recording_status),
                    SH_STRUCT_RECORDING_STATUS);
  failures += check("sh_channel_statistics", (unsigned)sizeof(sh_channel_statistics),
                    SH_STRUCT_CHANNEL_STATISTICS);
  failures +=
      check("sh_output_status", (unsigned)sizeof(sh_output_status), SH_STRUCT_OUTPUT_STATUS);
  failures +=
      check("sh_recording_info", (unsigned)sizeof(sh_recording_info), SH_STRUCT_RECORDING_INFO);
  failures += check("sh_recorded_imu_sample", (unsigned)sizeof(sh_recorded_imu_sample),
                    SH_STRUCT_RECORDED_IMU_SAMPLE);
  failures += check("sh_recorded_position_sample", (unsigned)sizeof(sh_recorded_position_sample),
                    SH_STRUCT_RECORDED_POSITION_SAMPLE);
  failures += check("sh_recording_damage", (unsigned)sizeof(sh_recording_damage),
                    SH_STRUCT_RECORDING_DAMAGE);
  failures +=
      check("sh_cube_task_desc", (unsigned)sizeof(sh_cube_task_desc), SH_STRUCT_CUBE_TASK_DESC);
  failures +=
      check("sh_cube_task_state", (unsigned)sizeof(sh_cube_task_state), SH_STRUCT_CUBE_TASK_STATE);
  failures += check("sh_cube_trial", (unsigned)sizeof(sh_cube_trial), SH_STRUCT_CUBE_TRIAL);
  failures += check("sh_cube_summary", (unsigned)sizeof(sh_cube_summary), SH_STRUCT_CUBE_SUMMARY);
  failures += check("sh_serial_port_info", (unsigned)sizeof(sh_serial_port_info),
                    SH_STRUCT_SERIAL_PORT_INFO);
  if (sh_get_api_version() != SH_API_VERSION) {
    printf("FAIL api version: library %u, header %u\n", sh_get_api_version(),
           (unsigned)SH_API_VERSION);
    ++failures;
  }
  printf("ABI layout: %d of 20 checks failed\n", failures);
  return failures != 0;
}
