/* A test-only stand-in for Windows' bcryptprimitives.dll, which Rust's std imports
 * (ProcessPrng, Windows 10+) and Debian's wine 8 lacks. It sits next to the C master
 * under wine; it is never packed. The bytes seed std's hash maps, which the FMUs' results
 * do not depend on, so a fixed generator will do. */
#include <windows.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T size) {
    static unsigned long long state = 0x9e3779b97f4a7c15ull;
    for (SIZE_T i = 0; i < size; i++) {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        data[i] = (BYTE)state;
    }
    return TRUE;
}
