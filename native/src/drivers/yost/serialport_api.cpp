#include "drivers/yost/serialport_api.hpp"

#include <dlfcn.h>

#include <vector>

namespace steadyhand::yost {
namespace {

struct Loaded {
  SerialPortApi api{};
  bool ok = false;
  std::string from;
  std::string error;
};

const char kAnchor = 0;  // an object of ours: dladdr() names the binary that holds it

std::string own_folder() {
  Dl_info info{};
  if (dladdr(&kAnchor, &info) == 0 || info.dli_fname == nullptr) return "";
  std::string f = info.dli_fname;
  size_t slash = f.rfind('/');
  return slash == std::string::npos ? "" : f.substr(0, slash + 1);
}

template <typename F>
bool bind(void* lib, const char* name, F& out, std::string& missing) {
  void* sym = dlsym(lib, name);
  if (sym == nullptr) {
    if (!missing.empty()) missing += ", ";
    missing += name;
    return false;
  }
  out = reinterpret_cast<F>(sym);
  return true;
}

bool bind_all(void* lib, SerialPortApi& a, std::string& missing) {
  bool ok = true;
  ok &= bind(lib, "sp_get_port_by_name", a.get_port_by_name, missing);
  ok &= bind(lib, "sp_free_port", a.free_port, missing);
  ok &= bind(lib, "sp_list_ports", a.list_ports, missing);
  ok &= bind(lib, "sp_free_port_list", a.free_port_list, missing);
  ok &= bind(lib, "sp_open", a.open, missing);
  ok &= bind(lib, "sp_close", a.close, missing);
  ok &= bind(lib, "sp_get_port_name", a.get_port_name, missing);
  ok &= bind(lib, "sp_get_port_description", a.get_port_description, missing);
  ok &= bind(lib, "sp_get_port_transport", a.get_port_transport, missing);
  ok &= bind(lib, "sp_get_port_usb_vid_pid", a.get_port_usb_vid_pid, missing);
  ok &= bind(lib, "sp_get_port_usb_serial", a.get_port_usb_serial, missing);
  ok &= bind(lib, "sp_get_port_handle", a.get_port_handle, missing);
  ok &= bind(lib, "sp_set_baudrate", a.set_baudrate, missing);
  ok &= bind(lib, "sp_set_bits", a.set_bits, missing);
  ok &= bind(lib, "sp_set_parity", a.set_parity, missing);
  ok &= bind(lib, "sp_set_stopbits", a.set_stopbits, missing);
  ok &= bind(lib, "sp_set_flowcontrol", a.set_flowcontrol, missing);
  ok &= bind(lib, "sp_set_dtr", a.set_dtr, missing);
  ok &= bind(lib, "sp_nonblocking_read", a.nonblocking_read, missing);
  ok &= bind(lib, "sp_blocking_write", a.blocking_write, missing);
  ok &= bind(lib, "sp_input_waiting", a.input_waiting, missing);
  ok &= bind(lib, "sp_flush", a.flush, missing);
  ok &= bind(lib, "sp_last_error_message", a.last_error_message, missing);
  ok &= bind(lib, "sp_free_error_message", a.free_error_message, missing);
  return ok;
}

Loaded load() {
  Loaded l;
  std::vector<std::string> candidates;
  std::string dir = own_folder();
  if (!dir.empty()) {
    candidates.push_back(dir + "libserialport.so");
    candidates.push_back(dir + "libserialport.so.0");
    candidates.push_back(dir + "../lib/libserialport.so.0");
  }
  candidates.push_back("libserialport.so.0");  // the system's, by its soname
  std::string tried;
  for (const std::string& c : candidates) {
    void* lib = dlopen(c.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (lib == nullptr) {
      const char* why = dlerror();
      if (c.find('/') == std::string::npos ||
          (why && std::string(why).find("No such file") == std::string::npos)) {
        tried += "\n  " + c + ": " + (why ? why : "cannot be loaded");
      } else {
        tried += "\n  " + c + ": no such file";
      }
      continue;
    }
    std::string missing;
    if (!bind_all(lib, l.api, missing)) {
      tried += "\n  " + c + ": lacks " + missing;
      dlclose(lib);
      continue;
    }
    l.ok = true;
    l.from = c;
    return l;  // stays loaded for the life of the process
  }
  l.error =
      "libserialport not found (the Yost driver's serialport transport and the port list "
      "need it; ship libserialport.so beside the steadyhand library or install "
      "libserialport0); tried:" +
      tried;
  return l;
}

const Loaded& loaded() {
  static const Loaded l = load();
  return l;
}

}  // namespace

const SerialPortApi* serialport_api() noexcept {
  try {
    const Loaded& l = loaded();
    return l.ok ? &l.api : nullptr;
  } catch (...) {
    return nullptr;
  }
}

std::string serialport_load_error() { return loaded().error; }

std::string serialport_loaded_from() { return loaded().from; }

}  // namespace steadyhand::yost
