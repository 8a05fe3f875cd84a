// steadyhand — the serial ports of this machine (sh_enumerate_serial_ports), for a source picker.
// SPDX-License-Identifier: MIT
// Plain C# (C# 7.2, no UnityEngine): compiled by Unity and by Mono's mcs in CI.
using System;
using System.Runtime.InteropServices;
using Steadyhand.Interop;

namespace Steadyhand
{
    /// <summary>One serial port, as sh_serial_port_info gives it (strings already decoded).</summary>
    public sealed class SerialPort
    {
        internal SerialPort(ref SerialPortInfo info)
        {
            Path = info.GetPath();
            Description = info.GetDescription();
            SerialNumber = info.GetSerialNumber();
            UsbVid = info.UsbVid;
            UsbPid = info.UsbPid;
            Flags = info.Flags;
        }

        /// <summary>"/dev/ttyACM0", "COM3": the PATH of a "yost:PATH?segment=.." source URI.</summary>
        public string Path { get; private set; }
        /// <summary>The product or driver's name, "" if unknown.</summary>
        public string Description { get; private set; }
        /// <summary>The USB serial number, "" if unknown.</summary>
        public string SerialNumber { get; private set; }
        /// <summary>USB vendor id when <see cref="IsUsb"/>, else 0.</summary>
        public ushort UsbVid { get; private set; }
        /// <summary>USB product id when <see cref="IsUsb"/>, else 0.</summary>
        public ushort UsbPid { get; private set; }
        public SerialPortFlags Flags { get; private set; }

        public bool IsUsb
        {
            get { return (Flags & SerialPortFlags.Usb) != 0; }
        }

        /// <summary>Yost Labs' USB vendor id: a 3-Space sensor.</summary>
        public bool IsYost
        {
            get { return (Flags & SerialPortFlags.Yost) != 0; }
        }

        /// <summary>A Yost 3-Space 3.0 device, which this library cannot drive.</summary>
        public bool IsYostV3
        {
            get { return (Flags & SerialPortFlags.YostV3) != 0; }
        }

        public override string ToString()
        {
            return string.IsNullOrEmpty(Description) ? Path : Path + " (" + Description + ")";
        }
    }

    public static class SerialPorts
    {
        /// <summary>
        /// The serial ports present now, in the system's order (Linux: through libserialport, USB
        /// ids included; Windows: the registry's COM ports, no USB ids). Pseudo-terminals are
        /// never listed. Throws a <see cref="SteadyhandException"/> with the library's message if
        /// the ports cannot be listed (Linux without libserialport: Result.ErrorUnsupported).
        /// </summary>
        public static SerialPort[] Enumerate()
        {
            uint count;
            Result r = NativeMethods.sh_enumerate_serial_ports(0, out count, null);
            if (r != Result.ErrorSizeInsufficient)
                Library.Check(r, "sh_enumerate_serial_ports");
            while (true)
            {
                var list = new SerialPortInfo[count];
                for (int i = 0; i < list.Length; ++i)
                    list[i].StructSize = (uint)Marshal.SizeOf(typeof(SerialPortInfo));
                uint capacity = count;
                r = NativeMethods.sh_enumerate_serial_ports(capacity, out count, list);
                if (r == Result.ErrorSizeInsufficient)
                    continue;  // a port appeared in between
                Library.Check(r, "sh_enumerate_serial_ports");
                var ports = new SerialPort[Math.Min(count, capacity)];
                for (int i = 0; i < ports.Length; ++i)
                    ports[i] = new SerialPort(ref list[i]);
                return ports;
            }
        }
    }
}
