#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Did a refactor leave every bundle byte-identical? (issue 16 item 8)

  compare_bundles.py record BUILD OUT [--only REGEX] [--timeout S]
      runs every ctest test of BUILD whose command is a `hil run` (directly or through a
      cmake -P script's -DCOMMAND=), each with --out OUT/<test>, and keeps its exit code,
      stdout and stderr beside the bundle; OUT/manifest.json names the roots it ran from.
  compare_bundles.py compare A B [--ignore-test REGEX]
      compares two recordings file by file: exit 0 when all are identical, 1 with a line
      per difference, 2 when a recording is missing or not one.
  compare_bundles.py check BASELINE BUILD OUT [--ignore-test REGEX]
      record BUILD into OUT, then compare BASELINE with OUT (the ctest test of a refactor).
  compare_bundles.py switch BUILD OUT --hil-arg=ARG [--hil-arg=ARG ...] [--only REGEX]
      records BUILD twice, as it is (OUT/default) and with ARGs added to every `hil run`
      (OUT/switched), and compares the two: a switch that must not change a bundle, such as
      --fast-forward=off (issue 18 item 3).
  compare_bundles.py selftest BUILD OUT
      that the comparison can fail: one case recorded twice is identical, and a byte
      changed or a file removed in one recording is a difference naming the file.

What legitimately differs between the two recordings is taken out before comparing, and
nothing else: the source, build and output folders (absolute paths in run.json and the
logs) become <SRC>, <BUILD> and <OUT>, and run.json's parent_pid (the pid of the hil run
that spawned QEMU) is dropped, and so is the wall time on hil run's closing line; between two
build folders, also the image digest hil run prints (an ELF holds its build folder). A run that is cut at the timeout counts as a difference.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys

HARNESS_ERROR = 2
# Text that differs from run to run for reasons no model or harness change causes.
VOLATILE = [
    (re.compile(rb'"parent_pid": *[0-9]+,?'), b''),
    (re.compile(rb' in [0-9.]+ s wall \([0-9.]+x real time\)'), b' in <WALL>'),  # hil run's closing line
]
# An ELF holds the folders it was built in (DWARF), so the same sources built in another folder
# hash differently: with two build folders, the image digest hil run prints is left out.
IMAGE_DIGEST = (re.compile(rb'(: image \S+ \(\w+, [0-9]+ bytes, )sha256 [0-9a-f]+\.\.\.\)'), rb'\1sha256 <IMAGE>)')
TEXT_SUFFIXES = ('.json', '.yaml', '.yml', '.tsv', '.csv', '.txt', '.xml', '.html', '.svg', '.log', '.vcd',
                 '.info', '.md', '_rc', '_stdout', '_stderr')


def fail(msg):
    print(f'compare_bundles: {msg}', file=sys.stderr)
    sys.exit(HARNESS_ERROR)


def hil_run_command(test):
    """The test's `hil run` argv, or None; from its command or a -DCOMMAND= list."""
    cmd = test.get('command') or []
    if not cmd:
        return None
    if os.path.basename(cmd[0]) == 'hil':
        argv = cmd
    else:
        lists = [a[len('-DCOMMAND='):].split(';') for a in cmd if a.startswith('-DCOMMAND=')]
        if len(lists) != 1:
            return None
        argv = lists[0]
    if len(argv) < 2 or os.path.basename(argv[0]) != 'hil' or argv[1] != 'run':
        return None
    return argv


def with_out(argv, out):
    """argv with its --out folder replaced by `out` (added when it has none)."""
    res, i = [], 0
    while i < len(argv):
        if argv[i] == '--out' and i + 1 < len(argv):
            i += 2
            continue
        res.append(argv[i])
        i += 1
    return res + ['--out', out]


def record(args):
    build = os.path.abspath(args.build)
    out = os.path.abspath(args.out)
    listing = subprocess.run(['ctest', '--test-dir', build, '--show-only=json-v1'], capture_output=True)
    if listing.returncode != 0:
        fail(f'ctest could not list the tests of {build}: {listing.stderr.decode(errors="replace")}')
    tests = json.loads(listing.stdout)['tests']
    cache = os.path.join(build, 'CMakeCache.txt')
    source = None
    with open(cache, encoding='utf-8') as f:
        for line in f:
            if line.startswith('CMAKE_HOME_DIRECTORY:INTERNAL='):
                source = line.split('=', 1)[1].strip()
    if not source:
        fail(f'{cache}: no CMAKE_HOME_DIRECTORY: not a CMake build folder')
    only = re.compile(args.only) if args.only else None
    if os.path.exists(out):
        shutil.rmtree(out)
    os.makedirs(out)
    ran = []
    for t in tests:
        name = t['name']
        argv = hil_run_command(t)
        if argv is None or (only and not only.search(name)):
            continue
        if not re.fullmatch(r'[A-Za-z0-9_.\-]+', name):
            fail(f'test name {name!r} is not a plain folder name')
        folder = os.path.join(out, name)
        cwd = next((p['value'] for p in t.get('properties', []) if p['name'] == 'WORKING_DIRECTORY'), build)
        try:
            r = subprocess.run(with_out(argv, os.path.join(folder, 'bundle')) + list(args.hil_arg or []), cwd=cwd,
                               capture_output=True,
                               timeout=args.timeout)
            rc, so, se = str(r.returncode), r.stdout, r.stderr
        except subprocess.TimeoutExpired as e:
            rc, so, se = f'timeout after {args.timeout} s', e.stdout or b'', e.stderr or b''
        os.makedirs(folder, exist_ok=True)
        for suffix, data in (('_rc', rc.encode() + b'\n'), ('_stdout', so), ('_stderr', se)):
            with open(os.path.join(folder, suffix), 'wb') as f:
                f.write(data)
        ran.append(name)
        print(f'{name}: exit {rc}', flush=True)
    if not ran:
        fail(f'no `hil run` test in {build}' + (f' matches {args.only!r}' if only else ''))
    with open(os.path.join(out, 'manifest.json'), 'w', encoding='utf-8') as f:
        json.dump({'source': source, 'build': build, 'out': out, 'tests': ran}, f, indent=1)
        f.write('\n')
    print(f'recorded {len(ran)} runs in {out}')


def normalised(path, roots, volatile):
    with open(path, 'rb') as f:
        data = f.read()
    if path.endswith(TEXT_SUFFIXES) or os.path.basename(path) in ('_rc', '_stdout', '_stderr'):
        for root, token in roots:  # the longest first, so a folder inside another is replaced whole
            data = data.replace(root.encode(), token)
        for pattern, repl in volatile:
            data = pattern.sub(repl, data)
    return data


def files_below(folder):
    res = set()
    for dirpath, _, names in os.walk(folder):
        for n in names:
            res.add(os.path.relpath(os.path.join(dirpath, n), folder))
    return res


def load_manifest(folder):
    path = os.path.join(folder, 'manifest.json')
    try:
        with open(path, encoding='utf-8') as f:
            m = json.load(f)
        roots = [(m['out'], b'<OUT>'), (m['build'], b'<BUILD>'), (m['source'], b'<SRC>')]
        return m, sorted(roots, key=lambda r: -len(r[0]))
    except (OSError, ValueError, KeyError) as e:
        fail(f'{path}: not a recording of compare_bundles.py record ({e})')


def compare(args):
    ma, roots_a = load_manifest(args.a)
    mb, roots_b = load_manifest(args.b)
    ignore = re.compile(args.ignore_test) if args.ignore_test else None
    volatile = VOLATILE + ([IMAGE_DIGEST] if ma['build'] != mb['build'] else [])
    diffs, same_files, compared_tests = [], 0, 0
    ta, tb = set(ma['tests']), set(mb['tests'])
    for name in sorted(ta ^ tb):
        if not (ignore and ignore.search(name)):
            diffs.append(f'{name}: recorded only in {args.a if name in ta else args.b}')
    for name in sorted(ta & tb):
        if ignore and ignore.search(name):
            continue
        compared_tests += 1
        fa, fb = os.path.join(args.a, name), os.path.join(args.b, name)
        la, lb = files_below(fa), files_below(fb)
        for rel in sorted(la ^ lb):
            diffs.append(f'{name}/{rel}: only in {args.a if rel in la else args.b}')
        for rel in sorted(la & lb):
            if normalised(os.path.join(fa, rel), roots_a, volatile) != normalised(os.path.join(fb, rel), roots_b, volatile):
                diffs.append(f'{name}/{rel}: differs (compare {os.path.join(fa, rel)} {os.path.join(fb, rel)})')
            else:
                same_files += 1
    for d in diffs:
        print(d)
    print(f'{compared_tests} runs, {same_files} files identical, {len(diffs)} differences')
    return 1 if diffs else 0


def selftest(args):
    only = r'^emulator\.gpio_inputs$'
    a, b = os.path.join(args.out, 'a'), os.path.join(args.out, 'b')
    for folder in (a, b):
        record(argparse.Namespace(build=args.build, out=folder, only=only, timeout=300, hil_arg=[]))
    ok = True
    if compare(argparse.Namespace(a=a, b=b, ignore_test=None)) != 0:
        print('selftest: two recordings of the same case differ', file=sys.stderr)
        ok = False
    trace = os.path.join(b, 'emulator.gpio_inputs', 'bundle', 'trace.csv')
    with open(trace, 'r+b') as f:
        data = bytearray(f.read())
        data[len(data) // 2] ^= 0x01
        f.seek(0)
        f.write(data)
    if compare(argparse.Namespace(a=a, b=b, ignore_test=None)) != 1:
        print('selftest: a byte changed in trace.csv went unnoticed', file=sys.stderr)
        ok = False
    os.remove(trace)
    if compare(argparse.Namespace(a=a, b=b, ignore_test=None)) != 1:
        print('selftest: a missing trace.csv went unnoticed', file=sys.stderr)
        ok = False
    print('selftest: ' + ('ok' if ok else 'FAILED'))
    return 0 if ok else 1


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    sub = p.add_subparsers(dest='what', required=True)
    r = sub.add_parser('record')
    r.add_argument('build')
    r.add_argument('out')
    r.add_argument('--only', help='only the tests whose name matches this regex')
    r.add_argument('--timeout', type=float, default=600, help='seconds a run may take (default 600)')
    r.add_argument('--hil-arg', action='append', help='an argument added to every hil run (repeatable)')
    w = sub.add_parser('switch')
    w.add_argument('build')
    w.add_argument('out')
    w.add_argument('--hil-arg', action='append', required=True, help='an argument added to every hil run of the second recording')
    w.add_argument('--only', help='only the tests whose name matches this regex')
    c = sub.add_parser('compare')
    c.add_argument('a')
    c.add_argument('b')
    c.add_argument('--ignore-test', help='leave out the tests whose name matches this regex')
    k = sub.add_parser('check')
    k.add_argument('baseline')
    k.add_argument('build')
    k.add_argument('out')
    k.add_argument('--ignore-test', help='leave out the tests whose name matches this regex')
    t = sub.add_parser('selftest')
    t.add_argument('build')
    t.add_argument('out')
    args = p.parse_args()
    if args.what == 'record':
        record(args)
        return 0
    if args.what == 'check':
        record(argparse.Namespace(build=args.build, out=args.out, only=None, timeout=600, hil_arg=[]))
        return compare(argparse.Namespace(a=args.baseline, b=args.out, ignore_test=args.ignore_test))
    if args.what == 'switch':
        for arg in args.hil_arg:  # options only, each a plain token: nothing reaches a shell
            if not re.fullmatch(r'--[a-z][a-z0-9-]*(=[A-Za-z0-9_.:/-]+)?', arg):
                fail(f'--hil-arg {arg!r}: not an option of the form --name or --name=value')
        a, b = os.path.join(args.out, 'default'), os.path.join(args.out, 'switched')
        record(argparse.Namespace(build=args.build, out=a, only=args.only, timeout=600, hil_arg=[]))
        record(argparse.Namespace(build=args.build, out=b, only=args.only, timeout=600, hil_arg=args.hil_arg))
        return compare(argparse.Namespace(a=a, b=b, ignore_test=None))
    if args.what == 'selftest':
        return selftest(args)
    return compare(args)


if __name__ == '__main__':
    sys.exit(main())
