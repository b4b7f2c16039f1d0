/* The MPS2 boards QEMU models (AN386: Cortex-M4, AN500: Cortex-M7): 4 MB of
   SSRAM for code at 0x0, 4 MB for data at 0x20000000. QEMU loads the ELF's
   segments where they belong, so .data needs no copy at start-up. */
ENTRY(reset_handler)

MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  DATA (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* The stack sits at the top of DATA and grows down; the heap grows up from
   the end of .bss towards it. */
__stack_top = ORIGIN(DATA) + LENGTH(DATA);
__stack_size = 64K;

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > CODE
  .text : {
    *(.text*)
    KEEP(*(.init)) KEEP(*(.fini))
    *(.rodata*)
    . = ALIGN(4);
  } > CODE
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
  .ARM.exidx : {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > CODE
  .init_array : {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array))
    PROVIDE_HIDDEN(__preinit_array_end = .);
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array))
    PROVIDE_HIDDEN(__init_array_end = .);
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(.fini_array)) KEEP(*(SORT(.fini_array.*)))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > CODE
  .data : { *(.data*) . = ALIGN(8); } > DATA
  .bss (NOLOAD) : {
    __bss_start__ = .;
    *(.bss*) *(COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > DATA
  __heap_start = .;
  __heap_limit = __stack_top - __stack_size;
  __stack_bottom = __heap_limit;
}
