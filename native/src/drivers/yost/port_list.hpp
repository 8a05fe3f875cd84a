// The serial ports of this machine, for sh_enumerate_serial_ports and `steadyhand list`: on
// Linux through libserialport (loaded lazily, yost/serialport_api.hpp), with USB ids; on
// Windows the COM ports of the registry, without them. Pseudo-terminals are never listed.
#pragma once

#include <string>
#include <vector>

namespace steadyhand {

struct SerialPortEntry {
  std::string path;         ///< "/dev/ttyACM0", "COM3"
  std::string description;  ///< product or driver name, may be empty
  std::string serial;       ///< USB serial number, may be empty
  bool usb = false;         ///< usb_vid / usb_pid are known
  int usb_vid = 0, usb_pid = 0;
  bool yost = false;     ///< Yost Labs' vendor id
  bool yost_v3 = false;  ///< a 3-Space 3.0 device (not supported)
};

/// The ports present now. Throws Error(SH_ERROR_UNSUPPORTED) when the build has no Yost driver
/// or libserialport cannot be loaded (the message says where it looked), Error(SH_ERROR_IO)
/// when the system refuses the listing. Any thread.
std::vector<SerialPortEntry> list_serial_ports_now();

}  // namespace steadyhand
