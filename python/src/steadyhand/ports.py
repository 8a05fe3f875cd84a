"""The serial ports of this machine (sh_enumerate_serial_ports): where a Yost sensor might be,
for ``yost:PATH?segment=..`` source URIs."""
from __future__ import annotations

import ctypes
from dataclasses import dataclass
from typing import List

from . import _native as n


@dataclass(frozen=True)
class SerialPort:
    """One serial port: ``path`` ("/dev/ttyACM0", "COM3"), ``description`` (the product or
    driver's name, "" if unknown), ``serial_number`` ("" if unknown), the USB ids (0 unless
    ``is_usb``), ``is_yost`` (Yost Labs' vendor id: a 3-Space sensor) and ``is_yost_v3`` (a
    3-Space 3.0 device, which this library cannot drive); ``flags`` is sh_serial_port_flags."""

    path: str
    description: str
    serial_number: str
    usb_vid: int
    usb_pid: int
    flags: int

    @property
    def is_usb(self) -> bool:
        return bool(self.flags & n.SH_SERIAL_PORT_USB)

    @property
    def is_yost(self) -> bool:
        return bool(self.flags & n.SH_SERIAL_PORT_YOST)

    @property
    def is_yost_v3(self) -> bool:
        return bool(self.flags & n.SH_SERIAL_PORT_YOST_V3)


def serial_ports() -> List[SerialPort]:
    """The serial ports present now, in the system's order (Linux: through libserialport, USB
    ids included; Windows: the registry's COM ports, no USB ids). Pseudo-terminals are never
    listed. Raises SteadyhandError if the ports cannot be listed (Linux without libserialport:
    SH_ERROR_UNSUPPORTED, the message says where it looked)."""
    count = ctypes.c_uint32()
    r = n.lib.sh_enumerate_serial_ports(0, ctypes.byref(count), None)
    if r != n.SH_ERROR_SIZE_INSUFFICIENT:
        n.check(r, "sh_enumerate_serial_ports")
    while True:
        capacity = count.value
        infos = (n.SerialPortInfo * capacity)()
        for i in infos:
            i.struct_size = ctypes.sizeof(n.SerialPortInfo)
        r = n.lib.sh_enumerate_serial_ports(capacity, ctypes.byref(count), infos)
        if r == n.SH_ERROR_SIZE_INSUFFICIENT:
            continue  # a port appeared in between
        n.check(r, "sh_enumerate_serial_ports")
        return [SerialPort(p.path.decode(errors="replace"), p.description.decode(errors="replace"),
                           p.serial_number.decode(errors="replace"), p.usb_vid, p.usb_pid, p.flags)
                for p in infos[:min(count.value, capacity)]]
