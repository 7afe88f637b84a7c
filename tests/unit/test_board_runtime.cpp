// SPDX-License-Identifier: MIT
// The board side of the running bench (harness/src/runtime): the plant stepped in whole
// steps with its recent past kept for late samples; the sensors in their mounted axes and
// through their faults; the bus probes between a chip and its bus, as a bus analyser would
// see them; and the board file's wiring of the chip models.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "board_file.hpp"
#include "chip_host.hpp"
#include "runtime/board_wiring.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {
constexpr Time kStep_ns = 1'000'000;  // RigParams::step_s

RunConfig linear_plant() {
    RunConfig cfg;
    cfg.plant = "linear";
    cfg.disturbance_N_m = {{0.0, 0.05}};  // a torque that keeps the rate changing every step
    return cfg;
}

// An I2C target that keeps what reaches it.
struct Target : I2cTarget {
    std::vector<std::string> seen;
    bool start(Time, bool read) override {
        seen.push_back(read ? "start R" : "start W");
        return true;
    }
    bool write(Time, uint8_t b) override {
        seen.push_back("write " + std::to_string(b));
        return true;
    }
    uint8_t read(Time) override { return 0xA4; }
    void stop(Time) override { seen.push_back("stop"); }
};
struct SpiTargetLog : SpiTarget {
    unsigned exchanges = 0;
    void select(Time) override {}
    void deselect(Time) override {}
    uint32_t exchange(Time, uint32_t, unsigned, unsigned) override {
        ++exchanges;
        return 0x55;
    }
};
AnswersAt answers(bool present) {
    return [present](Time t) {
        DeviceAnswers a(t);
        a.present = present;
        return a;
    };
}
}  // namespace

TEST(PlantStepper, TakesWholeStepsOnlyWithItsHooksAroundEach) {
    const RunConfig cfg = linear_plant();
    PlantStepper plant(cfg);
    std::vector<Time> before, after;
    plant.before_step = [&](Time t) { before.push_back(t); };
    plant.after_step = [&](Time t, const RigState &) { after.push_back(t); };
    plant.advance_to(2'500'000);
    EXPECT_EQ(plant.now(), 2 * kStep_ns);
    EXPECT_EQ(before, (std::vector<Time>{0, kStep_ns}));
    EXPECT_EQ(after, (std::vector<Time>{kStep_ns, 2 * kStep_ns}));
    plant.advance_to(1'000);  // the past: nothing to do
    EXPECT_EQ(plant.now(), 2 * kStep_ns);
}

TEST(PlantStepper, ALateSampleReadsTheNewestStateAtOrBeforeIt) {
    const RunConfig cfg = linear_plant();
    PlantStepper plant(cfg);
    std::vector<double> rate_after_step{plant.plant().state().imu.rate_rad_s[0]};
    plant.after_step = [&](Time, const RigState &s) { rate_after_step.push_back(s.imu.rate_rad_s[0]); };
    plant.advance_to(10 * kStep_ns);
    ASSERT_EQ(rate_after_step.size(), 11u);
    EXPECT_NE(rate_after_step[3], rate_after_step[4]);
    EXPECT_EQ(plant.truth_at(4 * kStep_ns).rate_rad_s[0], rate_after_step[4]);
    EXPECT_EQ(plant.truth_at(4 * kStep_ns + 999'999).rate_rad_s[0], rate_after_step[4]);
    EXPECT_EQ(plant.truth_at(4 * kStep_ns - 1).rate_rad_s[0], rate_after_step[3]);
    EXPECT_EQ(plant.now(), 10 * kStep_ns);  // reading the past moves nothing
}

TEST(PlantStepper, ANullPlantLetsTimePassAndStepsNothing) {
    RunConfig cfg = linear_plant();
    cfg.null_plant = true;
    PlantStepper plant(cfg);
    int steps = 0;
    plant.after_step = [&](Time, const RigState &) { ++steps; };
    plant.advance_to(3'700'000);
    EXPECT_EQ(plant.now(), 3 * kStep_ns);
    EXPECT_EQ(steps, 0);
}

TEST(BoardSensors, EachChipReadsTheMotionInItsMountedAxes) {
    SensorTruth s;
    s.rate_rad_s[0] = 1;
    s.rate_rad_s[1] = 2;
    s.rate_rad_s[2] = 3;
    const SensorTruth m = mounted(s, {2, -1, 3});  // chip X on board Y, chip Y on board -X
    EXPECT_EQ(m.rate_rad_s[0], 2);
    EXPECT_EQ(m.rate_rad_s[1], -1);
    EXPECT_EQ(m.rate_rad_s[2], 3);
}

TEST(BoardSensors, TheInputFaultsOfARoleReachItsChipOnly) {
    RunConfig cfg;
    SensorWiring gyro, accel;
    gyro.role = "gyro";
    accel.role = "accel";
    accel.axes = {1, 2, -3};  // upside down
    cfg.board.sensors = {gyro, accel};
    cfg.faults = {{"sensor_bias", "accel", 0, 1, 0.5}, {"sensor_stuck", "gyro", 0, 1, 0}};
    const FaultInjector faults(cfg.faults);
    TestSink log;
    BoardSensors sensors(cfg, [](Time) { return SensorTruth{}; }, faults, log, {});
    EXPECT_DOUBLE_EQ(sensors.input("accel", 0).specific_force_m_s2[2], -9.80665 + 0.5 * 9.80665);
    EXPECT_DOUBLE_EQ(sensors.input("gyro", 0).specific_force_m_s2[2], 9.80665);
    EXPECT_TRUE(sensors.gyro().output_frozen(0));
    EXPECT_FALSE(sensors.accel().output_frozen(0));
    EXPECT_FALSE(sensors.gyro().output_stalled(0));
}

TEST(I2cProbe, AnAbsentDeviceAcknowledgesNothingAndSeesNothing) {
    Target chip;
    TestSink log;
    I2cProbe probe(0x6B, chip, [](Time, uint8_t) {}, answers(false), [] { return Time{2500}; }, [] { return true; }, log);
    EXPECT_FALSE(probe.start(100, false));
    probe.stop(200);
    EXPECT_EQ(chip.seen, (std::vector<std::string>{"stop"}));
    EXPECT_EQ(log.events, (std::vector<std::string>{"i2c_seg: addr 107 W nack scl_ns 2500 t0 100 stop 200 bytes"}));
}

TEST(I2cProbe, LogsEachSegmentWithItsBytesAndTellsTheSampleRead) {
    Target chip;
    TestSink log;
    std::vector<int> reads;
    I2cProbe probe(0x19, chip, [&](Time, uint8_t reg) { reads.push_back(reg); }, answers(true), [] { return Time{2500}; },
                   [] { return true; }, log);
    EXPECT_TRUE(probe.start(1000, false));
    EXPECT_TRUE(probe.write(1100, 0xA8));
    EXPECT_TRUE(probe.start(1200, true));  // repeated START
    EXPECT_EQ(probe.read(1300), 0xA4);
    probe.stop(1400);
    EXPECT_EQ(reads, (std::vector<int>{0xA8}));
    EXPECT_EQ(log.events, (std::vector<std::string>{"i2c_seg: addr 25 W ack scl_ns 2500 t0 1000 restart bytes 168+100",
                                                    "i2c_seg: addr 25 R ack scl_ns 2500 t0 1200 stop 1400 bytes 164+100"}));
}

TEST(SpiProbe, AnAbsentDeviceLeavesMisoHighAndTheSampleReadIsTheFirstDataByte) {
    SpiTargetLog chip;
    std::vector<int> reads;
    SpiProbe absent(chip, [&](Time, uint8_t c) { reads.push_back(c); }, answers(false));
    EXPECT_EQ(absent.exchange(0, 0xE8, 8, 3), 0xFFFFFFFFu);
    EXPECT_EQ(chip.exchanges, 0u);
    SpiProbe present(chip, [&](Time, uint8_t c) { reads.push_back(c); }, answers(true));
    present.select(0);
    present.exchange(0, 0xE8, 8, 3);  // command: read OUT_X_L, auto-increment
    EXPECT_TRUE(reads.empty());
    EXPECT_EQ(present.exchange(0, 0, 8, 3), 0x55u);
    present.select(0);
    present.exchange(0, 0xE800, 16, 3);  // command and first data byte in one frame
    EXPECT_EQ(reads, (std::vector<int>{0xE8, 0xE8}));
}

TEST(BoardWiring, ThePaperRigsSensorsAnswerAtTheirAddressesAndAnUnroutedRxLosesTheByte) {
    const std::string boards = std::string(HIL_SOURCE_DIR) + "/boards";
    RunConfig cfg;
    cfg.board = load_board(boards + "/paper-rig.yaml", boards);
    TestSink log;
    Scheduler sched;
    I2cBus i2c1;
    Stm32f072 chip(log, sched, i2c1, test_host());
    PlantStepper plant(cfg);
    const FaultInjector faults(cfg.faults);
    BoardSensors sensors(cfg, [&](Time t) { return plant.truth_at(t); }, faults, log, {});
    BoardWiring wiring(cfg, chip, i2c1, sched, sensors, plant, faults, log);
    wiring.wire_sensors();
    wiring.wire_escs();
    wiring.wire_link([](Time, uint8_t) {}, [](Time, uint8_t) {}, [](unsigned, Time, uint8_t) {});
    for (const SensorWiring &s : cfg.board.sensors) EXPECT_NE(i2c1.find(static_cast<uint8_t>(s.address)), nullptr) << s.role;
    EXPECT_TRUE(wiring.console_is_link());
    wiring.link_rx(5000, 0x42, cfg.link_baud);  // out of reset PA10 is an input, not USART1_RX
    EXPECT_EQ(log.events.back(), "uart_rx_lost: PA10 not routed to USART1_RX");
}
