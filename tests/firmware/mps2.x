/* Arm MPS2 FPGA images AN385 (Cortex-M3) and AN386 (Cortex-M4), as QEMU's
 * mps2-an385 / mps2-an386 machines model them:
 *   0x00000000 .. 0x003fffff  ZBT SSRAM1, 4 MiB: code ("flash"; the
 *                             vector table is read from address 0)
 *   0x20000000 .. 0x203fffff  ZBT SSRAM2 & 3, 4 MiB: data
 * (the boards also map 16 MiB of PSRAM at 0x21000000; it is left unused so
 * that the firmware needs no more than the 4 MiB data RAM). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
