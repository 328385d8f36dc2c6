using System;
using System.Runtime.InteropServices;
using System.Text;

namespace Appg
{
    /// <summary>The C ABI's appg_status numbers (never renumbered; new ones are appended).</summary>
    public enum Status
    {
        Ok = 0,
        NullArgument = 1,
        InvalidArgument = 2,
        InvalidMesh = 3,
        Io = 4,
        Parse = 5,
        Topology = 6,
        SolverFailed = 7,
        Cancelled = 8,
        BufferTooSmall = 9,
        Panic = 10,
        EmptyResult = 11,
    }

    /// <summary>A failed appg call: the status and the library's message naming what was wrong and where.</summary>
    public class AppgException : Exception
    {
        public Status Status { get; }

        /// <summary>The C constant's name, e.g. "APPG_STATUS_INVALID_MESH".</summary>
        public string StatusName { get; }

        public AppgException(Status status, string statusName, string message) : base(message)
        {
            Status = status;
            StatusName = statusName;
        }

        public override string ToString() => StatusName + ": " + Message;
    }

    /// <summary>Turns a status + error object into an exception, always freeing the error object.</summary>
    internal static class Errors
    {
        internal static void Check(int status, IntPtr err)
        {
            if (status == (int)Status.Ok)
            {
                Native.appg_error_free(err); // NULL on success; freeing is a no-op then
                return;
            }
            throw Take(status, err);
        }

        /// <summary>The exception for a failed call; frees `err`.</summary>
        internal static AppgException Take(int status, IntPtr err)
        {
            try
            {
                string message = err == IntPtr.Zero ? "(no message)" : Utf8.FromNative(Native.appg_error_message(err));
                return new AppgException((Status)status, Utf8.FromNative(Native.appg_status_str(status)), message);
            }
            finally
            {
                Native.appg_error_free(err);
            }
        }
    }

    /// <summary>UTF-8 text to and from the ABI (Marshal's ANSI strings are not UTF-8 on Windows).</summary>
    internal static class Utf8
    {
        internal static string FromNative(IntPtr p)
        {
            if (p == IntPtr.Zero) return "";
            int n = 0;
            while (Marshal.ReadByte(p, n) != 0) n++;
            var bytes = new byte[n];
            Marshal.Copy(p, bytes, 0, n);
            return Encoding.UTF8.GetString(bytes);
        }

        /// <summary>A NUL-terminated UTF-8 buffer filled by the library (`len` counts the NUL).</summary>
        internal static string FromBuffer(byte[] text)
        {
            int n = Array.IndexOf(text, (byte)0);
            return Encoding.UTF8.GetString(text, 0, n < 0 ? text.Length : n);
        }

        /// <summary>A NUL-terminated UTF-8 copy of `s` to pass as `const char *`.</summary>
        internal static byte[] ToNative(string s)
        {
            var bytes = Encoding.UTF8.GetBytes(s);
            var z = new byte[bytes.Length + 1];
            Buffer.BlockCopy(bytes, 0, z, 0, bytes.Length);
            return z;
        }
    }
}
