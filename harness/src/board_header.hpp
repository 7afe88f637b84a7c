// SPDX-License-Identifier: MIT
// The flight firmware's pin map from a board (`hil board-header`): the same board file
// the bench wires from, so an image and the bench's wiring of that board cannot disagree.
#pragma once
#include <string>

#include "hil/board.hpp"

namespace hil {

// firmware/src's board_config.hpp for this board; InputError if the flight firmware cannot
// run on it (it needs four ESCs on one 4-channel timer of TIM1-TIM3, the three sensors
// with the accelerometer and magnetometer on I2C, a link USART).
std::string board_header(const Board &b);

}  // namespace hil
