/* Stand-in for the BSP's mb_interface.h (compile check only, see fsl.h). */
#ifndef FAKE_MB_INTERFACE_H
#define FAKE_MB_INTERFACE_H
#include <stdint.h>
extern uint32_t fake_msr;
#define mfmsr() (fake_msr)
#define mtmsr(v) (fake_msr = (v))
#endif
