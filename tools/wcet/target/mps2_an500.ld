/* QEMU mps2-an500: 4 MiB code RAM at 0x00000000 (the image), 4 MiB data RAM at 0x20000000. */
MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
STACK_SIZE = 64K;
ENTRY(reset_handler)
SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > CODE
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > CODE
  . = ALIGN(8);
  __data_load = .;
  .data : AT(__data_load) { __data_start = .; *(.data .data.*) . = ALIGN(8); __data_end = .; } > RAM
  .bss (NOLOAD) : AT(ADDR(.bss)) { __bss_start = .; *(.bss .bss.* COMMON) . = ALIGN(8); __bss_end = .; } > RAM
  .stack (NOLOAD) : AT(ADDR(.stack))
  {
    . = ORIGIN(RAM) + LENGTH(RAM) - STACK_SIZE;
    __stack_limit = .;
    . += STACK_SIZE;
    __stack_top = .;
  } > RAM
  ASSERT(__bss_end <= __stack_limit, "data and bss overlap the stack")
}
