/* Host test program of the matinv6x6 driver (sw/tests/test_drivers.py): reads
 * matrices as 36 hexadecimal binary32 words each from stdin, inverts each with
 * ncu_matinv6x6_invert() on link 0, and prints per matrix the 36 result words and the
 * status word in hexadecimal, then "ok <k>" with the number of usable inverses. */
#include <inttypes.h>
#include <stdio.h>
#include <string.h>

#include "matinv6x6.h"

int app_main(int argc, char **argv)
{
    const ncu_matinv6x6 dev = {0u};
    float a[36], inv[36];
    uint32_t w;
    unsigned i, ok = 0;

    (void)argc;
    (void)argv;
    for (;;) {
        for (i = 0; i < 36; i++) {
            if (scanf("%" SCNx32, &w) != 1) {
                break;
            }
            memcpy(&a[i], &w, sizeof w);
        }
        if (i == 0) {
            break;
        }
        if (i != 36) {
            fprintf(stderr, "app_matinv: partial matrix (%u words)\n", i);
            return 1;
        }
        w = ncu_matinv6x6_invert(&dev, a, inv);
        for (i = 0; i < 36; i++) {
            uint32_t b;
            memcpy(&b, &inv[i], sizeof b);
            printf("%08" PRIx32 "%c", b, i % 6 == 5 ? '\n' : ' ');
        }
        printf("status %08" PRIx32 "\n", w);
        ok += (unsigned)ncu_matinv6x6_ok(w);
    }
    printf("ok %u\n", ok);
    return 0;
}
