/*
 * The port layer of the NCU drivers: the two ways a program reaches the cores.
 *
 *   FSL / AXI4-Stream links: ncu_fsl_put() and ncu_fsl_get(), blocking, one 32-bit word
 *   and its control bit (MicroBlaze: putfslx / cputfslx / getfslx, see
 *   port/ncu_port_microblaze.c; on AXI4-Stream the control bit is TLAST).
 *   Memory-mapped registers: ncu_reg_read() and ncu_reg_write() of one aligned 32-bit
 *   word (MicroBlaze and Zynq: Xil_In32 / Xil_Out32).
 *
 * A platform provides these four functions; the drivers (matinv6x6.h, dwt_db5.h,
 * uart_buffered.h) use nothing else. The host implementation drives Verilated cores
 * (sim/host/). C99, no dynamic memory.
 */
#ifndef NCU_PORT_H
#define NCU_PORT_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Write one word to FSL link `link` (blocking while the link is full); `control` != 0
 * sends it as a control word (cput). */
void ncu_fsl_put(unsigned link, uint32_t data, int control);

/* Read one word from FSL link `link` (blocking while it is empty); returns its
 * control bit (0 or 1). */
int ncu_fsl_get(unsigned link, uint32_t *data);

/* Read / write the 32-bit register at byte address `addr`. */
uint32_t ncu_reg_read(uintptr_t addr);
void ncu_reg_write(uintptr_t addr, uint32_t value);

#ifdef __cplusplus
}
#endif

#endif /* NCU_PORT_H */
