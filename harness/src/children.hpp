// SPDX-License-Identifier: MIT
// The processes a hil command starts (QEMU for `hil run`, `hil run`s for a suite or a
// gate) stop with it: SIGINT, SIGTERM or SIGHUP to the command is passed on to each of
// them before the command itself ends by that signal.
#pragma once
#include <sys/types.h>

namespace hil {

// Installs the handlers (once); `stop_signal` is what each child is sent: SIGKILL for an
// emulator, SIGTERM for a `hil run` (which then stops its own emulator).
void stop_children_on_signals(int stop_signal);
void track_child(pid_t pid);
void untrack_child(pid_t pid);

}  // namespace hil
