/* Host test program of the dwt_db5 driver (sw/tests/test_drivers.py): reads
 * "window max_levels" then frames "levels mode tag x[0] .. x[window-1]" (decimal) from
 * stdin, de-noises each with ncu_dwt_denoise() on link 0 and prints per frame the
 * output words (decimal, one line) and "status <hex> ok <0|1> expected <n>". */
#include <inttypes.h>
#include <stdio.h>

#include "dwt_db5.h"

#define MAX_WINDOW 1024

int app_main(int argc, char **argv)
{
    static int32_t x[MAX_WINDOW], y[2 * MAX_WINDOW];
    ncu_dwt_db5 dev = {0u, 0u, 0u};
    unsigned levels, mode, tag, i;
    size_t n, k;
    uint32_t status;

    (void)argc;
    (void)argv;
    if (scanf("%u %u", &dev.window, &dev.max_levels) != 2 || dev.window > MAX_WINDOW) {
        fprintf(stderr, "app_dwt: bad configuration line\n");
        return 1;
    }
    while (scanf("%u %u %u", &levels, &mode, &tag) == 3) {
        for (i = 0; i < dev.window; i++) {
            if (scanf("%" SCNd32, &x[i]) != 1) {
                fprintf(stderr, "app_dwt: short window\n");
                return 1;
            }
        }
        status = ncu_dwt_denoise(&dev, ncu_dwt_header(levels, (ncu_dwt_mode)mode, tag), x, y,
                                 sizeof y / sizeof y[0], &n);
        for (k = 0; k < n; k++) {
            printf("%" PRId32 "%c", y[k], k + 1 == n ? '\n' : ' ');
        }
        if (n == 0) {
            printf("\n");
        }
        printf("status %08" PRIx32 " ok %d expected %lu\n", status, ncu_dwt_ok(status, tag),
               (unsigned long)ncu_dwt_output_words(&dev, levels, (ncu_dwt_mode)mode));
    }
    return 0;
}
