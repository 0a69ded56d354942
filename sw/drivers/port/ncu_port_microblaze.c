/*
 * The port layer (ncu_port.h) on MicroBlaze, with the Xilinx standalone BSP:
 *   ncu_fsl_put -> putfslx / cputfslx (blocking), links 0..7 (the id must be a literal:
 *                  one case per link);
 *   ncu_fsl_get -> getfslx (blocking); a control word read with get sets MSR[FSL]
 *                  (0x10), which tells the control bit; it is then cleared;
 *   ncu_reg_read / ncu_reg_write -> Xil_In32 / Xil_Out32.
 * With MicroBlaze's AXI4-Stream ports (M_AXIS / S_AXIS) the same instructions drive
 * TLAST as the control bit, so the AXI4-Stream faces use this file unchanged.
 * Build: add it to the application with the drivers (mb-gcc -std=c99 ...).
 */
#include "../ncu_port.h"

#include <fsl.h>
#include <mb_interface.h>
#include <xil_io.h>

#define NCU_MSR_FSL_ERROR 0x10u

#define NCU_PUT_CASE(id)                                   \
    case id:                                               \
        if (control) {                                     \
            cputfslx(data, id, FSL_DEFAULT);               \
        } else {                                           \
            putfslx(data, id, FSL_DEFAULT);                \
        }                                                  \
        break

#define NCU_GET_CASE(id)                                   \
    case id:                                               \
        getfslx(value, id, FSL_DEFAULT);                   \
        break

void ncu_fsl_put(unsigned link, uint32_t data, int control)
{
    switch (link) {
        NCU_PUT_CASE(0);
        NCU_PUT_CASE(1);
        NCU_PUT_CASE(2);
        NCU_PUT_CASE(3);
        NCU_PUT_CASE(4);
        NCU_PUT_CASE(5);
        NCU_PUT_CASE(6);
        NCU_PUT_CASE(7);
    default:
        break;
    }
}

int ncu_fsl_get(unsigned link, uint32_t *data)
{
    uint32_t value = 0;
    uint32_t error = 0;

    switch (link) {
        NCU_GET_CASE(0);
        NCU_GET_CASE(1);
        NCU_GET_CASE(2);
        NCU_GET_CASE(3);
        NCU_GET_CASE(4);
        NCU_GET_CASE(5);
        NCU_GET_CASE(6);
        NCU_GET_CASE(7);
    default:
        break;
    }
    fsl_iserror(error);
    *data = value;
    if (error & NCU_MSR_FSL_ERROR) {
        mtmsr(mfmsr() & ~NCU_MSR_FSL_ERROR);
        return 1;
    }
    return 0;
}

uint32_t ncu_reg_read(uintptr_t addr)
{
    return Xil_In32(addr);
}

void ncu_reg_write(uintptr_t addr, uint32_t value)
{
    Xil_Out32(addr, value);
}
