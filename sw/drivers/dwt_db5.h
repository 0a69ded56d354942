/*
 * Driver of dwt_db5_pipeline (FSL) / axis_dwt_db5_pipeline (AXI4-Stream): de-noising of
 * one window of samples (db5 wavelet, J levels, soft / hard threshold), bit-exact with
 * ncu.wavelet.denoise_fixed. Frame: header (control 1), C_WINDOW samples in; C_WINDOW
 * samples (or the coefficients) out, then the status word (control 1).
 */
#ifndef NCU_DWT_DB5_H
#define NCU_DWT_DB5_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    NCU_DWT_SOFT = 0,        /* soft threshold */
    NCU_DWT_HARD = 1,        /* hard threshold */
    NCU_DWT_NONE = 2,        /* analysis + synthesis, no threshold */
    NCU_DWT_COEFFICIENTS = 3 /* the coefficients [cA_J, cD_J, ..., cD_1] */
} ncu_dwt_mode;

/* status word bits (the core's), and one the driver adds */
#define NCU_DWT_STATUS_TAG(status) (((status) >> 8) & 0xFFu)
#define NCU_DWT_SATURATION  0x00010000u /* an input or output sample was saturated */
#define NCU_DWT_BAD_HEADER  0x00020000u /* levels 0 or above C_MAX_LEVELS, reserved bits */
#define NCU_DWT_TRUNCATED   0x00040000u /* the frame ended early */
#define NCU_DWT_OVERFLOW    0x80000000u /* driver: more output words than `capacity` */

typedef struct {
    unsigned link;       /* FSL link (or stream pair) the core is on */
    unsigned window;     /* C_WINDOW */
    unsigned max_levels; /* C_MAX_LEVELS */
} ncu_dwt_db5;

/* The header word of a frame. */
uint32_t ncu_dwt_header(unsigned levels, ncu_dwt_mode mode, unsigned tag);

/* Words the core sends before the status word for a valid header: C_WINDOW samples, or
 * for NCU_DWT_COEFFICIENTS the coefficient count sum of L_j plus L_J. */
size_t ncu_dwt_output_words(const ncu_dwt_db5 *dev, unsigned levels, ncu_dwt_mode mode);

/* One frame: sends `header` and x[0..window-1], receives up to `capacity` words into y
 * (the number in *n_out) and returns the status word. */
uint32_t ncu_dwt_denoise(const ncu_dwt_db5 *dev, uint32_t header, const int32_t *x,
                         int32_t *y, size_t capacity, size_t *n_out);

/* 1 when the status word reports a complete, unsaturated frame with this tag. */
int ncu_dwt_ok(uint32_t status, unsigned tag);

#ifdef __cplusplus
}
#endif

#endif /* NCU_DWT_DB5_H */
