#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Build qemu-system-arm 7.2 from Debian's source package with the hilbench overlay
# (the stm32f072-rig machine, the hil-bridge device, the icount fixes), cached
# outside the clone, keyed by the overlay and the QEMU source version.
#
# usage: emulator/build-qemu.sh [--print-path]
#   HILBENCH_CACHE  cache folder (default: $HOME/.cache/hilbench)
# Prints the path of the built qemu-system-arm on its last line.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
cache=${HILBENCH_CACHE:-$HOME/.cache/hilbench}
mkdir -p "$cache/src"

log() { echo "build-qemu: $*" >&2; }

# One build at a time per cache: a second one (another build tree, a parallel ninja) waits,
# then finds the first one's result. Bounded: an hour is ten times a build on 2 cores.
exec 9>"$cache/build.lock"
if ! flock -n 9; then
  log "waiting for another QEMU build in $cache to finish (lock $cache/build.lock)"
  flock -w 3600 9 || { log "gave up after an hour: $cache/build.lock is still held"; exit 1; }
fi

# 1. Debian's QEMU source package (needs a deb-src entry: see setup.sh).
dsc=$(ls "$cache"/src/qemu_7.2*.dsc 2>/dev/null | sort | tail -n 1 || true)
if [ -z "$dsc" ]; then
  log "fetching Debian's qemu 7.2 source package into $cache/src"
  (cd "$cache/src" && apt-get source --download-only -qq qemu >&2)
  dsc=$(ls "$cache"/src/qemu_7.2*.dsc | sort | tail -n 1)
fi
version=$(basename "$dsc" .dsc)
case "$version" in qemu_7.2*) ;; *) log "expected a QEMU 7.2 source package, found $version"; exit 1 ;; esac

# 2. The cache key: QEMU version + every overlay file + this script.
key=$( (echo "$version"; cd "$root" && find emulator/overlay emulator/patches peripherals/include/hil/bridge_abi.h emulator/build-qemu.sh -type f 2>/dev/null | LC_ALL=C sort | xargs sha256sum) | sha256sum | cut -c1-16)
out="$cache/qemu-$key"
if [ -x "$out/bin/qemu-system-arm" ]; then
  log "cached: $out (key $key, $version)"
  echo "$out/bin/qemu-system-arm"
  exit 0
fi

# 3. A fresh, patched source tree for this key.
work="$out/work"
rm -rf "$work" && mkdir -p "$work"
log "unpacking $version"
dpkg-source -x "$dsc" "$work/src" >/dev/null
src="$work/src"
cp -r "$here/overlay/." "$src/"
cp "$root/peripherals/include/hil/bridge_abi.h" "$src/include/hw/misc/hil_bridge_abi.h"
for p in "$here"/patches/*.patch; do
  [ -e "$p" ] || continue
  log "applying $(basename "$p")"
  patch -d "$src" -p1 --quiet < "$p"
done
cat >> "$src/hw/arm/Kconfig" <<'EOF'

config STM32F072_RIG
    bool
    select ARM_V7M
    select HIL_BRIDGE
EOF
cat >> "$src/hw/misc/Kconfig" <<'EOF'

config HIL_BRIDGE
    bool
EOF
echo "arm_ss.add(when: 'CONFIG_STM32F072_RIG', if_true: files('stm32f072_rig.c'))" >> "$src/hw/arm/meson.build"
echo "specific_ss.add(when: 'CONFIG_HIL_BRIDGE', if_true: files('hil_bridge.c', 'hil_fastfwd.c'))" >> "$src/hw/misc/meson.build"
printf 'CONFIG_STM32F072_RIG=y\n' > "$src/configs/devices/arm-softmmu/hilbench.mak"
# The dfsg tarball lacks the edk2 blobs that pc-bios/meson.build would unpack.
sed -i 's/unpack_edk2_blobs = bzip2.found()/unpack_edk2_blobs = false/' "$src/meson.build"

# 4. Configure and build only qemu-system-arm with our board. For speed (bench/, issue 7):
#    - no PIE (-no-pie too: Debian's gcc links PIE by default): no start-up relocations;
#    - QOM cast debugging on: only then are class casts cached, and QEMU casts its CPU
#      class on every entry to the execution loop (without the cache, a hash lookup and
#      string compares each time); the checks also catch a bad cast at once;
#    - link-time optimisation across QEMU's objects.
#    TCG plugins on (--enable-plugins): `hil run --coverage` loads emulator/plugins/hil_coverage.c,
#    built against this tree's include/qemu/qemu-plugin.h (copied to $out/include). Without a
#    -plugin option QEMU translates as before: the plugin hooks are generated only for a loaded plugin.
log "configuring (log: $work/configure.log)"
mkdir -p "$work/build"
(cd "$work/build" && "$src/configure" --target-list=arm-softmmu \
   --without-default-features --without-default-devices --with-devices-arm=hilbench \
   --meson=/usr/bin/meson --disable-docs --disable-werror --enable-tcg \
   --disable-pie --extra-ldflags=-no-pie --enable-qom-cast-debug --enable-lto --enable-plugins \
   >"$work/configure.log" 2>&1) || { tail -n 30 "$work/configure.log" >&2; exit 1; }
log "building qemu-system-arm (about 6 minutes on 2 cores; log: $work/build.log)"
ninja -C "$work/build" -j"$(nproc)" qemu-system-arm >"$work/build.log" 2>&1 || { tail -n 40 "$work/build.log" >&2; exit 1; }
mkdir -p "$out/bin"
cp "$work/build/qemu-system-arm" "$out/bin/qemu-system-arm"
mkdir -p "$out/include"
cp "$src/include/qemu/qemu-plugin.h" "$out/include/qemu-plugin.h"
echo "$version" > "$out/VERSION"
rm -rf "$work"
log "built $out/bin/qemu-system-arm"
echo "$out/bin/qemu-system-arm"
