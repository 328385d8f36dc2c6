// The ABI's caller-buffer convention: a first call with no buffer asks for the length
// (BUFFER_TOO_SMALL + *len), a second call fills an array of exactly that length.
using System;

namespace Appg
{
    internal delegate int Fill<T>(T[] buf, UIntPtr capacity, out UIntPtr len, out IntPtr err);

    internal delegate int Fill2<A, B>(A[] a, UIntPtr aCapacity, out UIntPtr aLen, B[] b, UIntPtr bCapacity,
        out UIntPtr bLen, out IntPtr err);

    internal static class Buffers
    {
        internal static T[] Read<T>(Fill<T> fill)
        {
            UIntPtr len;
            IntPtr err;
            int status = fill(null, UIntPtr.Zero, out len, out err);
            if (status == (int)Status.Ok)
            {
                Errors.Check(status, err);
                return new T[0];
            }
            if (status != (int)Status.BufferTooSmall) throw Errors.Take(status, err);
            Native.appg_error_free(err);
            var buf = new T[Length(len)];
            Errors.Check(fill(buf, len, out len, out err), err);
            return buf;
        }

        /// <summary>Both arrays of a values + offsets result.</summary>
        internal static void Read<A, B>(Fill2<A, B> fill, out A[] a, out B[] b)
        {
            UIntPtr aLen, bLen;
            IntPtr err;
            int status = fill(null, UIntPtr.Zero, out aLen, null, UIntPtr.Zero, out bLen, out err);
            if (status != (int)Status.Ok && status != (int)Status.BufferTooSmall) throw Errors.Take(status, err);
            Native.appg_error_free(err);
            a = new A[Length(aLen)];
            b = new B[Length(bLen)];
            Errors.Check(fill(a, aLen, out aLen, b, bLen, out bLen, out err), err);
        }

        internal static int Length(UIntPtr n) => checked((int)n.ToUInt64());

        internal static UIntPtr Size(Array a) => new UIntPtr(a == null ? 0u : (uint)a.Length);

        internal static UIntPtr Size(int n) => new UIntPtr(checked((uint)n));
    }
}
