/* TEST ONLY, never shipped: Wine 8 has no bcryptprimitives.dll, whose ProcessPrng
 * (Windows 10 and later) Rust's std imports for its random seeds. This stand-in, put
 * beside the host's .exe under wine, answers it from advapi32's RtlGenRandom. A real
 * Windows has the real DLL in System32. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length); /* RtlGenRandom */

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
  while (length > 0) {
    ULONG chunk = length > 0x7fffffff ? 0x7fffffff : (ULONG)length;
    if (!SystemFunction036(data, chunk)) return FALSE;
    data += chunk;
    length -= chunk;
  }
  return TRUE;
}
