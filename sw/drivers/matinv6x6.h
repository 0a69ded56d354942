/*
 * Driver of matinv6x6 (FSL) / axis_matinv6x6 (AXI4-Stream): the inverse of one 6x6
 * binary32 matrix by Gauss-Jordan elimination in the core (bit-exact with
 * ncu.linalg.gauss_jordan_inv). Frame: 36 words row-major in (the first a control
 * word), 36 words out, then the status word (control 1).
 */
#ifndef NCU_MATINV6X6_H
#define NCU_MATINV6X6_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define NCU_MATINV6X6_N 6

/* status word bits (the core's), and one the driver adds */
#define NCU_MATINV6X6_SINGULAR  0x00000001u /* a pivot was +-0 */
#define NCU_MATINV6X6_INVALID   0x00000002u /* a NaN in the input or produced */
#define NCU_MATINV6X6_OVERFLOW  0x00000004u /* a finite operation rounded to +-Inf */
#define NCU_MATINV6X6_DISCARDS(status) (((status) >> 8) & 0xFFu) /* partial frames dropped */
#define NCU_MATINV6X6_FRAMING   0x80000000u /* driver: the status word came early or late */

typedef struct {
    unsigned link; /* FSL link (or stream pair) the core is on */
} ncu_matinv6x6;

/* Sends a[36] (row-major), receives inv[36]; returns the status word. */
uint32_t ncu_matinv6x6_invert(const ncu_matinv6x6 *dev, const float a[36], float inv[36]);

/* 1 when the status word reports a usable inverse (no singular, invalid, overflow or
 * framing bit; discarded partial frames before it do not matter). */
int ncu_matinv6x6_ok(uint32_t status);

#ifdef __cplusplus
}
#endif

#endif /* NCU_MATINV6X6_H */
