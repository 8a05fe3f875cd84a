#include "drivers/yost/port_list.hpp"

#include "base/error.hpp"
#ifdef SH_WITH_YOST
#  include "drivers/yost/device.hpp"
#  include "drivers/yost/transport.hpp"
#  ifndef _WIN32
#    include "drivers/yost/serialport_api.hpp"
#  endif
#endif

namespace steadyhand {

#if !defined(SH_WITH_YOST)

std::vector<SerialPortEntry> list_serial_ports_now() {
  throw Error(SH_ERROR_UNSUPPORTED, "this build has no Yost driver (STEADYHAND_WITH_YOST=OFF)");
}

#elif defined(_WIN32)

std::vector<SerialPortEntry> list_serial_ports_now() {
  std::vector<SerialPortEntry> out;
  for (const std::string& name : yost::list_serial_ports()) {
    SerialPortEntry e;
    e.path = name;
    out.push_back(e);
  }
  return out;
}

#else

std::vector<SerialPortEntry> list_serial_ports_now() {
  const yost::SerialPortApi* sp = yost::serialport_api();
  if (sp == nullptr) throw Error(SH_ERROR_UNSUPPORTED, yost::serialport_load_error());
  sp_port** ports = nullptr;
  if (sp->list_ports(&ports) != SP_OK) {
    char* msg = sp->last_error_message();
    std::string text = std::string("cannot list serial ports: ") + (msg ? msg : "?");
    if (msg) sp->free_error_message(msg);
    throw Error(SH_ERROR_IO, text);
  }
  std::vector<SerialPortEntry> out;
  for (sp_port** p = ports; *p; ++p) {
    SerialPortEntry e;
    const char* name = sp->get_port_name(*p);
    const char* desc = sp->get_port_description(*p);
    e.path = name ? name : "";
    e.description = desc ? desc : "";
    if (sp->get_port_transport(*p) == SP_TRANSPORT_USB) {
      int vid = 0, pid = 0;
      if (sp->get_port_usb_vid_pid(*p, &vid, &pid) == SP_OK) {
        e.usb = true;
        e.usb_vid = vid;
        e.usb_pid = pid;
        e.yost = vid == yost::kYostUsbVendorId;
        e.yost_v3 = e.yost && yost::is_v3_usb_product(pid);
      }
      const char* serial = sp->get_port_usb_serial(*p);
      e.serial = serial ? serial : "";
    }
    if (!e.path.empty()) out.push_back(std::move(e));
  }
  sp->free_port_list(ports);
  return out;
}

#endif

}  // namespace steadyhand
