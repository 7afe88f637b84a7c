#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The fast-forward runs polling loops forward (issue 18): for each CASE IMAGE MIN_SHARE, the
case run with QEMU's own count of what it skipped (HIL_FFWD_STATS) passes and skips at least
MIN_SHARE of the guest's instructions. Without the fast-forward the share is 0 and this fails.

  ffwd_share.py HIL OUT CASE IMAGE MIN_SHARE [CASE IMAGE MIN_SHARE ...]
"""
import os
import re
import subprocess
import sys


def main():
    if len(sys.argv) < 6 or (len(sys.argv) - 3) % 3:
        print(__doc__, file=sys.stderr)
        return 2
    hil, out, rest = sys.argv[1], sys.argv[2], sys.argv[3:]
    os.makedirs(out, exist_ok=True)
    ok = True
    for i in range(0, len(rest), 3):
        case, image, min_share = rest[i], rest[i + 1], float(rest[i + 2])
        name = os.path.splitext(os.path.basename(case))[0]
        stats = os.path.join(out, name + '.ffwd')
        if os.path.exists(stats):
            os.remove(stats)
        env = dict(os.environ, HIL_FFWD_STATS=stats)
        r = subprocess.run([hil, 'run', case, '--image', image, '--out', os.path.join(out, name), '--quiet'],
                           env=env, capture_output=True, text=True, timeout=240)
        if r.returncode != 0:
            print(f'{name}: hil run exit {r.returncode}: {r.stdout}{r.stderr}')
            ok = False
            continue
        try:
            with open(stats, encoding='utf-8') as f:
                line = f.read()
        except OSError as e:
            print(f'{name}: QEMU wrote no fast-forward statistics ({e})')
            ok = False
            continue
        m = re.search(r'skipped_instructions=(\d+) instructions=(\d+)', line)
        if not m or int(m.group(2)) == 0:
            print(f'{name}: unreadable statistics {line!r}')
            ok = False
            continue
        share = int(m.group(1)) / int(m.group(2))
        verdict = 'ok' if share >= min_share else 'FAIL'
        print(f'{name}: {share:.3f} of {m.group(2)} guest instructions run forward (at least {min_share}): {verdict}')
        ok &= share >= min_share
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
