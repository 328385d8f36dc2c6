// Locating the native library. A Grasshopper .gha is often loaded from a byte array, so it has no
// file location and the OS never looks in the plugin folder: the host calls Library.Init(folder)
// once at load time (GH_AssemblyPriority.PriorityLoad), which binds DllImport("appg") to
// <folder>/appg.dll | libappg.so | libappg.dylib:
//   .NET Core 3+/5+ (Rhino 8): NativeLibrary.SetDllImportResolver, reached by reflection because
//     netstandard2.0 does not declare it;
//   Mono (Rhino 7 on macOS): mono_dllmap_insert, a global DllImport remapping;
//   .NET Framework on Windows (Rhino 7): LoadLibraryW of the full path, after which DllImport finds
//     the loaded module by name.
// Mono binds a P/Invoke stub when the method calling it is JIT-compiled, so Init must run from a
// method that does not itself call appg (PriorityLoad is such a method).
using System;
using System.IO;
using System.Reflection;
using System.Runtime.CompilerServices;
using System.Runtime.InteropServices;

namespace Appg
{
    public static class Library
    {
        private static readonly object Gate = new object();
        private static string loadedPath;

        /// <summary>The full path Init bound the library to, or null before Init.</summary>
        public static string LoadedPath => loadedPath;

        /// <summary>The file name of the native library on this platform.</summary>
        public static string FileName =>
            IsWindows ? "appg.dll" : IsMacOS ? "libappg.dylib" : "libappg.so";

        /// <summary>
        /// Binds the binding to the native library in `directory` and checks its ABI generation.
        /// Idempotent for the same directory; throws if the file is missing, cannot be loaded or was
        /// built for another ABI generation.
        /// </summary>
        public static void Init(string directory)
        {
            if (directory == null) throw new ArgumentNullException(nameof(directory));
            string path = Path.GetFullPath(Path.Combine(directory, FileName));
            lock (Gate)
            {
                if (loadedPath != null)
                {
                    if (loadedPath != path)
                        throw new InvalidOperationException("appg is already bound to " + loadedPath + ", not " + path);
                    return;
                }
                if (!File.Exists(path)) throw new DllNotFoundException("appg native library not found: " + path);
                Bind(path);
                loadedPath = path;
            }
            CheckAbi();
        }

        /// <summary>Binds to the library next to this assembly when the assembly has a location; returns whether it did.</summary>
        public static bool InitFromAssemblyFolder()
        {
            string location = typeof(Library).Assembly.Location;
            if (string.IsNullOrEmpty(location)) return false;
            string dir = Path.GetDirectoryName(location);
            if (!File.Exists(Path.Combine(dir, FileName))) return false;
            Init(dir);
            return true;
        }

        public static string Version => Utf8.FromNative(Native.appg_version());

        public static uint AbiVersion => Native.appg_abi_version();

        /// <summary>The name of a status ("APPG_STATUS_TOPOLOGY").</summary>
        public static string StatusName(Status status) => Utf8.FromNative(Native.appg_status_str((int)status));

        /// <summary>For tests of the panic boundary: throws the AppgException (Status.Panic) an internal bug gives.</summary>
        public static void TestPanic()
        {
            IntPtr err;
            Errors.Check(Native.appg_test_panic(out err), err);
        }

        [MethodImpl(MethodImplOptions.NoInlining)]
        private static void CheckAbi()
        {
            uint abi = Native.appg_abi_version();
            if (abi != Native.AbiVersion)
                throw new InvalidOperationException("appg native library has ABI " + abi + ", this binding needs " + Native.AbiVersion);
        }

        private static void Bind(string path)
        {
            // Mono first: some Mono versions declare NativeLibrary without honouring its resolver.
            if (Type.GetType("Mono.Runtime") != null)
            {
                Mono.mono_dllmap_insert(IntPtr.Zero, Native.Lib, null, path, null);
                return;
            }
            if (TryNetCoreResolver(path)) return;
            if (IsWindows)
            {
                if (Windows.LoadLibraryW(path) == IntPtr.Zero)
                    throw new DllNotFoundException("LoadLibrary failed (" + Marshal.GetLastWin32Error() + "): " + path);
                return;
            }
            throw new PlatformNotSupportedException("no way to bind DllImport to a path on this runtime");
        }

        /// <summary>NativeLibrary.SetDllImportResolver(assembly, resolver) when the runtime has it.</summary>
        private static bool TryNetCoreResolver(string path)
        {
            Type nativeLibrary = Type.GetType("System.Runtime.InteropServices.NativeLibrary");
            Type resolverType = Type.GetType("System.Runtime.InteropServices.DllImportResolver");
            if (nativeLibrary == null || resolverType == null) return false;
            MethodInfo load = nativeLibrary.GetMethod("Load", new[] { typeof(string) });
            MethodInfo set = nativeLibrary.GetMethod("SetDllImportResolver");
            IntPtr module = (IntPtr)load.Invoke(null, new object[] { path });
            var resolver = new Resolver(module);
            Delegate d = Delegate.CreateDelegate(resolverType, resolver, typeof(Resolver).GetMethod(nameof(Resolver.Resolve)));
            set.Invoke(null, new object[] { typeof(Library).Assembly, d });
            return true;
        }

        private sealed class Resolver
        {
            private readonly IntPtr module;

            internal Resolver(IntPtr module)
            {
                this.module = module;
            }

            public IntPtr Resolve(string name, Assembly assembly, DllImportSearchPath? searchPath) =>
                name == Native.Lib ? module : IntPtr.Zero;
        }

        private static bool IsWindows => Path.DirectorySeparatorChar == '\\';

        private static bool IsMacOS =>
            !IsWindows && (Directory.Exists("/System/Library/CoreServices") || Environment.OSVersion.Platform == PlatformID.MacOSX);

        private static class Mono
        {
            [DllImport("__Internal", CallingConvention = CallingConvention.Cdecl)]
            internal static extern void mono_dllmap_insert(IntPtr assembly, string dll, string func, string tdll, string tfunc);
        }

        private static class Windows
        {
            [DllImport("kernel32", CharSet = CharSet.Unicode, SetLastError = true)]
            internal static extern IntPtr LoadLibraryW(string path);
        }
    }
}
