/* The memory map of QEMU's mps2-an500 (Arm MPS2 board, AN500 FPGA image: Cortex-M7 with a
   double-precision FPU): 4 MiB ZBT SSRAM1 at 0x00000000, where the core fetches its vector table
   on reset, serves as the "flash"; 4 MiB ZBT SSRAM2/3 at 0x20000000 as RAM. docs/embedded.md
   explains why sizes are reported against this map and what a real part would need.

   There is no heap: no `end`/`_end` symbol and no _sbrk, so newlib's malloc cannot link (the
   driver checks that a program calling malloc, new or printf fails to link). */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* The stack sits at the top of RAM; the driver checks its high-water mark stays below this. */
STACK_SIZE = 64K;

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH

  .text :
  {
    *(.text .text.* .gnu.linkonce.t.*)
    *(.rodata .rodata.* .gnu.linkonce.r.*)
    . = ALIGN(4);
  } > FLASH

  /* Unwind tables of newlib's objects; nothing here unwinds (-fno-exceptions). */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  /* Static constructors, run by the reset handler (startup_m7.c) before main. */
  .init_array :
  {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  .data :
  {
    . = ALIGN(8);
    _sdata = .;
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(8);
    _edata = .;
  } > RAM AT > FLASH
  _sidata = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(8);
    _sbss = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(8);
    _ebss = .;
  } > RAM

  _stack_top = ORIGIN(RAM) + LENGTH(RAM);
  _stack_bottom = _stack_top - STACK_SIZE;
  ASSERT(_ebss <= _stack_bottom, "static data and the stack do not fit in the board's RAM")

  /DISCARD/ : { *(.note.GNU-stack) *(.comment) }
}
