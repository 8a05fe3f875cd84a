"""serial_ports: the machine's serial ports as the C API lists them, never a pseudo-terminal."""
import ctypes
import os
import pty

import steadyhand
from steadyhand import _native as n


def test_serial_ports_are_the_c_apis_list_and_well_formed():
    master, slave = pty.openpty()
    try:
        name = os.ttyname(slave)
        ports = steadyhand.serial_ports()
        count = ctypes.c_uint32()
        r = n.lib.sh_enumerate_serial_ports(0, ctypes.byref(count), None)
        assert r == (n.SH_OK if count.value == 0 else n.SH_ERROR_SIZE_INSUFFICIENT)
        assert len(ports) == count.value
        raw = (n.SerialPortInfo * (count.value + 2))()
        for i in raw:
            i.struct_size = ctypes.sizeof(n.SerialPortInfo)
        assert n.lib.sh_enumerate_serial_ports(len(raw), ctypes.byref(count), raw) == n.SH_OK
        for p, c in zip(ports, raw):
            assert isinstance(p, steadyhand.SerialPort)
            assert (p.path, p.description, p.serial_number) == (
                c.path.decode(), c.description.decode(), c.serial_number.decode())
            assert (p.usb_vid, p.usb_pid, p.flags) == (c.usb_vid, c.usb_pid, c.flags)
            assert p.path and p.path != name
            if p.is_yost:
                assert p.is_usb and p.usb_vid == 0x2476, p
            if not p.is_usb:
                assert p.usb_vid == 0 and p.usb_pid == 0, p
    finally:
        os.close(slave)
        os.close(master)
