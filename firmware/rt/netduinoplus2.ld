/* STM32F405RG as QEMU's netduinoplus2 models it: 1 MiB flash, 128 KiB SRAM (CCM unused). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

/* Bytes kept free for the main stack; the build fails if .data + .bss leave less. */
_min_stack_size = 0x2000;

ENTRY(Reset_Handler)

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH

  .text :
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  . = ALIGN(4);
  _sidata = LOADADDR(.data);
  .data :
  {
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) :
  {
    _sbss = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM

  /* Stack grows down from the top of RAM; its bottom is painted for the watermark. */
  _estack = ORIGIN(RAM) + LENGTH(RAM);
  _sstack = _ebss;
  ASSERT(_estack - _ebss >= _min_stack_size, "static RAM leaves too little stack")

}
