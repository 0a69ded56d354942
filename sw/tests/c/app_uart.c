/* Host test program of the UART driver (sw/tests/test_drivers.py), on
 * axi_uart_buffered with its line looped back: reads navigation records' fields from
 * stdin (hexadecimal floating point, "%la", and the status word), packs each with
 * ncu_nav_record_pack(), sends it with ncu_uart_write_all(), receives the looped-back
 * bytes with ncu_uart_recv_byte(), and prints the INFO word, the received bytes per
 * record (hex), the status / line registers at the end, and the extension checks. */
#include <inttypes.h>
#include <stdio.h>

#include "nav_record.h"
#include "ncu_port.h"
#include "uart_buffered.h"

#define NCU_UART_BASE 0x40600000u

int app_main(int argc, char **argv)
{
    const ncu_uart dev = {NCU_UART_BASE};
    ncu_nav_fields f;
    uint8_t rec[NCU_NAV_RECORD_BYTES];
    double h, v[3], r[3];
    unsigned status, i, n;
    uint32_t info;

    (void)argc;
    (void)argv;
    ncu_uart_reset_fifos(&dev);
    info = ncu_uart_info(&dev);
    printf("info %08" PRIx32 " tx_depth %u rx_depth %u\n", info, ncu_uart_tx_depth(info),
           ncu_uart_rx_depth(info));
    ncu_uart_set_rx_threshold(&dev, 60u);
    ncu_uart_set_irq_mask(&dev, 1, 1);
    while (scanf("%la %la %la %la %la %la %la %la %la %la %x", &f.t, &f.lat, &f.lon, &h,
                 &v[0], &v[1], &v[2], &r[0], &r[1], &r[2], &status) == 11) {
        f.h = (float)h;
        for (i = 0; i < 3; i++) {
            f.v_enu[i] = (float)v[i];
            f.rph[i] = (float)r[i];
        }
        f.status = (uint16_t)status;
        n = ncu_nav_record_pack(&f, rec);
        ncu_uart_write_all(&dev, rec, n);
        printf("tx_occ_after_write %u\n", ncu_uart_tx_occupancy(&dev));
        printf("rx");
        for (i = 0; i < n; i++) {
            printf(" %02x", ncu_uart_recv_byte(&dev));
        }
        printf("\n");
    }
    printf("rx_occ %u stat %08" PRIx32 " line %08" PRIx32 " rx_thr %08" PRIx32 "\n",
           ncu_uart_rx_occupancy(&dev), ncu_uart_status(&dev), ncu_uart_line_status(&dev),
           ncu_reg_read(dev.base + NCU_UART_RX_THR));
    return 0;
}
