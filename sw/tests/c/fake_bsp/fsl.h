/* Stand-in for the Xilinx BSP's fsl.h, only to compile-check
 * sw/drivers/port/ncu_port_microblaze.c on the host (sw/tests/test_drivers.py): the
 * macros keep the BSP's signatures (value, literal link id, flags) and record the
 * calls in fake_fsl_log. Not a model of the processor. */
#ifndef FAKE_FSL_H
#define FAKE_FSL_H
#include <stdint.h>
#define FSL_DEFAULT
extern uint32_t fake_fsl_log[4];
#define putfslx(val, id, flags)  (fake_fsl_log[0] = (uint32_t)(val) + 0u * (id))
#define cputfslx(val, id, flags) (fake_fsl_log[1] = (uint32_t)(val) + 0u * (id))
#define getfslx(val, id, flags)  ((val) = fake_fsl_log[2] + 0u * (id))
#define fsl_iserror(error)       ((error) = fake_fsl_log[3])
#endif
