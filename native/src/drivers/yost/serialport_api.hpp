// libserialport, loaded lazily (dlopen) the first time a serial port is listed or opened.
// Nothing links libserialport: the shipped binaries need only the C library (docs/packaging.md),
// and sim:, natnet:, replay: and the termios transport work without it. Looked for, in order:
// libserialport.so and libserialport.so.0 in the folder of the binary that holds this code (the
// engines' plugin folders ship it there), ../lib/libserialport.so.0 from that folder (the SDK's
// bin/ tool), then the system's libserialport.so.0.
#pragma once

#include <libserialport.h>  // the types and prototypes only; never linked

#include <string>

namespace steadyhand::yost {

struct SerialPortApi {
  decltype(&::sp_get_port_by_name) get_port_by_name;
  decltype(&::sp_free_port) free_port;
  decltype(&::sp_list_ports) list_ports;
  decltype(&::sp_free_port_list) free_port_list;
  decltype(&::sp_open) open;
  decltype(&::sp_close) close;
  decltype(&::sp_get_port_name) get_port_name;
  decltype(&::sp_get_port_description) get_port_description;
  decltype(&::sp_get_port_transport) get_port_transport;
  decltype(&::sp_get_port_usb_vid_pid) get_port_usb_vid_pid;
  decltype(&::sp_get_port_usb_serial) get_port_usb_serial;
  decltype(&::sp_get_port_handle) get_port_handle;
  decltype(&::sp_set_baudrate) set_baudrate;
  decltype(&::sp_set_bits) set_bits;
  decltype(&::sp_set_parity) set_parity;
  decltype(&::sp_set_stopbits) set_stopbits;
  decltype(&::sp_set_flowcontrol) set_flowcontrol;
  decltype(&::sp_set_dtr) set_dtr;
  decltype(&::sp_nonblocking_read) nonblocking_read;
  decltype(&::sp_blocking_write) blocking_write;
  decltype(&::sp_input_waiting) input_waiting;
  decltype(&::sp_flush) flush;
  decltype(&::sp_last_error_message) last_error_message;
  decltype(&::sp_free_error_message) free_error_message;
};

/// The loaded table, or nullptr if no libserialport could be loaded (then
/// serialport_load_error() says where it looked and why). Loads once; thread-safe.
const SerialPortApi* serialport_api() noexcept;

/// "libserialport not found (tried ...: reason)"; empty once loaded.
std::string serialport_load_error();

/// The file the table was loaded from; empty if none.
std::string serialport_loaded_from();

}  // namespace steadyhand::yost
