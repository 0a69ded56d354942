// Host port layer for an FSL kernel (matinv6x6, dwt_db5_pipeline) Verilated as Vtop
// (verilator --prefix Vtop): ncu_fsl_put / ncu_fsl_get of sw/drivers/ncu_port.h on the
// kernel's FSL ports, through two 16-word FIFOs as fsl_v20 links (link 0 only), and
// main(), which resets the kernel and runs the C program's app_main(). The clock only
// runs while the program waits on a link. At the end it prints the cycle count to
// stderr. Register access is not wired (the kernels have none): it aborts.

#include <cstdio>
#include <cstdlib>
#include <deque>
#include <utility>

#include "Vtop.h"
#include "verilated.h"

#include "ncu_port.h"

extern "C" int app_main(int argc, char **argv);

namespace {

const size_t kDepth = 16;                     // fsl_v20's default C_FSL_DEPTH
const unsigned long long kMaxCycles = 50000000ULL;

Vtop *top = nullptr;
unsigned long long cycles = 0;
std::deque<std::pair<uint32_t, bool>> to_core;     // the kernel's input link
std::deque<std::pair<uint32_t, bool>> from_core;   // its output link

void tick()
{
    // inputs for this cycle (the clock is low)
    top->FSL_S_Exists = !to_core.empty();
    top->FSL_S_Data = to_core.empty() ? 0u : to_core.front().first;
    top->FSL_S_Control = to_core.empty() ? 0u : to_core.front().second;
    top->FSL_M_Full = from_core.size() >= kDepth;
    top->eval();
    const bool read = top->FSL_S_Read && !to_core.empty();
    const bool write = top->FSL_M_Write && from_core.size() < kDepth;
    const uint32_t data = top->FSL_M_Data;
    const bool control = top->FSL_M_Control;
    top->FSL_Clk = 1;
    top->eval();
    top->FSL_Clk = 0;
    top->eval();
    if (read) {
        to_core.pop_front();
    }
    if (write) {
        from_core.emplace_back(data, control);
    }
    if (++cycles > kMaxCycles) {
        std::fprintf(stderr, "host_fsl: no progress after %llu cycles\n", cycles);
        std::exit(3);
    }
}

void check_link(unsigned link)
{
    if (link != 0) {
        std::fprintf(stderr, "host_fsl: link %u is not connected\n", link);
        std::exit(3);
    }
}

}  // namespace

extern "C" void ncu_fsl_put(unsigned link, uint32_t data, int control)
{
    check_link(link);
    while (to_core.size() >= kDepth) {
        tick();
    }
    to_core.emplace_back(data, control != 0);
}

extern "C" int ncu_fsl_get(unsigned link, uint32_t *data)
{
    check_link(link);
    while (from_core.empty()) {
        tick();
    }
    *data = from_core.front().first;
    const int control = from_core.front().second;
    from_core.pop_front();
    return control;
}

extern "C" uint32_t ncu_reg_read(uintptr_t addr)
{
    std::fprintf(stderr, "host_fsl: no registers (read 0x%lx)\n", (unsigned long)addr);
    std::exit(3);
}

extern "C" void ncu_reg_write(uintptr_t addr, uint32_t)
{
    std::fprintf(stderr, "host_fsl: no registers (write 0x%lx)\n", (unsigned long)addr);
    std::exit(3);
}

int main(int argc, char **argv)
{
    Verilated::commandArgs(argc, argv);
    top = new Vtop;
    top->FSL_Clk = 0;
    top->FSL_S_Clk = 0;
    top->FSL_M_Clk = 0;
    top->FSL_Rst = 1;
    for (int i = 0; i < 4; i++) {
        tick();
    }
    top->FSL_Rst = 0;
    const int rc = app_main(argc, argv);
    // let the kernel finish anything it still writes: the program must have read it all
    for (int i = 0; i < 1000; i++) {
        tick();
    }
    std::fprintf(stderr, "host_fsl: %llu cycles\n", cycles);
    if (rc == 0 && !from_core.empty()) {
        std::fprintf(stderr, "host_fsl: %zu words left unread\n", from_core.size());
        top->final();
        delete top;
        return 4;
    }
    top->final();
    delete top;
    return rc;
}
