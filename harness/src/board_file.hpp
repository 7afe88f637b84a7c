// SPDX-License-Identifier: MIT
// Board files (boards/*.yaml): YAML -> Board, every key checked (file:line: key), every pin
// against the MCU's alternate-function table (boards/mcu/NAME.yaml, DS9826 tables 13-15):
// a pin used twice, an AF the pin lacks, a chip on a bus the MCU or the board lacks, an
// address clash are errors. The flight firmware's header made from a board: board_header.hpp.
#pragma once
#include <string>
#include <vector>

#include "hil/board.hpp"

namespace hil {

// The board of the paper's rig, the one a case runs on unless it names another.
constexpr const char *kDefaultBoard = "paper-rig";

// The bench's boards folder: $HIL_BOARDS_DIR, else the source tree's boards/.
std::string default_boards_dir();

// Loads and checks a board file. boards_dir holds mcu/NAME.yaml (the MCU tables).
Board load_board(const std::string &path, const std::string &boards_dir);
// Whether `board:` (or `rig:`) in a case is a name (a file in the bench's folder: letters,
// digits, '-', '_') rather than a path to a file beside the case.
bool is_preset_name(const std::string &value);

// A board the user names on the command line (--board, hil board-header): NAME in
// boards_dir, or a board file anywhere (the user's own word: no tree limit). InputError if
// there is no such file.
Board load_named_board(const std::string &name_or_file, const std::string &boards_dir);

// A pin of the board's MCU by name (PA0 ...), as a case names it: its port and number, and
// with a signal (USART2_RX) the alternate function that carries it there. False, and why,
// if the MCU has no such pin or the pin no such signal.
bool mcu_pin(const Board &b, const std::string &boards_dir, const std::string &name, const std::string &signal, BoardPin &pin,
             std::string &why);

// The boards shipped in boards_dir (sorted by name), for `hil boards`.
std::vector<Board> list_boards(const std::string &boards_dir);

// The board file's keys, from the loader's own tables, as Markdown (docs/BOARDS.md).
std::string board_schema_markdown();

}  // namespace hil
