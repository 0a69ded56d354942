/* Driver of dwt_db5_pipeline: see dwt_db5.h. */
#include "dwt_db5.h"

#include "ncu_port.h"

uint32_t ncu_dwt_header(unsigned levels, ncu_dwt_mode mode, unsigned tag)
{
    return (uint32_t)(levels & 0x7u) | ((uint32_t)mode & 0x3u) << 4 | (uint32_t)(tag & 0xFFu) << 8;
}

size_t ncu_dwt_output_words(const ncu_dwt_db5 *dev, unsigned levels, ncu_dwt_mode mode)
{
    size_t len = dev->window;
    size_t total = 0;
    unsigned j;

    if (mode != NCU_DWT_COEFFICIENTS) {
        return dev->window;
    }
    for (j = 1; j <= levels; j++) {
        len = (len + 9u) / 2u; /* L_j = (L_{j-1} + 9) / 2: db5, symmetric extension */
        total += len;
    }
    return total + len;
}

uint32_t ncu_dwt_denoise(const ncu_dwt_db5 *dev, uint32_t header, const int32_t *x,
                         int32_t *y, size_t capacity, size_t *n_out)
{
    unsigned i;
    size_t n = 0;
    uint32_t w;
    uint32_t extra = 0;

    ncu_fsl_put(dev->link, header, 1);
    for (i = 0; i < dev->window; i++) {
        ncu_fsl_put(dev->link, (uint32_t)x[i], 0);
    }
    while (!ncu_fsl_get(dev->link, &w)) {
        if (n < capacity) {
            /* two's complement words: the implementation-defined conversion of
             * out-of-range unsigned values is avoided */
            y[n] = (w & 0x80000000u) ? -(int32_t)(~w) - 1 : (int32_t)w;
        } else {
            extra = NCU_DWT_OVERFLOW;
        }
        n++;
    }
    *n_out = n < capacity ? n : capacity;
    return w | extra;
}

int ncu_dwt_ok(uint32_t status, unsigned tag)
{
    return NCU_DWT_STATUS_TAG(status) == (tag & 0xFFu) &&
           (status & (NCU_DWT_SATURATION | NCU_DWT_BAD_HEADER | NCU_DWT_TRUNCATED |
                      NCU_DWT_OVERFLOW)) == 0u;
}
