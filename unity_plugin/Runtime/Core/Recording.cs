using System;
using System.Runtime.InteropServices;
using System.Text;
using Steadyhand.Interop;

namespace Steadyhand
{
    /// <summary>A recording read into memory (sh_recording_open): its channels, raw samples and
    /// damaged regions, for tools that analyse sessions. Thread-safe for reads; Dispose frees
    /// it. Poses from a recording: a Tracker with "replay:FILE?speed=step".</summary>
    public sealed class Recording : IDisposable
    {
        private IntPtr _h;

        public Recording(string path)
        {
            Library.Check(NativeMethods.sh_recording_open(Utf8.ToNative(path), out _h), "sh_recording_open");
        }

        private IntPtr H
        {
            get
            {
                if (_h == IntPtr.Zero)
                    throw new ObjectDisposedException("Recording");
                return _h;
            }
        }

        public RecordingInfo GetInfo()
        {
            var info = new RecordingInfo();
            info.StructSize = (uint)Marshal.SizeOf(typeof(RecordingInfo));
            Library.Check(NativeMethods.sh_recording_get_info(H, ref info), "sh_recording_get_info");
            return info;
        }

        /// <summary>The session record's JSON (settings, filter parameters, your metadata).</summary>
        public string GetMetadataJson()
        {
            uint size;
            NativeMethods.sh_recording_get_metadata(H, null, 0, out size);
            var buffer = new byte[size];
            Library.Check(NativeMethods.sh_recording_get_metadata(H, buffer, size, out size),
                          "sh_recording_get_metadata");
            return Encoding.UTF8.GetString(buffer, 0, (int)size - 1);
        }

        public ChannelInfo[] GetChannels()
        {
            uint count;
            NativeMethods.sh_recording_enumerate_channels(H, 0, out count, null);
            var list = new ChannelInfo[count];
            for (int i = 0; i < list.Length; ++i)
                list[i].StructSize = (uint)Marshal.SizeOf(typeof(ChannelInfo));
            Library.Check(NativeMethods.sh_recording_enumerate_channels(H, count, out count, list),
                          "sh_recording_enumerate_channels");
            return list;
        }

        /// <summary>Every IMU sample of a channel, in file order.</summary>
        public RecordedImuSample[] GetImuSamples(uint channel)
        {
            uint n;
            ulong total;
            Library.Check(NativeMethods.sh_recording_get_imu_samples(H, channel, 0, 0, out n, out total, null),
                          "sh_recording_get_imu_samples");
            var samples = new RecordedImuSample[total];
            Library.Check(NativeMethods.sh_recording_get_imu_samples(H, channel, 0, (uint)total, out n,
                                                                     out total, samples),
                          "sh_recording_get_imu_samples");
            return samples;
        }

        /// <summary>Every optical frame of a position or rigid-body channel, in file order.</summary>
        public RecordedPositionSample[] GetPositionSamples(uint channel)
        {
            uint n;
            ulong total;
            Library.Check(NativeMethods.sh_recording_get_position_samples(H, channel, 0, 0, out n, out total, null),
                          "sh_recording_get_position_samples");
            var samples = new RecordedPositionSample[total];
            Library.Check(NativeMethods.sh_recording_get_position_samples(H, channel, 0, (uint)total, out n,
                                                                          out total, samples),
                          "sh_recording_get_position_samples");
            return samples;
        }

        public RecordingDamage GetDamage(uint index)
        {
            RecordingDamage d;
            Library.Check(NativeMethods.sh_recording_get_damage(H, index, out d), "sh_recording_get_damage");
            return d;
        }

        public void Dispose()
        {
            if (_h != IntPtr.Zero)
            {
                NativeMethods.sh_recording_close(_h);
                _h = IntPtr.Zero;
            }
        }
    }
}
