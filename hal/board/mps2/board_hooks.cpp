// The board's hooks that do nothing (board.hpp), for programs that define none of their own.
// Weak, and in their own object: a program that defines a hook links its definition, and the
// image's stack report (tools/cmake/image_report.py) follows the handlers' calls by name into it.
#include "hal/board/mps2/board.hpp"

extern "C" {
__attribute__((weak)) void board_systick_hook() {}
__attribute__((weak)) void board_uart0_rx_hook() {}
__attribute__((weak)) void board_thread_main() {}
}
