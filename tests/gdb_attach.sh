#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# hil run --gdb: gdb-multiarch attaches on loopback, stops in the control law of the
# real image, and the run then ends with its verdict. While stopped, gdb reads an
# unmodelled register (USB_ISTR), an address that decodes to nothing (a bus error) and
# USART1_RDR: a debugger's accesses are neither unmodelled accesses nor guest errors
# (the case requires guest_errors 0) and are counted apart in status.json.
#   tests/gdb_attach.sh HIL CASE ELF OUT PORT
set -euo pipefail
hil=$1 case=$2 elf=$3 out=$4 port=$5
"$hil" run "$case" --gdb "$port" --out "$out" --quiet > "$out.log" 2>&1 &
run=$!
# Listening sockets on the port, from /proc (state 0A = LISTEN); no extra tools needed.
listening() { awk -v p="$(printf ':%04X' "$port")" '$2 ~ p"$" && $4 == "0A"' /proc/net/tcp /proc/net/tcp6 2>/dev/null; }
# gdb retries the connection (tcp auto-retry) until the stub listens, for at most 20 s.
gdb_out=$(timeout 60 gdb-multiarch -nx -batch -ex "set tcp connect-timeout 20" -ex "file $elf" -ex "target remote 127.0.0.1:$port" \
  -ex "break control::Controller::step" -ex "continue" -ex "bt 2" \
  -ex "x/1xw 0x40005C44" -ex "x/1xw 0x40000800" -ex "x/1xw 0x40013824" -ex "delete" -ex "continue" 2>&1) || true
wait "$run" || { echo "hil run failed:"; cat "$out.log"; echo "$gdb_out"; exit 1; }
if ! grep -q "Breakpoint 1, control::Controller::step" <<<"$gdb_out" || ! grep -q "run_period" <<<"$gdb_out"; then
  echo "gdb did not stop in the control law:"; echo "$gdb_out"; exit 1
fi
if [ -n "$(listening)" ]; then echo "port $port still open after the run"; exit 1; fi
status=$(cat "$out/status.json")
if ! grep -q '"unmodelled_accesses": 0,' <<<"$status" || ! grep -q '"guest_errors": 0,' <<<"$status" ||
   ! grep -qE '"debugger_accesses": [1-9]' <<<"$status"; then
  echo "the debugger's reads were counted as the firmware's, or not seen (status.json):"; echo "$status"; echo "$gdb_out"; exit 1
fi
echo "ok: gdb stopped in control::Controller::step, called from run_period; the run passed"
