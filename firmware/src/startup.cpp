// SPDX-License-Identifier: MIT
// Start-up for STM32F072RB: vector table (RM0091 §11.1.3 Table 37), reset handler
// (.data copy, .bss zero, constructors, main) and fault handlers (record, then reset).
#include <stdint.h>

#include "board.hpp"
#include "clock.hpp"
#include "cortex_m.hpp"
#include "esc_pwm.hpp"
#include "fault_record.hpp"
#include "i2c_master.hpp"
#include "rc_input.hpp"
#include "regs/nvic.hpp"
#include "stack_watermark.hpp"
#include "uart_link.hpp"

int main();

// Linker script symbols (stm32f072rb.ld).
extern "C" {
extern uint32_t _estack;
extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss;
extern uint32_t _ram_start, _ram_end;
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();

[[noreturn]] void Reset_Handler();
void SysTick_Handler();  // main.cpp: the sensor-read deadline
void Fault_Handler();
void NMI_Handler();
[[noreturn]] void fault_entry(const uint32_t *frame, uint32_t exc_return);
void nmi_entry(const uint32_t *frame, uint32_t exc_return);
}

namespace fault_record {

__attribute__((section(".noinit"))) Record g_record;

bool valid() { return (g_record.magic == kFresh || g_record.magic == kReported) && g_record.check == ~g_record.magic; }

bool take_unreported() {
    if (g_record.magic != kFresh || g_record.check != ~kFresh) return false;
    g_record.magic = kReported;
    g_record.check = ~kReported;
    return true;
}

uint32_t streak() { return valid() ? g_record.streak : 0u; }

void clear_streak() {
    if (valid()) g_record.streak = 0u;
}

}  // namespace fault_record

namespace {

using Handler = void (*)();

constexpr uint32_t kIpsrExceptionNumber = 0x3Fu;  // IPSR[5:0], ARMv6-M ARM §B1.4.2

[[noreturn]] void request_system_reset() {
    cortex::data_sync_barrier();
    for (;;) {
        // ARMv6-M ARM §B3.2.6: VECTKEY 0x05FA with SYSRESETREQ; the reset follows
        // within a few cycles, so this loop only repeats the request.
        nvic::aircr().write(nvic::Aircr::VECTKEY::of(nvic::Aircr::kVectKey) | nvic::Aircr::SYSRESETREQ);
        cortex::data_sync_barrier();
    }
}

struct VectorTable {
    const void *initial_sp;
    Handler reset;
    Handler nmi;
    Handler hard_fault;
    Handler reserved_4_10[7];
    Handler svcall;
    Handler reserved_12_13[2];
    Handler pendsv;
    Handler systick;
    Handler irq[32];
};
static_assert(sizeof(VectorTable) == 48 * 4, "16 system vectors + 32 IRQs");

// The board's lines (board.hpp: the period clock TIM1_BRK_UP_TRG_COM 13, TIM2 15, TIM3 16 or,
// with DShot ESCs, TIM7 18; I2C1 23 or I2C2 24; USART1 27 or USART2 28; DMA1_Channel2_3 10 or
// DMA1_Channel4_5_6_7 11).
constexpr Handler irq_table_entry(unsigned irq) {
    return irq == board::irq::kLinkTxDma  ? LinkTxDma_IRQHandler
           : irq == board::irq::kPeriodTimer ? EscTimer_IRQHandler
           : irq == board::irq::kSensorI2c ? SensorI2c_IRQHandler
           : irq == board::irq::kLink      ? Link_IRQHandler
           : irq == board::irq::kRcInput   ? RcInput_IRQHandler
                                           : Fault_Handler;
}

}  // namespace

// Every vector this firmware does not use goes to the fault path: an unexpected
// exception is a bug, so it is recorded and the chip reset like a HardFault.
__attribute__((section(".isr_vector"), used)) const VectorTable g_vectors = {
    &_estack,
    Reset_Handler,
    NMI_Handler,    // NMI: the clock security system, else a fault
    Fault_Handler,  // HardFault
    {nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr},
    Fault_Handler,  // SVCall
    {nullptr, nullptr},
    Fault_Handler,  // PendSV
    SysTick_Handler,
    {
        irq_table_entry(0),  irq_table_entry(1),  irq_table_entry(2),  irq_table_entry(3),
        irq_table_entry(4),  irq_table_entry(5),  irq_table_entry(6),  irq_table_entry(7),
        irq_table_entry(8),  irq_table_entry(9),  irq_table_entry(10), irq_table_entry(11),
        irq_table_entry(12), irq_table_entry(13), irq_table_entry(14), irq_table_entry(15),
        irq_table_entry(16), irq_table_entry(17), irq_table_entry(18), irq_table_entry(19),
        irq_table_entry(20), irq_table_entry(21), irq_table_entry(22), irq_table_entry(23),
        irq_table_entry(24), irq_table_entry(25), irq_table_entry(26), irq_table_entry(27),
        irq_table_entry(28), irq_table_entry(29), irq_table_entry(30), irq_table_entry(31),
    },
};

extern "C" void Reset_Handler() {
    for (uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
    for (uint32_t *dst = &_sbss; dst < &_ebss;) *dst++ = 0;
    stack_watermark::paint();
    for (auto *ctor = __preinit_array_start; ctor < __preinit_array_end; ++ctor) (*ctor)();
    for (auto *ctor = __init_array_start; ctor < __init_array_end; ++ctor) (*ctor)();
    main();
    request_system_reset();  // main never returns; if it did, start over
}

// r0 = the stacked exception frame (MSP or PSP, by EXC_RETURN bit 2), r1 = EXC_RETURN.
#define STACKED_FRAME_TO_R0 \
    "movs r0, #4\n"         \
    "mov r1, lr\n"          \
    "tst r0, r1\n"          \
    "bne 1f\n"              \
    "mrs r0, msp\n"         \
    "b 2f\n"                \
    "1:\n"                  \
    "mrs r0, psp\n"         \
    "2:\n"

// Passes the stacked exception frame to fault_entry.
extern "C" __attribute__((naked)) void Fault_Handler() {
    __asm volatile(STACKED_FRAME_TO_R0 "bl fault_entry\n");
}

// The NMI returns when it was the clock security system; any other cause is a fault.
// EXC_RETURN is kept on the stack and popped into PC to return from the exception.
extern "C" __attribute__((naked)) void NMI_Handler() {
    __asm volatile(STACKED_FRAME_TO_R0
                   "push {r1, lr}\n"
                   "bl nmi_entry\n"
                   "pop {r1, pc}\n");
}

extern "C" void nmi_entry(const uint32_t *frame, uint32_t exc_return) {
    if (!clock::handle_css_nmi()) fault_entry(frame, exc_return);
}

extern "C" void fault_entry(const uint32_t *frame, uint32_t exc_return) {
    using fault_record::g_record;
    const bool was_valid = fault_record::valid();
    g_record.count = was_valid ? g_record.count + 1u : 1u;
    g_record.streak = was_valid ? g_record.streak + 1u : 1u;
    g_record.exception = cortex::ipsr() & kIpsrExceptionNumber;
    g_record.exc_return = exc_return;
    // The 8-word frame is read only if it lies wholly in RAM and is word aligned;
    // a corrupt stack pointer must not fault the fault handler.
    const uintptr_t sp = reinterpret_cast<uintptr_t>(frame);
    const bool frame_ok = (sp & 3u) == 0u && sp >= reinterpret_cast<uintptr_t>(&_ram_start) &&
                          sp + 8u * 4u <= reinterpret_cast<uintptr_t>(&_ram_end);
    g_record.lr = frame_ok ? frame[5] : 0u;
    g_record.pc = frame_ok ? frame[6] : 0u;
    g_record.xpsr = frame_ok ? frame[7] : 0u;
    g_record.magic = fault_record::kFresh;
    g_record.check = ~fault_record::kFresh;
    request_system_reset();
}
