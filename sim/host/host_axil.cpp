// Host port layer for axi_uart_buffered Verilated as Vtop (verilator --prefix Vtop):
// ncu_reg_read / ncu_reg_write of sw/drivers/ncu_port.h as single AXI4-Lite
// transactions (addresses relative to NCU_UART_BASE, which the program uses as base),
// the serial line looped back (rx = tx) and decoded (8N1, the bit time in clocks from
// +bit_clocks=N, default 64), and main(), which resets the core and runs app_main().
// At the end it prints to stderr the cycles, the transactions and their SLVERR count,
// and the decoded line bytes as "line: xx xx ..." (the test compares them with the
// model). FSL access is not wired: it aborts.

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "Vtop.h"
#include "verilated.h"

#include "ncu_port.h"

extern "C" int app_main(int argc, char **argv);

namespace {

const uintptr_t kBase = 0x40600000u;   // NCU_UART_BASE of the test programs
const unsigned long long kMaxCycles = 100000000ULL;

Vtop *top = nullptr;
unsigned long long cycles = 0;
unsigned long long transactions = 0;
unsigned long long slverr = 0;
unsigned bit_clocks = 64;

// line decoder: falling edge -> sample the middle of the start, 8 data and stop bits
std::vector<unsigned> line_bytes;
unsigned long long frame_errors = 0;
int dec_phase = -1;            // -1 idle, else clocks since the start edge
unsigned dec_byte = 0;
bool prev_tx = true;

void decode(bool tx)
{
    if (dec_phase < 0) {
        if (prev_tx && !tx) {
            dec_phase = 0;
            dec_byte = 0;
        }
    } else {
        dec_phase++;
        const unsigned half = bit_clocks / 2;
        if (dec_phase >= (int)half && (dec_phase - half) % bit_clocks == 0) {
            const unsigned bit = (dec_phase - half) / bit_clocks;   // 0 start .. 9 stop
            if (bit >= 1 && bit <= 8) {
                dec_byte |= (unsigned)tx << (bit - 1);
            } else if (bit == 9) {
                if (tx) {
                    line_bytes.push_back(dec_byte);
                } else {
                    frame_errors++;
                }
                dec_phase = -1;
            }
        }
    }
    prev_tx = tx;
}

void tick()
{
    top->rx = top->tx;            // loopback
    top->eval();
    top->s_axi_aclk = 1;
    top->eval();
    top->s_axi_aclk = 0;
    top->eval();
    decode(top->tx);
    if (++cycles > kMaxCycles) {
        std::fprintf(stderr, "host_axil: no progress after %llu cycles\n", cycles);
        std::exit(3);
    }
}

uint32_t offset(uintptr_t addr)
{
    if (addr < kBase || addr - kBase >= 64u || (addr & 3u) != 0u) {
        std::fprintf(stderr, "host_axil: address 0x%lx outside the core\n", (unsigned long)addr);
        std::exit(3);
    }
    return (uint32_t)(addr - kBase);
}

}  // namespace

extern "C" uint32_t ncu_reg_read(uintptr_t addr)
{
    top->s_axi_araddr = offset(addr);
    top->s_axi_arvalid = 1;
    top->s_axi_rready = 1;
    for (;;) {                                  // address handshake
        top->eval();
        const bool done = top->s_axi_arready;
        tick();
        if (done) {
            break;
        }
    }
    top->s_axi_arvalid = 0;
    uint32_t data = 0;
    for (;;) {                                  // data handshake
        top->eval();
        const bool done = top->s_axi_rvalid;
        data = top->s_axi_rdata;
        const unsigned resp = top->s_axi_rresp;
        tick();
        if (done) {
            slverr += resp == 2u;
            break;
        }
    }
    top->s_axi_rready = 0;
    transactions++;
    return data;
}

extern "C" void ncu_reg_write(uintptr_t addr, uint32_t value)
{
    top->s_axi_awaddr = offset(addr);
    top->s_axi_awvalid = 1;
    top->s_axi_wdata = value;
    top->s_axi_wstrb = 0xF;
    top->s_axi_wvalid = 1;
    top->s_axi_bready = 1;
    for (;;) {
        top->eval();
        const bool done = top->s_axi_awready && top->s_axi_wready;
        tick();
        if (done) {
            break;
        }
    }
    top->s_axi_awvalid = 0;
    top->s_axi_wvalid = 0;
    for (;;) {
        top->eval();
        const bool done = top->s_axi_bvalid;
        const unsigned resp = top->s_axi_bresp;
        tick();
        if (done) {
            slverr += resp == 2u;
            break;
        }
    }
    top->s_axi_bready = 0;
    transactions++;
}

extern "C" void ncu_fsl_put(unsigned link, uint32_t, int)
{
    std::fprintf(stderr, "host_axil: no FSL link %u\n", link);
    std::exit(3);
}

extern "C" int ncu_fsl_get(unsigned link, uint32_t *)
{
    std::fprintf(stderr, "host_axil: no FSL link %u\n", link);
    std::exit(3);
}

int main(int argc, char **argv)
{
    Verilated::commandArgs(argc, argv);
    const char *arg = Verilated::commandArgsPlusMatch("bit_clocks=");
    if (arg && std::strlen(arg) > 12) {
        bit_clocks = (unsigned)std::atoi(arg + 12);
    }
    top = new Vtop;
    top->s_axi_aclk = 0;
    top->s_axi_aresetn = 0;
    top->rx = 1;
    for (int i = 0; i < 4; i++) {
        tick();
    }
    top->s_axi_aresetn = 1;
    for (unsigned i = 0; i < 12 * bit_clocks; i++) {    // the receiver arms after a frame
        tick();
    }
    const int rc = app_main(argc, argv);
    for (unsigned i = 0; i < 12 * bit_clocks; i++) {    // the last frame leaves the line
        tick();
    }
    std::fprintf(stderr, "host_axil: %llu cycles, %llu transactions, %llu SLVERR, "
                 "%llu frame errors\n", cycles, transactions, slverr, frame_errors);
    std::fprintf(stderr, "line:");
    for (unsigned b : line_bytes) {
        std::fprintf(stderr, " %02x", b);
    }
    std::fprintf(stderr, "\n");
    top->final();
    delete top;
    return rc;
}
