// Negative control of the heap proof: a program for the board that allocates. Linked like the
// flight image (nano.specs, no system-call stubs), it must fail with an undefined _sbrk.
#include "hal/board/mps2/board.hpp"

volatile int* g_kept = nullptr;  // escapes, so the compiler cannot drop the new

extern "C" int app_main() {
  g_kept = new int(42);
  return *g_kept == 42 ? 0 : 1;
}
