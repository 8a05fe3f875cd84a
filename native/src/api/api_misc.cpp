// C shims: versions, result strings, segment names, struct sizes.
#include <cstring>

#include "api/api_common.hpp"
#include "base/names.hpp"
#include "drivers/yost/port_list.hpp"

using steadyhand::Error;
using namespace steadyhand::api;

namespace {

template <size_t N>
void copy_text(char (&dst)[N], const std::string& src) {
  const size_t n = src.size() < N - 1 ? src.size() : N - 1;
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

sh_serial_port_info to_abi(const steadyhand::SerialPortEntry& e) {
  sh_serial_port_info p{};
  p.struct_size = sizeof p;
  p.flags = (e.usb ? uint32_t{SH_SERIAL_PORT_USB} : 0u) |
            (e.yost ? uint32_t{SH_SERIAL_PORT_YOST} : 0u) |
            (e.yost_v3 ? uint32_t{SH_SERIAL_PORT_YOST_V3} : 0u);
  p.usb_vid = static_cast<uint16_t>(e.usb_vid);
  p.usb_pid = static_cast<uint16_t>(e.usb_pid);
  copy_text(p.path, e.path);
  copy_text(p.description, e.description);
  copy_text(p.serial_number, e.serial);
  return p;
}

}  // namespace

extern "C" {

SH_API uint32_t SH_CALL sh_get_api_version(void) { return SH_API_VERSION; }

SH_API const char* SH_CALL sh_get_version_string(void) { return SH_VERSION_STRING; }

SH_API const char* SH_CALL sh_result_string(sh_result r) {
  switch (r) {
    case SH_OK: return "SH_OK";
    case SH_EVENT_UNAVAILABLE: return "SH_EVENT_UNAVAILABLE";
    case SH_ERROR_INVALID_ARGUMENT: return "SH_ERROR_INVALID_ARGUMENT";
    case SH_ERROR_INVALID_HANDLE: return "SH_ERROR_INVALID_HANDLE";
    case SH_ERROR_STRUCT_SIZE: return "SH_ERROR_STRUCT_SIZE";
    case SH_ERROR_VERSION_MISMATCH: return "SH_ERROR_VERSION_MISMATCH";
    case SH_ERROR_NOT_FOUND: return "SH_ERROR_NOT_FOUND";
    case SH_ERROR_SIZE_INSUFFICIENT: return "SH_ERROR_SIZE_INSUFFICIENT";
    case SH_ERROR_UNSUPPORTED: return "SH_ERROR_UNSUPPORTED";
    case SH_ERROR_DEVICE: return "SH_ERROR_DEVICE";
    case SH_ERROR_OUT_OF_MEMORY: return "SH_ERROR_OUT_OF_MEMORY";
    case SH_ERROR_INTERNAL: return "SH_ERROR_INTERNAL";
    case SH_ERROR_INVALID_STATE: return "SH_ERROR_INVALID_STATE";
    case SH_ERROR_URI: return "SH_ERROR_URI";
    case SH_ERROR_UNKNOWN_SCHEME: return "SH_ERROR_UNKNOWN_SCHEME";
    case SH_ERROR_IO: return "SH_ERROR_IO";
    case SH_ERROR_FORMAT: return "SH_ERROR_FORMAT";
    case SH_ERROR_TIMEOUT: return "SH_ERROR_TIMEOUT";
    case SH_ERROR_NOT_READY: return "SH_ERROR_NOT_READY";
    case SH_ERROR_LIMIT: return "SH_ERROR_LIMIT";
    default: return "unknown result";
  }
}

SH_API const char* SH_CALL sh_segment_name(sh_segment segment) {
  return steadyhand::segment_name(segment);
}

SH_API const char* SH_CALL sh_source_state_name(sh_source_state state) {
  return steadyhand::source_state_name(steadyhand::raw_enum(state));
}

SH_API sh_result SH_CALL sh_segment_from_name(const char* name, sh_segment* out) {
  return guard([&] {
    require(name, "name");
    require(out, "out_segment");
    int i = steadyhand::segment_from_name(name);
    if (i >= 0) {
      *out = static_cast<sh_segment>(i);
      return SH_OK;
    }
    throw Error(SH_ERROR_NOT_FOUND, std::string("no segment named '") + name + "'");
  });
}

SH_API uint32_t SH_CALL sh_get_struct_size(sh_struct_type type) {
  switch (steadyhand::raw_enum(type)) {
    case SH_STRUCT_POSE: return sizeof(sh_pose);
    case SH_STRUCT_HAND_POSE: return sizeof(sh_hand_pose);
    case SH_STRUCT_TRACKER_DESC: return sizeof(sh_tracker_desc);
    case SH_STRUCT_CHANNEL_INFO: return sizeof(sh_channel_info);
    case SH_STRUCT_CHANNEL_STATE: return sizeof(sh_channel_state);
    case SH_STRUCT_SOURCE_STATUS: return sizeof(sh_source_status);
    case SH_STRUCT_EVENT: return sizeof(sh_event);
    case SH_STRUCT_FILTER_PARAMS: return sizeof(sh_filter_params);
    case SH_STRUCT_FILTER_STATE: return sizeof(sh_filter_state);
    case SH_STRUCT_RECORDING_STATUS: return sizeof(sh_recording_status);
    case SH_STRUCT_CHANNEL_STATISTICS: return sizeof(sh_channel_statistics);
    case SH_STRUCT_OUTPUT_STATUS: return sizeof(sh_output_status);
    case SH_STRUCT_RECORDING_INFO: return sizeof(sh_recording_info);
    case SH_STRUCT_RECORDED_IMU_SAMPLE: return sizeof(sh_recorded_imu_sample);
    case SH_STRUCT_RECORDED_POSITION_SAMPLE: return sizeof(sh_recorded_position_sample);
    case SH_STRUCT_RECORDING_DAMAGE: return sizeof(sh_recording_damage);
    case SH_STRUCT_CUBE_TASK_DESC: return sizeof(sh_cube_task_desc);
    case SH_STRUCT_CUBE_TASK_STATE: return sizeof(sh_cube_task_state);
    case SH_STRUCT_CUBE_TRIAL: return sizeof(sh_cube_trial);
    case SH_STRUCT_CUBE_SUMMARY: return sizeof(sh_cube_summary);
    case SH_STRUCT_SERIAL_PORT_INFO: return sizeof(sh_serial_port_info);
    default: return 0;
  }
}

SH_API sh_result SH_CALL sh_enumerate_serial_ports(uint32_t capacity, uint32_t* out_count,
                                                   sh_serial_port_info* out_ports) {
  if (out_count) *out_count = 0;
  return guard([&] {
    require(out_count, "out_count");
    if (capacity > 0) require(out_ports, "out_ports");
    std::vector<sh_serial_port_info> list;
    for (const auto& e : steadyhand::list_serial_ports_now()) list.push_back(to_abi(e));
    write_array(list, capacity, out_count, out_ports, "out_ports", "serial ports");
    return SH_OK;
  });
}

}  // extern "C"
