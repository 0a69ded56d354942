/* Driver of the buffered UART: see uart_buffered.h. */
#include "uart_buffered.h"

#include "ncu_port.h"

static uint32_t rd(const ncu_uart *dev, size_t off)
{
    return ncu_reg_read(dev->base + off);
}

static void wr(const ncu_uart *dev, size_t off, uint32_t value)
{
    ncu_reg_write(dev->base + off, value);
}

int ncu_uart_is_transmit_full(const ncu_uart *dev)
{
    return (rd(dev, NCU_UART_STAT) & UART_BUFFERED__STAT__TX_FULL_bm) != 0u;
}

int ncu_uart_is_receive_empty(const ncu_uart *dev)
{
    return (rd(dev, NCU_UART_STAT) & UART_BUFFERED__STAT__RX_VALID_bm) == 0u;
}

void ncu_uart_send_byte(const ncu_uart *dev, uint8_t data)
{
    while (ncu_uart_is_transmit_full(dev)) {
    }
    wr(dev, NCU_UART_TX_FIFO, data);
}

uint8_t ncu_uart_recv_byte(const ncu_uart *dev)
{
    while (ncu_uart_is_receive_empty(dev)) {
    }
    return (uint8_t)(rd(dev, NCU_UART_RX_FIFO) & UART_BUFFERED__RX_FIFO__DATA_bm);
}

size_t ncu_uart_send(const ncu_uart *dev, const uint8_t *buf, size_t n)
{
    size_t i = 0;

    while (i < n && !ncu_uart_is_transmit_full(dev)) {
        wr(dev, NCU_UART_TX_FIFO, buf[i++]);
    }
    return i;
}

size_t ncu_uart_recv(const ncu_uart *dev, uint8_t *buf, size_t n)
{
    size_t i = 0;

    while (i < n && !ncu_uart_is_receive_empty(dev)) {
        buf[i++] = (uint8_t)(rd(dev, NCU_UART_RX_FIFO) & UART_BUFFERED__RX_FIFO__DATA_bm);
    }
    return i;
}

uint32_t ncu_uart_status(const ncu_uart *dev)
{
    return rd(dev, NCU_UART_STAT);
}

void ncu_uart_reset_fifos(const ncu_uart *dev)
{
    uint32_t ie = rd(dev, NCU_UART_STAT) & UART_BUFFERED__STAT__INTR_ENABLED_bm;

    /* STAT.INTR_ENABLED and CTRL.ENABLE_INTR are the same bit position (as UART Lite) */
    wr(dev, NCU_UART_CTRL, ie | UART_BUFFERED__CTRL__RST_TX_FIFO_bm |
                               UART_BUFFERED__CTRL__RST_RX_FIFO_bm);
}

void ncu_uart_enable_intr(const ncu_uart *dev)
{
    wr(dev, NCU_UART_CTRL, UART_BUFFERED__CTRL__ENABLE_INTR_bm);
}

void ncu_uart_disable_intr(const ncu_uart *dev)
{
    wr(dev, NCU_UART_CTRL, 0u);
}

unsigned ncu_uart_rx_occupancy(const ncu_uart *dev)
{
    return (unsigned)(rd(dev, NCU_UART_RX_OCC) & UART_BUFFERED__RX_OCC__COUNT_bm);
}

unsigned ncu_uart_tx_occupancy(const ncu_uart *dev)
{
    return (unsigned)(rd(dev, NCU_UART_TX_OCC) & UART_BUFFERED__TX_OCC__COUNT_bm);
}

void ncu_uart_set_rx_threshold(const ncu_uart *dev, unsigned threshold)
{
    wr(dev, NCU_UART_RX_THR, (uint32_t)threshold & UART_BUFFERED__RX_THR__THRESHOLD_bm);
}

void ncu_uart_set_irq_mask(const ncu_uart *dev, int mask_rx_data, int mask_tx_empty)
{
    wr(dev, NCU_UART_IRQ_CFG,
       (mask_rx_data ? UART_BUFFERED__IRQ_CFG__MASK_RX_DATA_bm : 0u) |
           (mask_tx_empty ? UART_BUFFERED__IRQ_CFG__MASK_TX_EMPTY_bm : 0u));
}

uint32_t ncu_uart_info(const ncu_uart *dev)
{
    return rd(dev, NCU_UART_INFO);
}

unsigned ncu_uart_tx_depth(uint32_t info)
{
    if ((info & UART_BUFFERED__INFO__VERSION_bm) == 0u) {
        return 0u;
    }
    return 1u << ((info & UART_BUFFERED__INFO__TX_DEPTH_LOG2_bm) >>
                  UART_BUFFERED__INFO__TX_DEPTH_LOG2_bp);
}

unsigned ncu_uart_rx_depth(uint32_t info)
{
    if ((info & UART_BUFFERED__INFO__VERSION_bm) == 0u) {
        return 0u;
    }
    return 1u << ((info & UART_BUFFERED__INFO__RX_DEPTH_LOG2_bm) >>
                  UART_BUFFERED__INFO__RX_DEPTH_LOG2_bp);
}

uint32_t ncu_uart_line_status(const ncu_uart *dev)
{
    return rd(dev, NCU_UART_LINE);
}

void ncu_uart_write_all(const ncu_uart *dev, const uint8_t *buf, size_t n)
{
    unsigned depth = ncu_uart_tx_depth(ncu_uart_info(dev));
    size_t i = 0;

    while (i < n) {
        if (depth == 0u) { /* a plain UART Lite: byte by byte */
            ncu_uart_send_byte(dev, buf[i++]);
        } else {
            unsigned room = depth - ncu_uart_tx_occupancy(dev);
            while (room > 0u && i < n) {
                wr(dev, NCU_UART_TX_FIFO, buf[i++]);
                room--;
            }
        }
    }
}
