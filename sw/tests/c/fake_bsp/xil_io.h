/* Stand-in for the BSP's xil_io.h (compile check only, see fsl.h). */
#ifndef FAKE_XIL_IO_H
#define FAKE_XIL_IO_H
#include <stdint.h>
uint32_t Xil_In32(uintptr_t addr);
void Xil_Out32(uintptr_t addr, uint32_t value);
#endif
