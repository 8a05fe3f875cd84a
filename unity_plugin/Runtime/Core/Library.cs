// steadyhand — library-wide calls: versions, result names, clock, segment names, errors.
// SPDX-License-Identifier: MIT
// Plain C# (C# 7.2, no UnityEngine): compiled by Unity and by Mono's mcs in CI.
using System;
using Steadyhand.Interop;

namespace Steadyhand
{
    /// <summary>A failed steadyhand call: the result code and the library's own message.</summary>
    public class SteadyhandException : Exception
    {
        public SteadyhandException(Result result, string operation, string nativeMessage)
            : base(Format(result, operation, nativeMessage))
        {
            Result = result;
            Operation = operation;
            NativeMessage = nativeMessage ?? string.Empty;
        }

        /// <summary>The sh_result code.</summary>
        public Result Result { get; private set; }
        /// <summary>The C function that failed ("sh_tracker_add_source").</summary>
        public string Operation { get; private set; }
        /// <summary>sh_get_last_error_message() right after the failure.</summary>
        public string NativeMessage { get; private set; }

        private static string Format(Result result, string operation, string nativeMessage)
        {
            string name = Library.ResultName(result);
            return string.IsNullOrEmpty(nativeMessage)
                       ? string.Format("{0}: {1}", operation, name)
                       : string.Format("{0}: {1}: {2}", operation, name, nativeMessage);
        }
    }

    public static class Library
    {
        /// <summary>The version of this binding (= package.json, = the CMake project version).</summary>
        public const string BindingVersion = "0.2.0";
        public const int BindingVersionMajor = 0;
        public const int BindingVersionMinor = 2;

        /// <summary>SH_MAKE_API_VERSION(major, minor).</summary>
        public static uint MakeApiVersion(int major, int minor)
        {
            return ((uint)major << 16) | (uint)minor;
        }

        /// <summary>The API version this binding was written against; put into every descriptor.</summary>
        public static uint BindingApiVersion
        {
            get { return MakeApiVersion(BindingVersionMajor, BindingVersionMinor); }
        }

        /// <summary>sh_get_api_version() of the loaded library.</summary>
        public static uint NativeApiVersion
        {
            get { return NativeMethods.sh_get_api_version(); }
        }

        /// <summary>sh_get_version_string() of the loaded library ("0.2.0").</summary>
        public static string NativeVersion
        {
            get { return Utf8.FromPtr(NativeMethods.sh_get_version_string()); }
        }

        /// <summary>
        /// True when the loaded library accepts this binding: same major version, and the binding's
        /// minor not newer than the library's (the rule sh_tracker_create enforces).
        /// </summary>
        public static bool IsCompatible(out string message)
        {
            uint native = NativeApiVersion;
            uint mine = BindingApiVersion;
            bool ok = (native >> 16) == (mine >> 16) && (mine & 0xFFFF) <= (native & 0xFFFF);
            message = string.Format("binding {0} (API {1}.{2}), native library {3} (API {4}.{5})",
                                    BindingVersion, mine >> 16, mine & 0xFFFF, NativeVersion,
                                    native >> 16, native & 0xFFFF);
            return ok;
        }

        /// <summary>sh_result_string: "SH_ERROR_URI".</summary>
        public static string ResultName(Result result)
        {
            return Utf8.FromPtr(NativeMethods.sh_result_string(result));
        }

        /// <summary>sh_get_last_error_message() of this thread ("" if none).</summary>
        public static string LastErrorMessage()
        {
            return Utf8.FromPtr(NativeMethods.sh_get_last_error_message()) ?? string.Empty;
        }

        /// <summary>The tracker clock (CLOCK_MONOTONIC), ns.</summary>
        public static long TimeNs()
        {
            return NativeMethods.sh_get_time_ns();
        }

        /// <summary>The lowercase OpenXR name of a segment ("index_proximal").</summary>
        public static string SegmentName(Segment segment)
        {
            string s = Utf8.FromPtr(NativeMethods.sh_segment_name(segment));
            if (s == null)
                throw new ArgumentOutOfRangeException("segment", "no such segment: " + (int)segment);
            return s;
        }

        /// <summary>The lowercase name of a source state ("connected"); the number if unknown.</summary>
        public static string SourceStateName(SourceState state)
        {
            string s = Utf8.FromPtr(NativeMethods.sh_source_state_name(state));
            return s ?? ((int)state).ToString();
        }

        /// <summary>Looks a segment up by its lowercase name.</summary>
        public static bool TryParseSegment(string name, out Segment segment)
        {
            segment = Segment.None;
            if (name == null)
                return false;
            return NativeMethods.sh_segment_from_name(Utf8.ToNative(name), out segment) == Result.Ok;
        }

        /// <summary>sizeof a boundary struct as the loaded library was compiled (0 if unknown).</summary>
        public static int NativeStructSize(StructType type)
        {
            return (int)NativeMethods.sh_get_struct_size(type);
        }

        /// <summary>Throws a <see cref="SteadyhandException"/> with the native message on failure.</summary>
        internal static void Check(Result result, string operation)
        {
            if ((int)result < 0)
                throw new SteadyhandException(result, operation, LastErrorMessage());
        }
    }
}
