// The Win32 serial transport (libserialport has no mingw build here): CreateFileA on
// \\.\COMn, SetCommState at the URI's baud 8N1 without flow control, SetCommTimeouts for
// timed reads and writes (no overlapped I/O: one thread owns the port and every call returns
// within its timeout), PurgeComm for flush, ClearCommError after a failed call. Port names:
// "COM5", "com5" and "\\.\COM5" all open \\.\COM5 (the prefix is needed from COM10 on).
// Under Wine a COM port is a link <WINEPREFIX>/dosdevices/comN -> /dev/pts/M or /dev/ttyACM0.
#include <windows.h>

#include <algorithm>
#include <cctype>
#include <vector>

#include "drivers/yost/transport.hpp"

namespace steadyhand::yost {
namespace {

std::string win32_message(DWORD code) {
  char buf[256] = {0};
  DWORD n = FormatMessageA(FORMAT_MESSAGE_FROM_SYSTEM | FORMAT_MESSAGE_IGNORE_INSERTS, nullptr,
                           code, 0, buf, sizeof buf, nullptr);
  while (n > 0 && (buf[n - 1] == '\r' || buf[n - 1] == '\n' || buf[n - 1] == ' ')) buf[--n] = 0;
  return (n > 0 ? std::string(buf, n) : std::string("error")) + " (" + std::to_string(code) + ")";
}

/// The errors that mean the device is not there (never was, or was unplugged).
bool is_gone(DWORD code) {
  return code == ERROR_FILE_NOT_FOUND || code == ERROR_PATH_NOT_FOUND ||
         code == ERROR_DEVICE_NOT_CONNECTED || code == ERROR_BAD_COMMAND ||
         code == ERROR_GEN_FAILURE || code == ERROR_OPERATION_ABORTED ||
         code == ERROR_ACCESS_DENIED /* a vanished USB CDC port */;
}

class Win32SerialTransport final : public Transport {
 public:
  ~Win32SerialTransport() override { close(); }

  void open(const std::string& path, int baud) override {
    close();
    HANDLE h = CreateFileA(path.c_str(), GENERIC_READ | GENERIC_WRITE, 0, nullptr, OPEN_EXISTING,
                           FILE_ATTRIBUTE_NORMAL, nullptr);
    if (h == INVALID_HANDLE_VALUE) {
      DWORD e = GetLastError();
      // ACCESS_DENIED at open time is "in use by another program", not unplugged.
      throw TransportError("cannot open " + path + ": " + win32_message(e),
                           e == ERROR_FILE_NOT_FOUND || e == ERROR_PATH_NOT_FOUND);
    }
    DCB dcb{};
    dcb.DCBlength = sizeof dcb;
    if (!GetCommState(h, &dcb)) {
      DWORD e = GetLastError();
      CloseHandle(h);
      throw TransportError(path + " is not a serial port: " + win32_message(e), false);
    }
    dcb.BaudRate = static_cast<DWORD>(baud);
    dcb.ByteSize = 8;
    dcb.Parity = NOPARITY;
    dcb.StopBits = ONESTOPBIT;
    dcb.fBinary = TRUE;
    dcb.fParity = FALSE;
    dcb.fOutxCtsFlow = FALSE;
    dcb.fOutxDsrFlow = FALSE;
    dcb.fDtrControl = DTR_CONTROL_ENABLE;  // USB CDC devices (the 3-Space) want DTR up
    dcb.fDsrSensitivity = FALSE;
    dcb.fOutX = FALSE;
    dcb.fInX = FALSE;
    dcb.fErrorChar = FALSE;
    dcb.fNull = FALSE;
    dcb.fRtsControl = RTS_CONTROL_ENABLE;
    dcb.fAbortOnError = FALSE;
    if (!SetCommState(h, &dcb)) {
      DWORD e = GetLastError();
      CloseHandle(h);
      throw TransportError("cannot configure " + path + ": " + win32_message(e), false);
    }
    (void)SetupComm(h, 1 << 16, 1 << 12);  // driver buffers: a hint, may be ignored
    (void)PurgeComm(h, PURGE_RXCLEAR | PURGE_TXCLEAR);
    h_ = h;
    read_timeout_ms_ = -1;
  }

  void close() noexcept override {
    if (h_ != INVALID_HANDLE_VALUE) CloseHandle(h_);
    h_ = INVALID_HANDLE_VALUE;
  }

  bool is_open() const noexcept override { return h_ != INVALID_HANDLE_VALUE; }

  ReadResult read(uint8_t* buf, size_t cap, int timeout_ms) override {
    ReadResult r;
    if (h_ == INVALID_HANDLE_VALUE) {
      r.status = ReadStatus::HangUp;
      return r;
    }
    if (!set_read_timeout(timeout_ms)) {
      r.status = ReadStatus::HangUp;
      return r;
    }
    DWORD got = 0;
    const DWORD want = static_cast<DWORD>(std::min<size_t>(cap, 1u << 20));
    if (!ReadFile(h_, buf, want, &got, nullptr)) {
      DWORD e = GetLastError();
      clear_errors();
      if (is_gone(e)) r.status = ReadStatus::HangUp;
      return r;  // a line error (framing, overrun) is not a hang-up: cleared, read again
    }
    if (got > 0) {
      r.status = ReadStatus::Data;
      r.bytes = got;
    }
    return r;  // 0 bytes: the timeout passed with nothing to read
  }

  void write_all(const uint8_t* data, size_t n, int timeout_ms) override {
    if (h_ == INVALID_HANDLE_VALUE) throw TransportError("port closed", false);
    COMMTIMEOUTS t = read_timeouts(read_timeout_ms_ < 0 ? 0 : read_timeout_ms_);
    t.WriteTotalTimeoutConstant = static_cast<DWORD>(timeout_ms < 1 ? 1 : timeout_ms);
    t.WriteTotalTimeoutMultiplier = 0;
    if (!SetCommTimeouts(h_, &t)) {
      DWORD e = GetLastError();
      throw TransportError("cannot set write timeout: " + win32_message(e), is_gone(e));
    }
    size_t done = 0;
    while (done < n) {
      DWORD w = 0;
      const DWORD chunk = static_cast<DWORD>(std::min<size_t>(n - done, 1u << 16));
      if (!WriteFile(h_, data + done, chunk, &w, nullptr)) {
        DWORD e = GetLastError();
        clear_errors();
        throw TransportError("write failed: " + win32_message(e), is_gone(e));
      }
      if (w == 0) throw TransportError("write timed out", false);
      done += w;
    }
  }

  void flush() noexcept override {
    if (h_ != INVALID_HANDLE_VALUE) {
      (void)PurgeComm(h_, PURGE_RXCLEAR | PURGE_TXCLEAR | PURGE_RXABORT | PURGE_TXABORT);
    }
  }

  const char* name() const noexcept override { return "win32"; }

 private:
  /// ReadFile returns at once with what is queued, or waits up to ms for the first byte
  /// (MAXDWORD/MAXDWORD/ms, the documented "return when anything arrives" setting).
  static COMMTIMEOUTS read_timeouts(int ms) {
    COMMTIMEOUTS t{};
    if (ms <= 0) {
      t.ReadIntervalTimeout = MAXDWORD;  // with both totals 0: never wait
    } else {
      t.ReadIntervalTimeout = MAXDWORD;
      t.ReadTotalTimeoutMultiplier = MAXDWORD;
      t.ReadTotalTimeoutConstant = static_cast<DWORD>(ms);
    }
    return t;
  }

  bool set_read_timeout(int ms) {
    if (ms == read_timeout_ms_) return true;
    COMMTIMEOUTS t = read_timeouts(ms);
    if (!SetCommTimeouts(h_, &t)) return false;
    read_timeout_ms_ = ms;
    return true;
  }

  void clear_errors() noexcept {
    DWORD errors = 0;
    COMSTAT st{};
    (void)ClearCommError(h_, &errors, &st);
  }

  HANDLE h_ = INVALID_HANDLE_VALUE;
  int read_timeout_ms_ = -1;  ///< what SetCommTimeouts holds for reads (-1: unknown)
};

}  // namespace

std::unique_ptr<Transport> make_win32_transport() {
  return std::make_unique<Win32SerialTransport>();
}

std::string resolve_port_path(const std::string& path) {
  // "COM5", "com5", "\\.\COM5", "//./COM5" -> "\\.\COM5"; anything else is used as given
  // (CreateFile then says whether it exists).
  std::string p = path;
  if (p.rfind("\\\\.\\", 0) == 0 || p.rfind("//./", 0) == 0) p = p.substr(4);
  std::string upper = p;
  std::transform(upper.begin(), upper.end(), upper.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::toupper(ch)); });
  if (upper.size() > 3 && upper.compare(0, 3, "COM") == 0 &&
      std::all_of(upper.begin() + 3, upper.end(),
                  [](unsigned char ch) { return std::isdigit(ch); }))
    return "\\\\.\\" + upper;
  return path;
}

bool is_pty_path(const std::string& resolved) {
  (void)resolved;
  return false;
}

std::vector<std::string> list_serial_ports() {
  // HKLM\HARDWARE\DEVICEMAP\SERIALCOMM: one value per present port, its data the COM name.
  // (Wine fills it from the dosdevices com links at wineboot and on each start.)
  std::vector<std::string> out;
  HKEY key = nullptr;
  if (RegOpenKeyExA(HKEY_LOCAL_MACHINE, "HARDWARE\\DEVICEMAP\\SERIALCOMM", 0, KEY_READ, &key) !=
      ERROR_SUCCESS)
    return out;
  for (DWORD i = 0;; ++i) {
    char name[256];
    DWORD name_len = sizeof name;
    BYTE data[256];
    DWORD data_len = sizeof data - 1;
    DWORD type = 0;
    LONG rc = RegEnumValueA(key, i, name, &name_len, nullptr, &type, data, &data_len);
    if (rc == ERROR_NO_MORE_ITEMS) break;
    if (rc != ERROR_SUCCESS || type != REG_SZ) continue;
    data[data_len] = 0;
    out.emplace_back(reinterpret_cast<const char*>(data));
  }
  RegCloseKey(key);
  // Ports the registry does not list (a dosdevices link made after Wine started, a driver that
  // does not write SERIALCOMM): every COMn the object manager knows.
  for (int n = 1; n <= 255; ++n) {
    std::string com = "COM" + std::to_string(n);
    char target[512];
    if (QueryDosDeviceA(com.c_str(), target, sizeof target) != 0 &&
        std::find(out.begin(), out.end(), com) == out.end())
      out.push_back(com);
  }
  std::sort(out.begin(), out.end(), [](const std::string& a, const std::string& b) {
    return a.size() != b.size() ? a.size() < b.size() : a < b;  // COM2 before COM10
  });
  return out;
}

}  // namespace steadyhand::yost
