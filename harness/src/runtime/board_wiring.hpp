// SPDX-License-Identifier: MIT
// The board between the MCU and the world, as its board file says (hil/board.hpp): each
// sensor on its bus at its address or chip select and its data-ready line on its pin, each
// I2C bus with the faults of its lines, each ESC input on its timer channel and pin, and
// the link and console USARTs. Only what a pin is routed to reaches the other side.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "board_sensors.hpp"
#include "bus_probes.hpp"
#include "esc_protocol.hpp"
#include "fault_injector.hpp"
#include "hil/stm32f072.hpp"
#include "plant_stepper.hpp"

namespace hil {

class BoardWiring {
public:
    // i2c1_lines: the bus the chip's I2C1 drives (the chip holds I2C2's).
    BoardWiring(const RunConfig &cfg, Stm32f072 &chip, I2cBus &i2c1_lines, Scheduler &sched, BoardSensors &sensors,
                PlantStepper &plant, const FaultInjector &faults, EventSink &log);
    BoardWiring(const BoardWiring &) = delete;  // the chip's hooks point back here
    BoardWiring &operator=(const BoardWiring &) = delete;

    void wire_sensors();
    // Each ESC input follows its timer channel: the plant reaches the moment a wave changes.
    void wire_escs();
    // Each analog input's source at its pin: the flight battery through its divider (the
    // plant's motor currents at that moment), or a fixed voltage.
    void wire_analog();
    // link_tx: a byte the firmware sent on the link's TX pin; console_tx: one on the console
    // USART's, when that is another USART than the link's; port_tx: one on the TX pin of a
    // serial port the case names (serial_ports), any other USART.
    void wire_link(std::function<void(Time, uint8_t)> link_tx, std::function<void(Time, uint8_t)> console_tx,
                   std::function<void(unsigned usart, Time, uint8_t)> port_tx);
    bool console_is_link() const { return link_usart_ && console_usart_ == link_usart_; }

    // The pulses the ESCs see now (their pins, their faults at the plant's time) to the plant.
    void apply_esc_inputs();
    // A byte the link partner sends, at the firmware's RX pin.
    void link_rx(Time t, uint8_t byte, double sender_baud);
    bool routed(const BoardPin &p) const;

private:
    struct Esc {
        const EscWiring *wiring;
        Stm32f0Tim *timer;
        std::string motor;  // its faults' target: "1".."4"
        std::unique_ptr<EscInput> input;  // its protocol's decoder (runtime/esc_protocol.hpp)
    };
    void hold_escs();  // the DShot ESCs' command timeout, planned on the scheduler
    I2cBus &i2c_bus(const std::string &bus);
    Stm32f0I2c &i2c_block(const std::string &bus);
    std::function<void(Time, uint8_t)> data_read_event(const char *kind, const char *reg_name, uint8_t reg, uint8_t mask);
    AnswersAt answers_of(const std::string &role) const;
    void wire_i2c_lines();

    const RunConfig &cfg_;
    Stm32f072 &chip_;
    I2cBus &i2c1_lines_;
    Scheduler &sched_;
    BoardSensors &sensors_;
    PlantStepper &plant_;
    const FaultInjector &faults_;
    EventSink &log_;
    std::vector<std::unique_ptr<I2cProbe>> i2c_probes_;
    std::unique_ptr<SpiProbe> spi_probe_;
    std::vector<Esc> escs_;
    Scheduler::Id esc_hold_ = 0;
    bool esc_hold_added_ = false;
    Stm32f0Usart *link_usart_ = nullptr, *console_usart_ = nullptr;
};

}  // namespace hil
