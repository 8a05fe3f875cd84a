/* Loads steadyhand.dll like any C program would (LoadLibrary + GetProcAddress) and checks
 * - every function the public header declares (SH_API ... sh_*), listed at configure time in
 *   sh_exports.inc, is exported under its plain name;
 * - sh_get_struct_size(type) equals, for every boundary struct, the Linux x86_64 value of
 *   tests/api/abi_layout.h (the same table the C# binding tests pin): one layout for both.
 * Usage: check_exports PATH\steadyhand.dll */
#include <stdio.h>
#include <string.h>
#include <windows.h>

#include "steadyhand/steadyhand.h"

static const char* const kExports[] = {
#define SH_EXPORT(name) #name,
#include "sh_exports.inc"
#undef SH_EXPORT
};

struct size_row {
  const char* type;
  unsigned bytes;
};
static const struct size_row kSizes[] = {
#define SH_ABI_SIZE(type, bytes) {#type, bytes},
#define SH_ABI_FIELD(type, field, off)
#include "api/abi_layout.h"
#undef SH_ABI_SIZE
#undef SH_ABI_FIELD
};

struct struct_row {
  sh_struct_type id;
  const char* type;
};
static const struct struct_row kStructs[] = {
    {SH_STRUCT_POSE, "sh_pose"},
    {SH_STRUCT_HAND_POSE, "sh_hand_pose"},
    {SH_STRUCT_TRACKER_DESC, "sh_tracker_desc"},
    {SH_STRUCT_CHANNEL_INFO, "sh_channel_info"},
    {SH_STRUCT_CHANNEL_STATE, "sh_channel_state"},
    {SH_STRUCT_SOURCE_STATUS, "sh_source_status"},
    {SH_STRUCT_EVENT, "sh_event"},
    {SH_STRUCT_FILTER_PARAMS, "sh_filter_params"},
    {SH_STRUCT_FILTER_STATE, "sh_filter_state"},
    {SH_STRUCT_RECORDING_STATUS, "sh_recording_status"},
    {SH_STRUCT_CHANNEL_STATISTICS, "sh_channel_statistics"},
    {SH_STRUCT_OUTPUT_STATUS, "sh_output_status"},
    {SH_STRUCT_RECORDING_INFO, "sh_recording_info"},
    {SH_STRUCT_RECORDED_IMU_SAMPLE, "sh_recorded_imu_sample"},
    {SH_STRUCT_RECORDED_POSITION_SAMPLE, "sh_recorded_position_sample"},
    {SH_STRUCT_RECORDING_DAMAGE, "sh_recording_damage"},
    {SH_STRUCT_CUBE_TASK_DESC, "sh_cube_task_desc"},
    {SH_STRUCT_CUBE_TASK_STATE, "sh_cube_task_state"},
    {SH_STRUCT_CUBE_TRIAL, "sh_cube_trial"},
    {SH_STRUCT_CUBE_SUMMARY, "sh_cube_summary"},
    {SH_STRUCT_SERIAL_PORT_INFO, "sh_serial_port_info"},
};

typedef uint32_t(SH_CALL* struct_size_fn)(sh_struct_type);

int main(int argc, char** argv) {
  int failures = 0;
  size_t i, j;
  HMODULE dll;
  FARPROC p;
  struct_size_fn size_of;
  if (argc != 2) {
    fprintf(stderr, "usage: check_exports steadyhand.dll\n");
    return 2;
  }
  dll = LoadLibraryA(argv[1]);
  if (!dll) {
    printf("FAIL cannot load %s (error %lu)\n", argv[1], (unsigned long)GetLastError());
    return 1;
  }
  for (i = 0; i < sizeof kExports / sizeof kExports[0]; ++i) {
    if (!GetProcAddress(dll, kExports[i])) {
      printf("FAIL %s is not exported\n", kExports[i]);
      ++failures;
    }
  }
  printf("%u functions of steadyhand.h looked up\n",
         (unsigned)(sizeof kExports / sizeof kExports[0]));
  if (sizeof kStructs / sizeof kStructs[0] != SH_STRUCT_TYPE_COUNT) {
    printf("FAIL the header has %d struct types, this program knows %u\n", SH_STRUCT_TYPE_COUNT,
           (unsigned)(sizeof kStructs / sizeof kStructs[0]));
    ++failures;
  }
  p = GetProcAddress(dll, "sh_get_struct_size");
  if (!p) return 1;
  memcpy(&size_of, &p, sizeof size_of);
  for (i = 0; i < sizeof kStructs / sizeof kStructs[0]; ++i) {
    int found = 0;
    for (j = 0; j < sizeof kSizes / sizeof kSizes[0]; ++j) {
      if (strcmp(kSizes[j].type, kStructs[i].type) != 0) continue;
      found = 1;
      if (size_of(kStructs[i].id) != kSizes[j].bytes) {
        printf("FAIL %s: the DLL says %u bytes, Linux (abi_layout.h) %u\n", kStructs[i].type,
               (unsigned)size_of(kStructs[i].id), kSizes[j].bytes);
        ++failures;
      }
    }
    if (!found) {
      printf("FAIL %s is not in abi_layout.h\n", kStructs[i].type);
      ++failures;
    }
  }
  printf("%u struct sizes compared with the Linux table\n",
         (unsigned)(sizeof kStructs / sizeof kStructs[0]));
  FreeLibrary(dll);
  printf("%s\n", failures ? "FAILED" : "OK");
  return failures != 0;
}
