// sh_enumerate_serial_ports: the machine's serial ports through the public API (the demo's
// source panel and `steadyhand list`). What ports a machine has is not known here, so these
// tests check what holds on any machine: the two-call idiom, the entries' form, that a
// pseudo-terminal (the emulator's kind of port) is never listed, and the misuse of the call.
#include <pty.h>
#include <unistd.h>

#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "steadyhand/steadyhand.h"

namespace {

std::vector<sh_serial_port_info> list_ports() {
  uint32_t n = 0;
  // Counting: SH_OK when there is none, else SH_ERROR_SIZE_INSUFFICIENT with the count.
  sh_result r = sh_enumerate_serial_ports(0, &n, nullptr);
  EXPECT_TRUE(r == (n == 0 ? SH_OK : SH_ERROR_SIZE_INSUFFICIENT)) << sh_get_last_error_message();
  std::vector<sh_serial_port_info> v(n + 8);
  for (auto& p : v) p.struct_size = sizeof p;
  EXPECT_EQ(sh_enumerate_serial_ports(static_cast<uint32_t>(v.size()), &n, v.data()), SH_OK)
      << sh_get_last_error_message();
  v.resize(n);
  return v;
}

TEST(SerialPorts, EntriesAreWellFormedAndYostMarksFollowTheVendorId) {
  for (const auto& p : list_ports()) {
    EXPECT_EQ(p.struct_size, sizeof p);
    ASSERT_NE(std::memchr(p.path, 0, sizeof p.path), nullptr);
    EXPECT_GT(std::strlen(p.path), 0u);
    EXPECT_NE(std::memchr(p.description, 0, sizeof p.description), nullptr);
    EXPECT_NE(std::memchr(p.serial_number, 0, sizeof p.serial_number), nullptr);
    if (p.flags & SH_SERIAL_PORT_YOST) {
      EXPECT_TRUE(p.flags & SH_SERIAL_PORT_USB) << p.path;
      EXPECT_EQ(p.usb_vid, 0x2476) << p.path;
    }
    if (!(p.flags & SH_SERIAL_PORT_USB)) {
      EXPECT_EQ(p.usb_vid, 0) << p.path;
    }
    std::printf("port %s  '%s'  flags 0x%x\n", p.path, p.description, p.flags);
  }
}

TEST(SerialPorts, APseudoTerminalIsNeverListed) {
  int master = -1, slave = -1;
  char name[256] = {};
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  for (const auto& p : list_ports()) EXPECT_STRNE(p.path, name);
  close(slave);
  close(master);
}

TEST(SerialPorts, MisuseIsRefusedWithAClearError) {
  EXPECT_EQ(sh_enumerate_serial_ports(0, nullptr, nullptr), SH_ERROR_INVALID_ARGUMENT);
  uint32_t n = 99;
  EXPECT_EQ(sh_enumerate_serial_ports(4, &n, nullptr), SH_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(sh_get_last_error_message()).find("out_ports"), std::string::npos);
  // A struct_size below the first released layout is refused before anything is written
  // (only checked when there is an entry to write).
  uint32_t count = static_cast<uint32_t>(list_ports().size());
  if (count > 0) {
    std::vector<sh_serial_port_info> v(count);
    v[0].struct_size = 8;
    EXPECT_EQ(sh_enumerate_serial_ports(count, &n, v.data()), SH_ERROR_STRUCT_SIZE);
    // Too small an array: the count is told, the first entries are written.
    for (auto& p : v) p.struct_size = sizeof p;
    v[count - 1].path[0] = '#';
    EXPECT_EQ(sh_enumerate_serial_ports(count - 1, &n, v.data()), SH_ERROR_SIZE_INSUFFICIENT);
    EXPECT_EQ(n, count);
    EXPECT_EQ(v[count - 1].path[0], '#');  // beyond capacity: untouched
  }
  EXPECT_EQ(sh_get_struct_size(SH_STRUCT_SERIAL_PORT_INFO), sizeof(sh_serial_port_info));
}

}  // namespace
