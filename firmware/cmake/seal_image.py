#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Seals the flight image: fills its trailer (link/image_trailer_layout.hpp, the linker section
# .image_trailer, the last 12 bytes of the image) with the image length and its CRC-32,
# in the ELF itself, so that flight.bin and flight.hex made from it carry it too.
# Usage: seal_image.py OBJCOPY ELF
import os
import struct
import subprocess
import sys
import tempfile
import zlib

TRAILER = ".image_trailer"
TRAILER_BYTES = 12


def flat(objcopy, elf, out, fill):
    subprocess.run([objcopy, "-O", "binary", "--gap-fill", fill, elf, out], check=True)
    with open(out, "rb") as f:
        return f.read()


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: seal_image.py OBJCOPY ELF")
    objcopy, elf = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        placeholder_path = os.path.join(tmp, "placeholder.bin")
        subprocess.run([objcopy, "--dump-section", f"{TRAILER}={placeholder_path}", elf], check=True)
        with open(placeholder_path, "rb") as f:
            placeholder = f.read()
        image = flat(objcopy, elf, os.path.join(tmp, "ff.bin"), "0xFF")
        # The firmware reads erased flash (0xFF) in any gap, a loader may write zeros:
        # the CRC must not depend on which, so the image may have no gap at all.
        if flat(objcopy, elf, os.path.join(tmp, "00.bin"), "0x00") != image:
            sys.exit(f"seal_image.py: {elf}: the image has a gap between sections; its CRC would depend on the fill")
        if len(placeholder) != TRAILER_BYTES or not image.endswith(placeholder):
            sys.exit(f"seal_image.py: {elf}: section {TRAILER} ({len(placeholder)} bytes) is not the last "
                     f"{TRAILER_BYTES} bytes of the image (see stm32f072rb.ld)")
        length = len(image) - TRAILER_BYTES
        magic = placeholder[:4]
        sealed = magic + struct.pack("<II", length, zlib.crc32(image[:length]) & 0xFFFFFFFF)
        sealed_path = os.path.join(tmp, "sealed.bin")
        with open(sealed_path, "wb") as f:
            f.write(sealed)
        subprocess.run([objcopy, "--update-section", f"{TRAILER}={sealed_path}", elf], check=True)
        print(f"seal_image.py: {os.path.basename(elf)}: {length} bytes, CRC-32 0x{struct.unpack('<I', sealed[8:])[0]:08X}")


if __name__ == "__main__":
    main()
