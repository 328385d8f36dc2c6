// The C# binding's test program: `mono AppgTests.exe <reference file> <directory of libappg>`.
// It binds the library through Library.Init (the path a Grasshopper plugin takes), runs every stage the
// ABI exports on the reference input and compares with what the Rust library computed.
using System;

namespace Appg.Tests
{
    internal static class Program
    {
        private static int Main(string[] args)
        {
            if (args.Length != 2)
            {
                Console.Error.WriteLine("usage: AppgTests.exe <reference file> <native library directory>");
                return 2;
            }
            try
            {
                Bind(args[1]);
                Run(new Reference(args[0]));
                Console.WriteLine("C# binding: " + Check.Passed + " checks passed (appg " + Library.Version + ")");
                return 0;
            }
            catch (Exception e)
            {
                Console.Error.WriteLine(e);
                return 1;
            }
        }

        // Kept apart from the methods that call appg: Mono binds a P/Invoke when its caller is compiled.
        private static void Bind(string dir)
        {
            Library.Init(dir);
            Library.Init(dir); // idempotent
            Check.That(Library.LoadedPath.EndsWith(Library.FileName), "bound to " + Library.LoadedPath);
        }

        private static void Run(Reference r)
        {
            Check.Equal(r.Double("abi_version"), (double)Library.AbiVersion, "ABI version");
            Check.Equal("APPG_STATUS_TOPOLOGY", Library.StatusName(Status.Topology), "status name");
            Check.Throws(Status.Panic, "panic", Library.TestPanic, "a panic behind the ABI");
            MeshTests.Run(r);
            ChainTests.Run(r);
            ChainTests.Cyclic(r);
            GrasshopperTests.Run(r);
            ChecksTests.Run();
        }
    }
}
