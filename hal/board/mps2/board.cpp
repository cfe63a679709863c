#include "hal/board/mps2/board.hpp"

#include <cstring>

extern "C" {
// Linker script symbols.
extern std::uint32_t __data_load[], __data_start[], __data_end[];
extern std::uint32_t __bss_start[], __bss_end[];
extern std::uint32_t __stack_limit[], __stack_top[];
using InitFn = void (*)();
extern InitFn __init_array_start[], __init_array_end[];

int app_main();
void reset_handler();
void board_start();
void default_handler();
void hard_fault_handler();
void systick_handler();
void uart0_rx_handler();
void __cxa_pure_virtual();
void board_call_on_psp(std::uint32_t* top);
}

namespace windhover::board {

namespace {

template <typename T = std::uint32_t>
volatile T& reg(std::uintptr_t addr) noexcept {
  return *reinterpret_cast<volatile T*>(addr);
}

constexpr std::uintptr_t kUart0 = 0x40004000u;
constexpr std::uintptr_t kUartData = kUart0 + 0x00u;
constexpr std::uintptr_t kUartState = kUart0 + 0x04u;
constexpr std::uintptr_t kUartCtrl = kUart0 + 0x08u;
constexpr std::uintptr_t kUartIntClear = kUart0 + 0x0Cu;
constexpr std::uintptr_t kUartBaudDiv = kUart0 + 0x10u;
constexpr std::uint32_t kCtrlRxInterrupt = 1u << 3;
constexpr std::uint32_t kIntRx = 1u << 1;
constexpr std::uintptr_t kNvicIser0 = 0xE000E100u;
constexpr std::uint32_t kUart0RxIrq = 0;  // QEMU mps2: UART0 RX is interrupt 0
constexpr std::uint32_t kStateTxFull = 1u << 0;
constexpr std::uint32_t kStateRxFull = 1u << 1;

constexpr std::uintptr_t kShpr3 = 0xE000ED20u;   // SysTick priority in bits 31:24
constexpr std::uintptr_t kNvicIpr0 = 0xE000E400u;  // IRQ0's priority in bits 7:0
constexpr std::uintptr_t kIcsr = 0xE000ED04u;
constexpr std::uint32_t kIcsrPendStSet = 1u << 26;  // a SysTick exception is pending
constexpr std::uintptr_t kSystCsr = 0xE000E010u;
constexpr std::uintptr_t kSystRvr = 0xE000E014u;
constexpr std::uintptr_t kSystCvr = 0xE000E018u;
constexpr std::uintptr_t kFpgaCounter = 0x40028018u;

constexpr std::uint32_t kStackPaint = 0xA5A5A5A5u;

volatile std::uint32_t g_systicks = 0;
Uart g_uart0;

// Semihosting operations (Arm semihosting specification).
constexpr std::uint32_t kSysOpen = 0x01;
constexpr std::uint32_t kSysClose = 0x02;
constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysWrite = 0x05;
constexpr std::uint32_t kSysRead = 0x06;
constexpr std::uint32_t kSysFlen = 0x0C;
constexpr std::uint32_t kSysGetCmdline = 0x15;
constexpr std::uint32_t kSysExitExtended = 0x20;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;

std::uint32_t semihost(std::uint32_t op, const void* arg) noexcept {
  register std::uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

char g_cmdline[4096];

}  // namespace

void Uart::init() noexcept {
  reg(kUartBaudDiv) = 16;  // the minimum; QEMU does not pace the link by it
  // TX and RX enabled; the RX interrupt only wakes the core from WFI (its handler clears it,
  // the loop reads the byte).
  reg(kUartCtrl) = 3u | kCtrlRxInterrupt;
  reg(kNvicIser0) = 1u << kUart0RxIrq;
}

bool Uart::rx_ready() const noexcept { return (reg(kUartState) & kStateRxFull) != 0; }

bool Uart::read_byte(char& out) noexcept {
  if ((reg(kUartState) & kStateRxFull) == 0) return false;
  out = static_cast<char>(reg(kUartData) & 0xFFu);
  return true;
}

bool Uart::write(const char* data, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    while ((reg(kUartState) & kStateTxFull) != 0) {
    }
    reg(kUartData) = static_cast<std::uint8_t>(data[i]);
  }
  return true;
}

Uart& uart0() noexcept { return g_uart0; }

void start_systick(std::uint32_t period_us) noexcept {
  reg(kSystCsr) = 0;
  reg(kSystRvr) = (kCpuClock_Hz / 1'000'000u) * period_us - 1u;
  reg(kSystCvr) = 0;
  reg(kSystCsr) = 7;  // processor clock, interrupt, enable
}

void stop_systick() noexcept { reg(kSystCsr) = 0; }

std::uint32_t systick_count() noexcept { return g_systicks; }

std::uint32_t systick_elapsed_cycles() noexcept { return reg(kSystRvr) - reg(kSystCvr); }

bool systick_pending() noexcept { return (reg(kIcsr) & kIcsrPendStSet) != 0; }

void set_interrupt_priorities() noexcept {
  reg(kShpr3) = (reg(kShpr3) & 0x00FFFFFFu) | (static_cast<std::uint32_t>(kSysTickPriority) << 24);
  reg(kNvicIpr0) = (reg(kNvicIpr0) & 0xFFFFFF00u) | kUart0RxPriority;
}

void interrupts_off() noexcept { asm volatile("cpsid i" ::: "memory"); }
void interrupts_on() noexcept { asm volatile("cpsie i" ::: "memory"); }

std::size_t painted_unused_bytes(const std::uint32_t* base, std::size_t words) noexcept {
  const std::uint32_t* p = base;
  while (p < base + words && *p == kStackPaint) ++p;
  return static_cast<std::size_t>(p - base) * sizeof(std::uint32_t);
}

SystickTime systick_now() noexcept {
  // The counter reloads between any two reads: read until the handler's count and the pending
  // bit are the same before and after the counter, so that counter and count belong together.
  for (;;) {
    const std::uint32_t ticks = g_systicks;
    const bool pending = (reg(kIcsr) & kIcsrPendStSet) != 0;
    const std::uint32_t current = reg(kSystCvr);
    const bool pending_after = (reg(kIcsr) & kIcsrPendStSet) != 0;
    if (ticks == g_systicks && pending == pending_after) {
      return {ticks + (pending ? 1u : 0u), reg(kSystRvr) - current};  // SYST_CVR counts down
    }
  }
}

std::uint32_t systick_period_counts() noexcept {
  return (reg(kSystCsr) & 1u) != 0 ? reg(kSystRvr) + 1u : 0u;
}

void wait_for_interrupt() noexcept { asm volatile("wfi" ::: "memory"); }

void sleep_until_rx() noexcept {
  // With interrupts masked, a byte that arrives between the test and WFI still wakes WFI
  // (a pending interrupt ends it); the handler runs once they are unmasked.
  asm volatile("cpsid i" ::: "memory");
  if (!g_uart0.rx_ready()) asm volatile("wfi" ::: "memory");
  asm volatile("cpsie i" ::: "memory");
}

std::uint32_t fpga_counter() noexcept { return reg(kFpgaCounter); }

std::size_t stack_unused_bytes() noexcept {
  const std::uint32_t* p = __stack_limit;
  while (p < __stack_top && *p == kStackPaint) ++p;
  return static_cast<std::size_t>(p - __stack_limit) * sizeof(std::uint32_t);
}

void run_on_process_stack(std::uint32_t* base, std::size_t words) noexcept {
  for (std::size_t i = 0; i < words; ++i) base[i] = kStackPaint;
  board_call_on_psp(base + words);
}

std::size_t stack_size_bytes() noexcept {
  return static_cast<std::size_t>(__stack_top - __stack_limit) * sizeof(std::uint32_t);
}

namespace semihosting {

void write(std::string_view text) noexcept {
  char chunk[129];
  while (!text.empty()) {
    const std::size_t n = text.size() < 128 ? text.size() : 128;
    std::memcpy(chunk, text.data(), n);
    chunk[n] = '\0';
    semihost(kSysWrite0, chunk);
    text.remove_prefix(n);
  }
}

void write_u64(std::uint64_t v) noexcept {
  char digits[21];
  std::size_t n = 0;
  do {
    digits[sizeof digits - 1 - n++] = static_cast<char>('0' + v % 10u);
    v /= 10u;
  } while (v != 0 && n < sizeof digits);
  write({digits + sizeof digits - n, n});
}

std::string_view command_line() noexcept {
  struct {
    char* buf;
    std::uint32_t size;
  } block{g_cmdline, sizeof g_cmdline - 1};
  if (semihost(kSysGetCmdline, &block) != 0) return {};
  return {g_cmdline, block.size};
}

bool command_line_paths(const char*& first, const char*& second) noexcept {
  static char paths[512];
  const std::string_view cl = command_line();
  if (cl.empty() || cl.size() >= sizeof paths) return false;
  std::memcpy(paths, cl.data(), cl.size());
  paths[cl.size()] = '\0';
  char* space = std::strchr(paths, ' ');
  if (space == nullptr) return false;
  *space = '\0';
  first = paths;
  second = space + 1;
  return true;
}

void exit(int code) noexcept {
  const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(code)};
  for (;;) semihost(kSysExitExtended, block);
}

std::int32_t open(const char* path, std::uint32_t mode) noexcept {
  const std::uint32_t block[3] = {reinterpret_cast<std::uintptr_t>(path), mode,
                                  static_cast<std::uint32_t>(std::strlen(path))};
  return static_cast<std::int32_t>(semihost(kSysOpen, block));
}

// SYS_READ and SYS_WRITE return the number of bytes NOT transferred.
bool read_all(std::int32_t handle, void* buf, std::uint32_t n) noexcept {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(handle), reinterpret_cast<std::uintptr_t>(buf), n};
  return semihost(kSysRead, block) == 0;
}

bool write(std::int32_t handle, const void* buf, std::uint32_t n) noexcept {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(handle), reinterpret_cast<std::uintptr_t>(buf), n};
  return semihost(kSysWrite, block) == 0;
}

std::int32_t length(std::int32_t handle) noexcept {
  const std::uint32_t block[1] = {static_cast<std::uint32_t>(handle)};
  return static_cast<std::int32_t>(semihost(kSysFlen, block));
}

void close(std::int32_t handle) noexcept {
  const std::uint32_t block[1] = {static_cast<std::uint32_t>(handle)};
  semihost(kSysClose, block);
}

std::uint32_t read_file(const char* path, void* buf, std::uint32_t capacity, std::uint32_t unit,
                        const char*& what) noexcept {
  const std::int32_t in = open(path, kOpenReadBinary);
  if (in < 0) {
    what = "cannot open the input file";
    return 0;
  }
  const std::int32_t len = length(in);
  const bool fits = len > 0 && static_cast<std::uint32_t>(len) <= capacity &&
                    static_cast<std::uint32_t>(len) % unit == 0;
  const bool read = fits && read_all(in, buf, static_cast<std::uint32_t>(len));
  close(in);
  if (!read) {
    what = fits ? "cannot read the input file" : "bad input file length";
    return 0;
  }
  return static_cast<std::uint32_t>(len);
}

bool write_file(const char* path, const void* buf, std::uint32_t n, const char*& what) noexcept {
  const std::int32_t out = open(path, kOpenWriteBinary);
  if (out < 0) {
    what = "cannot open the output file";
    return false;
  }
  const bool ok = write(out, buf, n);
  close(out);
  if (!ok) what = "cannot write the output file";
  return ok;
}

}  // namespace semihosting

}  // namespace windhover::board

extern "C" {

// The first instructions: enable the FPU (CP10, CP11 full access) before any code that may use
// it, then continue in C++ on the initial stack.
__attribute__((naked)) void reset_handler() {
  asm volatile(
      "ldr r0, =0xE000ED88\n"
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "b board_start\n");
}

void board_start() {
  using namespace windhover::board;
  // Paint the stack below this frame so stack_unused_bytes() can measure the high-water mark.
  std::uint32_t* sp = nullptr;
  asm volatile("mov %0, sp" : "=r"(sp));
  for (std::uint32_t* p = __stack_limit; p < sp - 64; ++p) *p = kStackPaint;
  for (std::uint32_t *s = __data_load, *d = __data_start; d < __data_end;) *d++ = *s++;
  for (std::uint32_t* d = __bss_start; d < __bss_end;) *d++ = 0;
  for (InitFn* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  semihosting::exit(app_main());
}

void default_handler() {
  windhover::board::semihosting::write("board: unexpected interrupt\n");
  windhover::board::semihosting::exit(3);
}

void hard_fault_handler() {
  windhover::board::semihosting::write("board: hard fault\n");
  windhover::board::semihosting::exit(4);
}

// A pure virtual call (a bug): report and stop, instead of libsupc++'s handler, which reaches
// std::terminate, abort and the system calls behind them.
void __cxa_pure_virtual() {
  windhover::board::semihosting::write("board: pure virtual call\n");
  windhover::board::semihosting::exit(5);
}

// Thread mode on the process stack (CONTROL.SPSEL = 1) from top, then back on the main stack.
// The FPU's automatic state preservation (FPCCR.ASPEN, on from reset) stacks the thread's FP
// context on an exception, so a handler that computes in floating point pre-empts safely.
__attribute__((naked)) void board_call_on_psp([[maybe_unused]] std::uint32_t* top) {
  asm volatile(
      "push {r4, lr}\n"  // on the main stack
      "msr psp, r0\n"
      "mrs r1, control\n"
      "orr r1, r1, #2\n"
      "msr control, r1\n"
      "isb\n"
      "bl board_thread_main\n"
      "mrs r1, control\n"
      "bic r1, r1, #2\n"
      "msr control, r1\n"
      "isb\n"
      "pop {r4, pc}\n");
}

void uart0_rx_handler() {
  // Cleared before the hook reads the byte: a byte that arrives after that raises it again.
  windhover::board::reg(windhover::board::kUartIntClear) = windhover::board::kIntRx;
  board_uart0_rx_hook();
}

void systick_handler() {
  windhover::board::g_systicks = windhover::board::g_systicks + 1;
  board_systick_hook();
}

// Cortex-M vector table: initial stack pointer, then the 15 system exceptions, then the
// board's 32 interrupts (none used).
using Vector = void (*)();
__attribute__((section(".vectors"), used)) const Vector g_vectors[16 + 32] = {
    reinterpret_cast<Vector>(__stack_top),
    reset_handler,
    default_handler,     // NMI
    hard_fault_handler,  // HardFault
    hard_fault_handler,  // MemManage
    hard_fault_handler,  // BusFault
    hard_fault_handler,  // UsageFault
    nullptr, nullptr, nullptr, nullptr,
    default_handler,  // SVCall
    default_handler,  // DebugMon
    nullptr,
    default_handler,  // PendSV
    systick_handler,
    // Interrupts 0..31: UART0 RX, then default_handler.
    uart0_rx_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler};

}  // extern "C"
