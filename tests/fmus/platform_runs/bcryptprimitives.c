/*
 * A test-only stand-in for Windows' bcryptprimitives.dll, for running Windows programs
 * under wine 8, which has no ProcessPrng (Windows 10 has had it since its first release).
 * Rust's standard library imports ProcessPrng for the random keys of its HashMaps, so a Rust
 * program or DLL does not load under wine without it. Never shipped: the tests build it next
 * to the test master they run under wine.
 *
 * The bytes come from RtlGenRandom (advapi32's SystemFunction036), which wine has: random
 * like Windows' own, not a fixed pattern. Built without a C runtime (-nostdlib), so it has
 * its own entry point and builds in seconds.
 */
#include <stddef.h>

typedef unsigned char BOOLEAN;
typedef int BOOL;

__declspec(dllimport) BOOLEAN __stdcall SystemFunction036(void *buffer, unsigned long length);

/* The DLL's entry point, named as MinGW's linker looks for it: nothing to set up. */
BOOL __stdcall _DllMainCRTStartup(void *instance, unsigned long reason, void *reserved) {
    (void)instance;
    (void)reason;
    (void)reserved;
    return 1;
}

BOOL __stdcall ProcessPrng(unsigned char *data, size_t len) {
    while (len > 0) {
        unsigned long chunk = len > 0x10000000u ? 0x10000000u : (unsigned long)len;
        if (!SystemFunction036(data, chunk)) {
            return 0;
        }
        data += chunk;
        len -= chunk;
    }
    return 1;
}
