// Board runtime for QEMU's mps2-an500 (Cortex-M7, double-precision FPU) and mps2-an386
// (Cortex-M4F): start-up (vector table, FPU enable, .data/.bss, constructors), the CMSDK UART0
// as a serial link, SysTick at 10 ms, semihosting for start-up and exit reports (and host
// files for timing programs: windhover-wcet-image).
//
// A library (windhover_board_mps2): the images of firmware/image link it (flight, timing,
// probes), and so can any other program for these boards. The program defines `extern "C" int app_main()`; start-up
// calls it after
// the runtime is set up and reports its return value as QEMU's exit code (semihosting).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hal/slcan/slcan_port.hpp"

namespace windhover::board {

inline constexpr std::uint32_t kCpuClock_Hz = 25'000'000;  ///< QEMU's mps2 timers run at 25 MHz

/// CMSDK UART0 (0x40004000), polled: no interrupt, no FIFO beyond the one-byte buffer.
class Uart final : public hal::SerialLink {
 public:
  void init() noexcept;
  bool read_byte(char& out) noexcept override;
  [[nodiscard]] bool rx_ready() const noexcept;
  /// Writes every byte, waiting while the transmitter is busy (the link's own pace).
  bool write(const char* data, std::size_t n) noexcept override;
};

Uart& uart0() noexcept;

/// SysTick every period_us [us] of the 25 MHz core clock; ticks() counts the interrupts.
void start_systick(std::uint32_t period_us) noexcept;
void stop_systick() noexcept;
std::uint32_t systick_count() noexcept;
/// Core clock cycles since the SysTick's last reload (the tick's start), and whether the next
/// SysTick interrupt is already pending (read inside the handler: the tick's work overran).
std::uint32_t systick_elapsed_cycles() noexcept;
bool systick_pending() noexcept;

/// Exception priorities (0 highest; QEMU's NVIC keeps at least the top bits): SysTick and
/// UART0 RX share one, so their handlers never pre-empt each other; thread mode runs below both.
/// PendSV is not used.
inline constexpr std::uint8_t kSysTickPriority = 0x80;
inline constexpr std::uint8_t kUart0RxPriority = 0x80;
void set_interrupt_priorities() noexcept;
void interrupts_off() noexcept;  ///< PRIMASK set (a pending interrupt still ends a WFI)
void interrupts_on() noexcept;

/// Runs board_thread_main() (below) in thread mode on the process stack [base, base + words)
/// (painted first), the handlers staying on the main stack (the linker script's .stack), and
/// returns on the main stack when it returns. 8-byte aligned base, words even.
void run_on_process_stack(std::uint32_t* base, std::size_t words) noexcept;
/// Bytes of a stack painted by run_on_process_stack() never written, from its bottom.
std::size_t painted_unused_bytes(const std::uint32_t* base, std::size_t words) noexcept;

/// A consistent reading of the SysTick: the interrupts so far (a reload that is pending, not
/// yet counted by the handler, included) and the core-clock counts [1/25 MHz = 40 ns] since
/// the last reload. The time since interrupt n is (ticks - n) * period_counts + counts.
struct SystickTime {
  std::uint32_t ticks = 0;
  std::uint32_t counts = 0;
};
SystickTime systick_now() noexcept;
/// Core-clock counts of one SysTick period (the reload value + 1); 0 before start_systick.
std::uint32_t systick_period_counts() noexcept;
/// Sleeps until the next interrupt (WFI).
void wait_for_interrupt() noexcept;
/// Sleeps until UART0 has a byte (or another interrupt, e.g. SysTick, comes); returns at once
/// if one is waiting. An idle core that spins on the UART slows QEMU's delivery of bytes.
void sleep_until_rx() noexcept;

/// FPGAIO counter (0x40028018): free-running 25 MHz up-counter, no set-up needed.
std::uint32_t fpga_counter() noexcept;

/// Bytes of the stack never written since start-up (the start-up paints it), and its size.
std::size_t stack_unused_bytes() noexcept;
std::size_t stack_size_bytes() noexcept;

namespace semihosting {
void write(std::string_view text) noexcept;
/// Writes an unsigned decimal number.
void write_u64(std::uint64_t value) noexcept;
/// The command line QEMU got with -semihosting-config arg=...; empty if none. The buffer is
/// static (4 KiB); the view stays valid.
std::string_view command_line() noexcept;
/// A command line of two host paths, "FIRST SECOND": split at its first space into two
/// NUL-terminated strings in a static buffer of 512 bytes. False if there is no command line, it
/// does not fit, or it has no space (the timing and test images; the flight image reads options).
bool command_line_paths(const char*& first, const char*& second) noexcept;
/// Ends the program: QEMU exits with code.
[[noreturn]] void exit(int code) noexcept;

/// Host files (timing and test programs; the flight image does not use them). QEMU opens
/// paths relative to its working directory. A handle is >= 0; -1 is an error.
inline constexpr std::uint32_t kOpenReadBinary = 1;   ///< "rb"
inline constexpr std::uint32_t kOpenWriteBinary = 5;  ///< "wb"
std::int32_t open(const char* path, std::uint32_t mode) noexcept;
/// Reads exactly n bytes; false if fewer came.
bool read_all(std::int32_t handle, void* buf, std::uint32_t n) noexcept;
/// Writes exactly n bytes; false if fewer went.
bool write(std::int32_t handle, const void* buf, std::uint32_t n) noexcept;
/// The file's length in bytes, or -1.
std::int32_t length(std::int32_t handle) noexcept;
void close(std::int32_t handle) noexcept;
/// The whole host file at path into buf: its length must be a positive multiple of unit and at
/// most capacity bytes. Returns the length, or 0 with what set to the reason ("cannot open the
/// input file", ...).
std::uint32_t read_file(const char* path, void* buf, std::uint32_t capacity, std::uint32_t unit,
                        const char*& what) noexcept;
/// n bytes of buf as the host file at path (created or truncated); false with what set.
bool write_file(const char* path, const void* buf, std::uint32_t n, const char*& what) noexcept;
}  // namespace semihosting

}  // namespace windhover::board

// Hooks a program may define (weak defaults that do nothing: board_hooks.cpp): called
// by the SysTick and UART0 RX handlers after their own work, and by run_on_process_stack().
// Direct calls, so that the image's stack report follows them.
extern "C" {
void board_systick_hook();
void board_uart0_rx_hook();
void board_thread_main();
}
