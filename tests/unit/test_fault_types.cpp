// SPDX-License-Identifier: MIT
// The fault types as the running bench applies them (harness/src/runtime/fault_types.cpp):
// the same types as the case loader's schema, each with its effect, in the order the
// effects apply, active in [start_s, end_s), the first the case lists of a type winning;
// and the one-shot effects at a fault's start and end.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "case_file.hpp"
#include "runtime/fault_injector.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr Time kMs = 1'000'000;

FaultSpec fault(const std::string &type, const std::string &target, double start_s, double end_s, double value = 0) {
    return {type, target, start_s, end_s, value};
}

// The gyro's input at t with these faults: a rate of 1 rad/s on every axis.
SensorTruth gyro_input(const std::vector<FaultSpec> &faults, Time t) {
    const FaultInjector injector(faults);
    SensorTruth s;
    for (double &r : s.rate_rad_s) r = 1.0;
    SensedInput in{t, s, s.rate_rad_s, kPi / 180.0, true, 1};
    injector.apply("gyro", t, in);
    return s;
}

EscPulse esc_pulse(const std::vector<FaultSpec> &faults, double high_s) {
    const FaultInjector injector(faults);
    EscPulse p{{2.5e-3, high_s}, 1000e-6};
    injector.apply("1", 0, p);
    return p;
}

// Every one-shot effect as a line, in the order they happen.
struct ActionLog : FaultActions {
    std::vector<std::string> lines;
    void event(Time t, const char *kind, const std::string &text) override {
        lines.push_back(std::to_string(t) + " " + kind + ": " + text);
    }
    void stop_crystal(Time t) override { lines.push_back(std::to_string(t) + " crystal stops"); }
    void reset_mcu(Stm32f0Rcc::ResetCause cause, bool sram_lost) override {
        lines.push_back(std::string("reset ") + (cause == Stm32f0Rcc::ResetCause::Pin ? "pin" : "power-on") +
                        (sram_lost ? ", SRAM lost" : ""));
    }
    void flip_flash_bits(uint32_t offset, uint8_t bits) override {
        lines.push_back("flash offset " + std::to_string(offset) + " bits " + std::to_string(bits));
    }
    void refresh_irq(unsigned line, Time t) override { lines.push_back(std::to_string(t) + " irq " + std::to_string(line)); }
};
}  // namespace

TEST(FaultTypes, EachTypeOnceWithAWholeSchema) {
    std::set<std::string> names;
    for (const FaultType &t : fault_types()) {
        EXPECT_TRUE(names.insert(t.name).second) << t.name << " listed twice";
        EXPECT_NE(t.target_ok, nullptr) << t.name;
        EXPECT_NE(std::string(t.targets), "") << t.name;
        EXPECT_NE(std::string(t.meaning), "") << t.name;
        if (t.value_unit) EXPECT_LT(t.value_min, t.value_max) << t.name;
        else EXPECT_EQ(t.value_min, t.value_max) << t.name << " takes no value";
    }
    EXPECT_TRUE(fault_type("sensor_saturated")->target_ok("gyro"));
    EXPECT_FALSE(fault_type("sensor_saturated")->target_ok("accel"));
    EXPECT_EQ(fault_type("no_such_fault"), nullptr);
}

TEST(FaultTypes, EveryTypeDoesSomething) {
    for (const FaultType &t : fault_types())
        EXPECT_TRUE(!std::holds_alternative<std::monostate>(t.effect) || t.begins) << t.name << " has neither an effect nor a start";
}

TEST(FaultInjector, RefusesATypeItDoesNotKnowAndABlockFaultOffTheBlocks) {
    const std::vector<FaultSpec> unknown = {fault("sensor_melted", "gyro", 0, 1)};
    EXPECT_THROW(FaultInjector{unknown}, std::runtime_error);
    const std::vector<FaultSpec> off_block = {fault("irq_stuck", "gyro", 0, 1)};
    EXPECT_THROW(FaultInjector{off_block}, std::runtime_error);
}

TEST(FaultInjector, ActiveFromStartUntilJustBeforeEnd) {
    const std::vector<FaultSpec> f = {fault("sensor_bias", "gyro", 0.010, 0.020, 10)};
    const double biased = 1.0 + 10 * kPi / 180.0;
    EXPECT_DOUBLE_EQ(gyro_input(f, 10 * kMs - 1).rate_rad_s[0], 1.0);
    EXPECT_DOUBLE_EQ(gyro_input(f, 10 * kMs).rate_rad_s[0], biased);
    EXPECT_DOUBLE_EQ(gyro_input(f, 20 * kMs - 1).rate_rad_s[2], biased);
    EXPECT_DOUBLE_EQ(gyro_input(f, 20 * kMs).rate_rad_s[0], 1.0);
}

TEST(FaultInjector, TheGainErrorActsBeforeTheOffsetWhateverTheCaseOrder) {
    const std::vector<FaultSpec> f = {fault("sensor_bias", "gyro", 0, 1, 90), fault("sensor_scale", "gyro", 0, 1, 1.0)};
    EXPECT_DOUBLE_EQ(gyro_input(f, 0).rate_rad_s[1], 2.0 + kPi / 2);  // (1 rad/s x 2) + 90 dps
}

TEST(FaultInjector, OfTwoFaultsOfATypeTheFirstTheCaseListsActs) {
    const std::vector<FaultSpec> f = {fault("sensor_bias", "gyro", 0, 1, 90), fault("sensor_bias", "gyro", 0, 1, 180)};
    EXPECT_DOUBLE_EQ(gyro_input(f, 0).rate_rad_s[0], 1.0 + kPi / 2);
}

TEST(FaultInjector, ADriftGrowsFromItsStartAndSaturationPinsTheXRate) {
    const std::vector<FaultSpec> drift = {fault("sensor_drift", "gyro", 1.0, 5.0, 9)};
    EXPECT_NEAR(gyro_input(drift, 3000 * kMs).rate_rad_s[0], 1.0 + 2 * 9 * kPi / 180.0, 1e-12);  // 2 s at 9 dps/s
    const std::vector<FaultSpec> saturated = {fault("sensor_saturated", "gyro", 0, 1)};
    const SensorTruth s = gyro_input(saturated, 0);
    EXPECT_GT(s.rate_rad_s[0] * 180.0 / kPi, 2000.0);  // past the widest full scale
    EXPECT_DOUBLE_EQ(s.rate_rad_s[1], 1.0);
}

TEST(FaultInjector, NoiseIsTheSameDrawFor100UsAndAnotherAfter) {
    const std::vector<FaultSpec> f = {fault("sensor_noise", "gyro", 0, 1, 10)};
    const double a = gyro_input(f, 0).rate_rad_s[0], b = gyro_input(f, 99'999).rate_rad_s[0], c = gyro_input(f, 100'000).rate_rad_s[0];
    EXPECT_NE(a, 1.0);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
}

TEST(FaultInjector, FaultsActOnTheirTargetOnly) {
    const std::vector<FaultSpec> f = {fault("sensor_bias", "accel", 0, 1, 1)};
    EXPECT_DOUBLE_EQ(gyro_input(f, 0).rate_rad_s[0], 1.0);
    const FaultInjector injector(f);
    SensorTruth s;
    SensedInput in{0, s, s.specific_force_m_s2, 9.80665, false, 1};
    injector.apply("accel", 0, in);
    EXPECT_DOUBLE_EQ(s.specific_force_m_s2[2], 2 * 9.80665);  // 1 g on top of gravity
}

TEST(FaultInjector, EscFaultsChangeThePulseTheEscSees) {
    EXPECT_EQ(esc_pulse({fault("motor_out", "1", 0, 1)}, 1500e-6).wave, PwmWave{});
    EXPECT_DOUBLE_EQ(esc_pulse({fault("esc_stuck", "1", 0, 1, 1200)}, 1500e-6).wave.high_s, 1200e-6);
    EXPECT_DOUBLE_EQ(esc_pulse({fault("weak_motor", "1", 0, 1, 0.5)}, 1800e-6).wave.high_s, 1400e-6);  // half of 800 us of command
    EXPECT_DOUBLE_EQ(esc_pulse({fault("weak_motor", "1", 0, 1, 0.5)}, 900e-6).wave.high_s, 900e-6);    // below zero thrust: as sent
    EXPECT_DOUBLE_EQ(esc_pulse({fault("weak_motor", "2", 0, 1, 0.5)}, 1800e-6).wave.high_s, 1800e-6);  // another motor's
}

TEST(FaultInjector, LinkFaultsDropFlipOrDelayTheBenchsBytes) {
    const std::vector<FaultSpec> f = {fault("link_lost", "rx", 0, 1), fault("link_corrupt", "rx", 1, 2), fault("link_delay", "rx", 2, 3, 0.25)};
    const FaultInjector injector(f);
    const auto byte_at = [&](double t_s) {
        LinkByte b;
        b.value = 0x41;
        injector.apply("rx", static_cast<Time>(t_s * 1e9), b);
        return b;
    };
    EXPECT_FALSE(byte_at(0.5).arrives);
    EXPECT_TRUE(byte_at(1.5).arrives);
    EXPECT_EQ(byte_at(1.5).value, 0x51);
    EXPECT_EQ(byte_at(2.5).delay_ns, 250'000'000);
    EXPECT_EQ(byte_at(2.5).value, 0x41);
}

TEST(FaultInjector, DeviceAndLineFaultsSayHowTheBusAnswers) {
    const std::vector<FaultSpec> f = {fault("clock_stretch", "gyro", 0, 0.5), fault("i2c_corrupt", "gyro", 0, 1),
                                      fault("sda_low", "i2c1", 0.25, 0.75)};
    const FaultInjector injector(f);
    DeviceAnswers d(100);
    injector.apply("gyro", 100, d);
    EXPECT_TRUE(d.present);
    EXPECT_TRUE(d.takes_data);
    EXPECT_EQ(d.read_flips, 0x01);
    EXPECT_EQ(d.scl_held_until, 500 * kMs);
    I2cLines early(100), held(300 * kMs);
    injector.apply("i2c1", 100, early);
    injector.apply("i2c1", 300 * kMs, held);
    EXPECT_EQ(early.sda_held_until, 100);
    EXPECT_EQ(held.sda_held_until, 750 * kMs);
}

TEST(FaultInjector, AHeldBusHasARepeatedStartEvery115UsUntilItsEnd) {
    const std::vector<FaultSpec> f = {fault("i2c_bus_held", "i2c1", 0.010, 0.020)};
    const FaultInjector injector(f);
    const auto lines = [&](Time t) {
        I2cLines l(t);
        injector.apply("i2c1", t, l);
        return l;
    };
    EXPECT_EQ(lines(9 * kMs).foreign_start, kNever);
    EXPECT_EQ(lines(9 * kMs).held_until, 9 * kMs);
    EXPECT_EQ(lines(10 * kMs).foreign_start, 10 * kMs);
    EXPECT_EQ(lines(10 * kMs + 114'999).foreign_start, 10 * kMs);
    EXPECT_EQ(lines(10 * kMs + 115'000).foreign_start, 10 * kMs + 115'000);
    EXPECT_EQ(lines(15 * kMs).held_until, 20 * kMs);
    EXPECT_EQ(lines(20 * kMs).foreign_start, kNever);  // its STOP
    EXPECT_TRUE(injector.has("i2c1", "i2c_bus_held"));
    EXPECT_FALSE(injector.has("i2c2", "i2c_bus_held"));
}

TEST(FaultInjector, ThePllAndFlashFaultsActWhileTheyLast) {
    const std::vector<FaultSpec> f = {fault("pll_no_lock", "pll", 0, 0.5), fault("flash_erase_stuck", "flash", 1, 2)};
    const FaultInjector injector(f);
    Pll early, late;
    injector.apply("pll", 0, early);
    injector.apply("pll", 500 * kMs, late);
    EXPECT_FALSE(early.locks);
    EXPECT_TRUE(late.locks);
    FlashErase before(999 * kMs), during(1500 * kMs);
    injector.apply("flash", 999 * kMs, before);
    injector.apply("flash", 1500 * kMs, during);
    EXPECT_EQ(before.held_until, 999 * kMs);
    EXPECT_EQ(during.held_until, 2000 * kMs);
}

TEST(FaultInjector, ATransferEndsByTheFirstLineFaultTheCaseListsInItsWindow) {
    const std::vector<FaultSpec> f = {fault("sda_low", "i2c1", 0, 1), fault("i2c_bus_error", "i2c1", 0.010, 0.011),
                                      fault("i2c_arbitration_lost", "i2c1", 0.0105, 0.020)};
    const FaultInjector injector(f);
    EXPECT_TRUE(injector.acts_on_lines("i2c1"));
    EXPECT_FALSE(injector.acts_on_lines("i2c2"));
    EXPECT_EQ(injector.transfer_fault("i2c1", 9 * kMs, 10 * kMs), I2cBus::LineFault::none);  // sda_low ends no transfer
    EXPECT_EQ(injector.transfer_fault("i2c1", 10'400'000, 10'600'000), I2cBus::LineFault::bus_error);
    EXPECT_EQ(injector.transfer_fault("i2c1", 11 * kMs, 12 * kMs), I2cBus::LineFault::arbitration_lost);
    EXPECT_EQ(injector.transfer_fault("i2c2", 10'400'000, 10'600'000), I2cBus::LineFault::none);
}

TEST(FaultInjector, BlockFaultsActOnTheBlocksLineAndAddresses) {
    const std::vector<FaultSpec> f = {fault("irq_stuck", "tim3", 0, 1), fault("bus_error", "i2c1", 0, 1)};
    const FaultInjector injector(f);
    EXPECT_TRUE(injector.block_with_irq(16, 0).irq_held);  // TIM3's NVIC line (RM0091 table 37)
    EXPECT_FALSE(injector.block_with_irq(23, 0).irq_held);
    EXPECT_FALSE(injector.block_with_irq(16, 1'000'000'000).irq_held);
    EXPECT_EQ(injector.block_at(0x40005418, 0).accesses_fail, &f[1]);  // I2C1_RXDR (RM0091 2.2.2: I2C1 at 0x40005400)
    EXPECT_EQ(injector.block_at(0x40005800, 0).accesses_fail, nullptr);  // I2C2
    EXPECT_EQ(injector.block_at(0x40000400, 0).accesses_fail, nullptr);  // TIM3: held, not failing
}

TEST(FaultInjector, OneShotEffectsHappenAtTheFaultsStartAndEnd) {
    const std::vector<FaultSpec> f = {fault("mcu_reset", "power", 0.001, 0.002), fault("flash_corrupt", "params", 0.003, 0.004),
                                      fault("irq_stuck", "usart1", 0.005, 0.006), fault("crystal_failure", "hse", 0.007, 0.008)};
    const FaultInjector injector(f);
    Scheduler sched;
    ActionLog log;
    injector.schedule(sched, log);
    sched.run_due(10 * kMs);
    const std::vector<std::string> expected = {
        "1000000 fault_start: mcu_reset power", "reset power-on, SRAM lost", "2000000 fault_end: mcu_reset power",
        "3000000 fault_start: flash_corrupt params", "flash offset 129036 bits 1",  // the parameter page 0x1F800, byte 12
        "3000000 flash: fault: bit 0 of the parameter page's byte 12 flipped", "4000000 fault_end: flash_corrupt params",
        "5000000 fault_start: irq_stuck usart1", "5000000 irq 27", "6000000 fault_end: irq_stuck usart1", "6000000 irq 27",
        "7000000 fault_start: crystal_failure hse", "7000000 crystal stops", "8000000 fault_end: crystal_failure hse"};
    EXPECT_EQ(log.lines, expected);
}

TEST(FaultInjector, ACrystalFailureStopsTheCrystalWhileItLasts) {
    const std::vector<FaultSpec> f = {fault("crystal_failure", "hse", 1, 2)};
    const FaultInjector injector(f);
    Crystal before, during;
    injector.apply("hse", 0, before);
    injector.apply("hse", 1'500'000'000, during);
    EXPECT_TRUE(before.oscillates);
    EXPECT_FALSE(during.oscillates);
}
