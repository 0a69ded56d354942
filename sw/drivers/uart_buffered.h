/*
 * Driver of the buffered UART (opb_uart_buffered, axi_uart_buffered): the XUartLite
 * calls a program uses (send / receive bytes, status, reset FIFOs, interrupt enable),
 * with the same register sequences as Xilinx's xuartlite_l.h / xuartlite.c, plus the
 * extension registers (occupancies, RX threshold, interrupt masks, core information,
 * line status). Register offsets and bits: uart_buffered_regs.h, generated from
 * hdl/uart/uart_regs.rdl (documentation: docs/uart_regs.md).
 */
#ifndef NCU_UART_BUFFERED_H
#define NCU_UART_BUFFERED_H

#include <stddef.h>
#include <stdint.h>

#include "uart_buffered_regs.h"

#ifdef __cplusplus
extern "C" {
#endif

/* register offsets from the generated register struct */
#define NCU_UART_RX_FIFO offsetof(uart_buffered_t, RX_FIFO)
#define NCU_UART_TX_FIFO offsetof(uart_buffered_t, TX_FIFO)
#define NCU_UART_STAT    offsetof(uart_buffered_t, STAT)
#define NCU_UART_CTRL    offsetof(uart_buffered_t, CTRL)
#define NCU_UART_RX_OCC  offsetof(uart_buffered_t, RX_OCC)
#define NCU_UART_TX_OCC  offsetof(uart_buffered_t, TX_OCC)
#define NCU_UART_RX_THR  offsetof(uart_buffered_t, RX_THR)
#define NCU_UART_IRQ_CFG offsetof(uart_buffered_t, IRQ_CFG)
#define NCU_UART_INFO    offsetof(uart_buffered_t, INFO)
#define NCU_UART_LINE    offsetof(uart_buffered_t, LINE)

typedef struct {
    uintptr_t base; /* C_BASEADDR */
} ncu_uart;

/* ---- XUartLite calls ------------------------------------------------------------- */
/* XUartLite_SendByte: waits while the TX FIFO is full, then writes the byte. */
void ncu_uart_send_byte(const ncu_uart *dev, uint8_t data);
/* XUartLite_RecvByte: waits while the RX FIFO is empty, then reads a byte. */
uint8_t ncu_uart_recv_byte(const ncu_uart *dev);
/* XUartLite_Send (polled part): writes bytes until the TX FIFO is full; returns how
 * many were written. */
size_t ncu_uart_send(const ncu_uart *dev, const uint8_t *buf, size_t n);
/* XUartLite_Recv (polled part): reads bytes while the RX FIFO has data, at most n;
 * returns how many were read. */
size_t ncu_uart_recv(const ncu_uart *dev, uint8_t *buf, size_t n);
/* XUartLite_GetStatusReg: STAT (reading clears its sticky error bits). */
uint32_t ncu_uart_status(const ncu_uart *dev);
int ncu_uart_is_transmit_full(const ncu_uart *dev);
int ncu_uart_is_receive_empty(const ncu_uart *dev);
/* XUartLite_ResetFifos: both FIFOs emptied, the interrupt enable kept. */
void ncu_uart_reset_fifos(const ncu_uart *dev);
void ncu_uart_enable_intr(const ncu_uart *dev);
void ncu_uart_disable_intr(const ncu_uart *dev);

/* ---- extensions ------------------------------------------------------------------ */
unsigned ncu_uart_rx_occupancy(const ncu_uart *dev);
unsigned ncu_uart_tx_occupancy(const ncu_uart *dev);
/* RX threshold T (0 off): an interrupt when RX_OCC >= T becomes true. */
void ncu_uart_set_rx_threshold(const ncu_uart *dev, unsigned threshold);
/* IRQ_CFG: mask UART Lite's RX-data / TX-empty interrupt causes. */
void ncu_uart_set_irq_mask(const ncu_uart *dev, int mask_rx_data, int mask_tx_empty);
/* INFO, and the FIFO depths it gives (0 on a plain UART Lite, whose INFO reads 0). */
uint32_t ncu_uart_info(const ncu_uart *dev);
unsigned ncu_uart_tx_depth(uint32_t info);
unsigned ncu_uart_rx_depth(uint32_t info);
/* LINE (reading clears BREAK and TX_DROP). */
uint32_t ncu_uart_line_status(const ncu_uart *dev);
/* Sends a whole buffer: waits for room as needed (TX_OCC tells how much fits, so a
 * record that fits the FIFO goes in with one occupancy read). */
void ncu_uart_write_all(const ncu_uart *dev, const uint8_t *buf, size_t n);

#ifdef __cplusplus
}
#endif

#endif /* NCU_UART_BUFFERED_H */
