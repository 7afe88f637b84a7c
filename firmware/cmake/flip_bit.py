#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Writes a copy of a raw image with one bit flipped: a test image for the boot-time
# image check (its trailer no longer matches). Usage: flip_bit.py IN OUT OFFSET BIT
import sys

if len(sys.argv) != 5:
    sys.exit("usage: flip_bit.py IN OUT OFFSET BIT")
data = bytearray(open(sys.argv[1], "rb").read())
offset, bit = int(sys.argv[3], 0), int(sys.argv[4], 0)
if not 0 <= offset < len(data) or not 0 <= bit < 8:
    sys.exit(f"flip_bit.py: offset {offset} bit {bit} outside the {len(data)}-byte image {sys.argv[1]}")
data[offset] ^= 1 << bit
open(sys.argv[2], "wb").write(data)
