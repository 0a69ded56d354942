/* Driver of matinv6x6: see matinv6x6.h. */
#include "matinv6x6.h"

#include <string.h>

#include "ncu_port.h"

#define WORDS (NCU_MATINV6X6_N * NCU_MATINV6X6_N)

static uint32_t float_bits(float f)
{
    uint32_t w;
    memcpy(&w, &f, sizeof w);
    return w;
}

static float bits_float(uint32_t w)
{
    float f;
    memcpy(&f, &w, sizeof f);
    return f;
}

uint32_t ncu_matinv6x6_invert(const ncu_matinv6x6 *dev, const float a[36], float inv[36])
{
    unsigned i;
    uint32_t w;

    for (i = 0; i < WORDS; i++) {
        ncu_fsl_put(dev->link, float_bits(a[i]), i == 0);
    }
    for (i = 0; i < WORDS; i++) {
        if (ncu_fsl_get(dev->link, &w)) {
            return w | NCU_MATINV6X6_FRAMING; /* status before the 36th word */
        }
        inv[i] = bits_float(w);
    }
    if (!ncu_fsl_get(dev->link, &w)) {
        return NCU_MATINV6X6_FRAMING; /* a data word where the status belongs */
    }
    return w;
}

int ncu_matinv6x6_ok(uint32_t status)
{
    return (status & (NCU_MATINV6X6_SINGULAR | NCU_MATINV6X6_INVALID |
                      NCU_MATINV6X6_OVERFLOW | NCU_MATINV6X6_FRAMING)) == 0u;
}
