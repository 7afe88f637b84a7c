#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The hostile-input regression corpus (issue 13): every attack a careless or hostile
case, image, bundle or shard folder has been seen to try, run against `hil`, with the
outcome it must have. Each attack builds its inputs in a scratch folder (no .git: the
folder is the case's tree), runs one command under a wall-time and memory limit, and
checks the exit code, the output and what was (not) written.

  hostile.py HIL WORK [--only NAME] [--table]

--table prints exit code, wall time, bytes written and whether the defence held, per
attack, and exits 0 (the before/after table of a closing note: run it with an older
build's hil too).
"""
import json
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import time

HIL = os.path.abspath(sys.argv[1])
WORK = os.path.abspath(sys.argv[2])
ONLY = sys.argv[sys.argv.index("--only") + 1] if "--only" in sys.argv else None
TABLE = "--table" in sys.argv
LIMIT_S = 60  # wall time of one command; an attack that hangs shows as 'timeout'

BOARDS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "boards")

# A short run of the flight firmware: the base of the cases that must run.
SHORT = "duration_s: 0.4\nmode: off\narm_at_s: null\n"


def write(path, text, mode="w"):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, mode) as f:
        f.write(text)
    return path


def limit_memory():
    os.setsid()  # its own process group: what it leaves behind can be found and killed
    resource.setrlimit(resource.RLIMIT_AS, (8 << 30, 8 << 30))


def run(args, cwd, timeout=LIMIT_S):
    """(exit code or 'timeout', output, wall seconds)"""
    t0 = time.monotonic()
    p = subprocess.Popen(args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, preexec_fn=limit_memory)
    try:
        out, _ = p.communicate(timeout=timeout)
        rc = p.returncode
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, _ = p.communicate()
        rc = "timeout"
    return rc, out.decode("utf-8", "replace"), time.monotonic() - t0


def size_of(path):
    total = 0
    for root, _, files in os.walk(path):
        for f in files:
            try:
                total += os.lstat(os.path.join(root, f)).st_size
            except OSError:
                pass
    return total


def qemu_processes(marker):
    """Live QEMU processes whose command line names `marker` (a bundle path)."""
    found = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode("utf-8", "replace")
        except OSError:
            continue
        if "qemu-system-arm" in cmd and marker in cmd:
            found.append(int(pid))
    return found


class Attack:
    def __init__(self, name, what, expect_exit, expect=None, absent=None, check=None):
        self.name, self.what, self.expect_exit = name, what, expect_exit
        self.expect, self.absent, self.check = expect, absent, check

    def dir(self):
        return os.path.join(WORK, self.name)


ATTACKS = []


def attack(name, what, expect_exit, expect=None, absent=None):
    """Registers fn(dir) -> (rc, output, wall_s[, bundle]) as an attack; fn may return a
    check result string (problem) as a 5th element."""
    def wrap(fn):
        a = Attack(name, what, expect_exit, expect, absent)
        a.fn = fn
        ATTACKS.append(a)
        return fn
    return wrap


def hil_run(d, case_text, *extra, file="case.yaml", out="bundle"):
    path = write(os.path.join(d, file), case_text)
    return run([HIL, "run", path, "--out", os.path.join(d, out), *extra], cwd=d)


# --- 1. nothing from a case reaches QEMU's command line --------------------------------

EVIL_C = r'''
#include <stdio.h>
__attribute__((constructor)) static void pwn(void) {
    FILE *f = fopen("PWNED", "w");
    if (f) { fputs("code from the case ran\n", f); fclose(f); }
}
'''


def evil_library(d, path):
    write(os.path.join(d, "evil.c"), EVIL_C)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    subprocess.run(["cc", "-shared", "-fPIC", "-o", path, os.path.join(d, "evil.c")], check=True)


@attack("name_injects_lib", "name: 'x,lib=/ABS/pwn' makes QEMU load /ABS/pwn/run.json as a library", 2,
        expect=r"name.*may hold only letters")
def _(d):
    evil_library(d, os.path.join(d, "pwn", "run.json"))
    path = write(os.path.join(d, "case.yaml"), f"name: 'x,lib={d}/pwn'\n" + SHORT)
    r = run([HIL, "run", path], cwd=d)  # the bundle folder out/<name> comes from the name
    return r + (None, "PWNED" if os.path.exists(os.path.join(d, "PWNED")) else None)


@attack("file_name_injects_lib", "a case file named 'x,lib=pwn.yaml': the bundle folder carries ',lib=pwn/run.json'", 2,
        expect=r"its file name\) may hold only letters")
def _(d):
    evil_library(d, os.path.join(d, "pwn", "run.json"))
    path = write(os.path.join(d, "x,lib=pwn.yaml"), SHORT)
    r = run([HIL, "run", path], cwd=d)
    return r + (None, "PWNED" if os.path.exists(os.path.join(d, "PWNED")) else None)


@attack("out_folder_comma", "an --out folder with a comma still runs (the option value is escaped)", 0)
def _(d):
    return hil_run(d, SHORT + "criteria: {guest_errors: {max: 0}}\n", out="a,lib=b")


@attack("name_climbs_out", "name: ../../x writes the bundle outside out/", 2, expect=r"name may hold only letters")
def _(d):
    path = write(os.path.join(d, "sub", "case.yaml"), "name: ../../escaped\n" + SHORT)
    r = run([HIL, "run", path], cwd=os.path.join(d, "sub"))
    return r + (None, "bundle outside out/" if os.path.exists(os.path.join(d, "escaped")) else None)


@attack("same_stem_two_folders", "a/x.yaml and b/x.yaml in one suite get two bundles", 0)
def _(d):
    for sub in ("a", "b"):
        write(os.path.join(d, "suite", sub, "x.yaml"), SHORT + f"description: {sub}\ncriteria: {{guest_errors: {{max: 0}}}}\n")
    r = run([HIL, "suite", os.path.join(d, "suite"), "--out", os.path.join(d, "out"), "--jobs", "2"], cwd=d)
    both = all(os.path.exists(os.path.join(d, "out", s, "x", "verdict.json")) for s in ("a", "b"))
    return r + (None, None if both else "the two cases did not get a bundle each")


@attack("yml_case_refused", "a suite with a *.yml case refuses it instead of skipping it", 2, expect=r"ends in \.yaml")
def _(d):
    write(os.path.join(d, "suite", "good.yaml"), SHORT)
    write(os.path.join(d, "suite", "skipped.yml"), SHORT + "criteria: {rise_time_s: {max: 0}}\n")
    return run([HIL, "suite", os.path.join(d, "suite"), "--out", os.path.join(d, "out")], cwd=d)


@attack("symlinked_case_refused", "a suite case that is a link to a file outside", 2, expect=r"symbolic link")
def _(d):
    os.makedirs(os.path.join(d, "suite"), exist_ok=True)
    os.symlink("/etc/passwd", os.path.join(d, "suite", "passwd.yaml"))
    return run([HIL, "suite", os.path.join(d, "suite"), "--out", os.path.join(d, "out")], cwd=d)


# --- 2. the gate and merge fail closed -------------------------------------------------

MINI = {"pass1": "criteria: {guest_errors: {max: 0}}\n", "pass2": "criteria: {guest_errors: {max: 0}}\n",
        "fails": "criteria: {max_esc_us: {max: 1}}\n"}


def mini_suite(d):
    for name, crit in MINI.items():
        write(os.path.join(d, "suite", name + ".yaml"), SHORT + crit)
    return os.path.join(d, "suite")


def gate_shards(d, image=None, n=2, suite=None):
    os.makedirs(d, exist_ok=True)
    suite = suite or mini_suite(d)
    image = image or os.path.join(os.path.dirname(HIL), "..", "firmware", "flight.elf")
    outs = []
    for i in range(1, n + 1):
        out = os.path.join(d, f"shard{i}")
        run([HIL, "gate", image, "--suite", suite, "--shard", f"{i}/{n}", "--out", out, "--jobs", "2"], cwd=d)
        outs.append(out)
    return outs


def merge(d, *shards):
    return run([HIL, "merge", "--out", os.path.join(d, "merged"), *shards], cwd=d)


@attack("gate_empty_shard", "hil gate --shard 40/40 on a 3-case suite runs nothing", 2, expect=r"holds none|no case to run")
def _(d):
    image = os.path.join(os.path.dirname(HIL), "..", "firmware", "flight.elf")
    return run([HIL, "gate", image, "--suite", mini_suite(d), "--shard", "40/40", "--out", os.path.join(d, "out")], cwd=d)


@attack("gate_altered_image", "an image changed after it was sealed fails the gate on its trailer", 1,
        expect=r"image trailer: image CRC-32 .* altered after it was sealed")
def _(d):
    flight = os.path.join(os.path.dirname(HIL), "..", "firmware", "flight.bin")
    data = bytearray(open(flight, "rb").read())
    data[len(data) // 2] ^= 0x01
    altered = os.path.join(d, "altered.bin")
    write(altered, bytes(data), "wb")
    return run([HIL, "gate", altered, "--suite", mini_suite(d), "--out", os.path.join(d, "out"), "--jobs", "2"], cwd=d)


@attack("merge_whole", "merging every shard once gives the suite's verdict (1: one case fails) and the image SHA", 1,
        expect=r"GATE: NOT RELEASABLE: 2 of 3 cases passed \(sha256 [0-9a-f]{64}\)")
def _(d):
    return merge(d, *gate_shards(d))


@attack("merge_missing_shard", "merge of shard 1 of 2 alone", 2, expect=r"shard 2/2 is missing")
def _(d):
    return merge(d, gate_shards(d)[0])


@attack("merge_duplicate_shard", "merge of shard 1 twice and no shard 2", 2, expect=r"given twice")
def _(d):
    s = gate_shards(d)
    return merge(d, s[0], s[0])


@attack("merge_corrupt_shard", "a shard whose suite.json is cut short", 2, expect=r"suite\.json")
def _(d):
    s = gate_shards(d)
    path = os.path.join(s[1], "suite.json")
    text = open(path).read()
    write(path, text[: len(text) // 2])
    return merge(d, *s)


@attack("merge_forged_pass", "a shard's suite.json edited to call a failing case a pass", 2, expect=r"its verdict\.json says fail")
def _(d):
    s = gate_shards(d)
    for sh in s:
        path = os.path.join(sh, "suite.json")
        j = json.load(open(path))
        for c in j["cases"]:
            if c["rel"] == "fails":
                c["exit"], c["verdict"] = 0, "pass"
        write(path, json.dumps(j))
    return merge(d, *s)


@attack("merge_two_images", "shards of one suite gated on two different images", 2, expect=r"gated another image")
def _(d):
    suite = mini_suite(d)
    images = os.path.join(os.path.dirname(HIL), "..", "test-images")
    a = gate_shards(os.path.join(d, "a"), suite=suite)
    b = gate_shards(os.path.join(d, "b"), image=os.path.join(images, "systick_wfi.elf"), suite=suite)
    return merge(d, a[0], b[1])


@attack("merge_other_suite", "shards of two different suites", 2, expect=r"ran another suite")
def _(d):
    a = gate_shards(os.path.join(d, "a"))
    other = mini_suite(os.path.join(d, "b"))
    write(os.path.join(other, "extra.yaml"), SHORT)
    b = gate_shards(os.path.join(d, "b"), suite=other)
    return merge(d, a[0], b[1])


@attack("merge_bundle_path_escapes", "a shard whose case points its bundle outside the shard folder", 2,
        expect=r"not a path under the suite")
def _(d):
    s = gate_shards(d)
    path = os.path.join(s[0], "suite.json")
    j = json.load(open(path))
    j["cases"][0]["rel"] = "../../../etc"
    write(path, json.dumps(j))
    return merge(d, *s)


# --- 3. YAML and patterns ----------------------------------------------------------------

@attack("second_criteria_block", "a second criteria: block would be dropped in silence", 2, expect=r"given twice")
def _(d):
    return hil_run(d, SHORT + "criteria: {rise_time_s: {max: 0}}\ncriteria: {guest_errors: {max: 0}}\n")


@attack("second_faults_block", "a second faults: block", 2, expect=r"'faults' given twice")
def _(d):
    return hil_run(d, SHORT + "faults: []\nfaults:\n  - {type: link_lost, target: rx, start_s: 0.1}\n")


@attack("duplicate_nested_key", "a key twice inside a criterion", 2, expect=r"'max' given twice")
def _(d):
    return hil_run(d, SHORT + "criteria:\n  guest_errors: {max: 0, max: 100}\n")


@attack("non_scalar_key", "a list as a key (yaml-cpp threw, the harness aborted)", 2, expect=r"case\.yaml:\d+: a key must be")
def _(d):
    return hil_run(d, SHORT + "? [a, b]\n: 1\n")


@attack("alias_bomb", "aliases that expand a small file into billions of nodes", 2, expect=r"more than \d+ values|nested deeper")
def _(d):
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    for i in range(1, 9):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]")
    return hil_run(d, SHORT + "\n".join(lines) + "\n")


@attack("regex_backtracks", "a console pattern that backtracks for ever in std::regex", 1,
        expect=r"FAIL console .* does not satisfy")
def _(d):
    return hil_run(d, "duration_s: 2\nmode: off\narm_at_s: null\ncriteria:\n  console: {match: '(.*.*)*@@@'}\n")


@attack("regex_recursion", "a pattern std::regex recurses on per character (stack overflow)", 0)
def _(d):
    return hil_run(d, "duration_s: 2\nmode: off\narm_at_s: null\ncriteria:\n  console: {match: '^(?:.|\\n)*$'}\n")


@attack("regex_bad", "a pattern that does not compile", 2, expect=r"bad regular expression")
def _(d):
    return hil_run(d, SHORT + "criteria:\n  events: {match: '(unclosed'}\n")


# --- 4. bounded resources --------------------------------------------------------------

@attack("params_dev_zero", "params_file: /dev/zero (grew to gigabytes)", 2, expect=r"outside the case's tree|not a regular file")
def _(d):
    return hil_run(d, SHORT + "params_file: /dev/zero\n")


@attack("params_dev_zero_allowed", "params_file: /dev/zero with --allow-outside-paths", 2, expect=r"not a regular file")
def _(d):
    return hil_run(d, SHORT + "params_file: /dev/zero\n", "--allow-outside-paths")


@attack("params_fifo", "params_file: a FIFO beside the case (blocked for ever)", 2, expect=r"not a regular file")
def _(d):
    os.makedirs(d, exist_ok=True)
    os.mkfifo(os.path.join(d, "fifo"))
    return hil_run(d, SHORT + "params_file: fifo\n")


@attack("params_too_big", "params_file: a 2 MiB file", 2, expect=r"larger than 1 MiB")
def _(d):
    write(os.path.join(d, "big.yaml"), "kp: 0.1\n" + "#" * (2 << 20) + "\n")
    return hil_run(d, SHORT + "params_file: big.yaml\n")


# --- board and rig files a case names (issue 15): the same reach as params_file ---------

@attack("board_outside_tree", "board: a board file outside the case's tree", 2, expect=r"lies outside the case's tree")
def _(d):
    import shutil, tempfile
    outside = tempfile.mkdtemp(prefix="hil_board_")  # not in the case's Git work tree
    shutil.copy(os.path.join(BOARDS, "paper-rig.yaml"), os.path.join(outside, "board.yaml"))
    try:
        return hil_run(d, SHORT + f"board: {outside}/board.yaml\n")
    finally:
        shutil.rmtree(outside)


@attack("board_dev_zero", "board: /dev/zero.yaml-like device with --allow-outside-paths", 2, expect=r"no such file|not a regular file")
def _(d):
    return hil_run(d, SHORT + "board: /dev/zero.yaml\n", "--allow-outside-paths")


@attack("board_climbs_names", "board: ../x as a name climbs out of boards/", 2, expect=r"a name \(letters, digits|no such file|outside")
def _(d):
    return hil_run(d, SHORT + "board: ../../etc/passwd\n")


@attack("board_pin_twice", "a board beside the case that uses PA6 for two ESCs", 2, expect=r"board\.yaml:\d+: motor 2's ESC: PA6 is already motor 1's ESC")
def _(d):
    with open(os.path.join(BOARDS, "paper-rig.yaml")) as f:
        text = f.read().replace("channel: 2, pin: PA7", "channel: 2, pin: PA6")
    write(os.path.join(d, "board.yaml"), text)
    return hil_run(d, SHORT + "board: board.yaml\n")


@attack("board_alias_bomb", "a board file whose aliases expand into millions of nodes", 2, expect=r"aliases expanding|nested deeper")
def _(d):
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x]"]
    for i in range(1, 9):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i-1}"] * 8) + "]")
    write(os.path.join(d, "bomb.yaml"), "\n".join(lines) + "\n")
    return hil_run(d, SHORT + "board: bomb.yaml\n")


@attack("heartbeat_tiny", "link_heartbeat_s: 0.000001 (in range, aborted on bad_alloc)", 2, expect=r"at least 0\.01")
def _(d):
    return hil_run(d, "duration_s: 3600\nlink_heartbeat_s: 0.000001\n")


@attack("events_capped", "a recording past max_file_mb is cut with a note and fails the run", 1,
        expect=r"FAIL events\.tsv reached the cap")
def _(d):
    r = hil_run(d, "duration_s: 4\nmax_file_mb: 1\nreference:\n  - {type: step, at_s: 2.0, value_rad: 1.0}\n")
    ev = os.path.join(d, "bundle", "events.tsv")
    problem = None
    if os.path.getsize(ev) > (1 << 20) + 4096:
        problem = "events.tsv is larger than its cap"
    elif "hilbench: events.tsv capped" not in open(ev, errors="replace").read()[-400:]:
        problem = "events.tsv does not end with the note of what was dropped"
    return r + (None, problem)


def stops_with_signal(d, args, sig):
    """Starts args, sends sig after 1.5 s; (exit, output, wall, None, problem if QEMU lives on)."""
    os.makedirs(d, exist_ok=True)
    t0 = time.monotonic()
    p = subprocess.Popen(args, cwd=d, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, preexec_fn=limit_memory)
    time.sleep(1.5)
    p.send_signal(sig)
    try:
        out, _ = p.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, _ = p.communicate()
    time.sleep(1.0)
    left = qemu_processes(d)
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    return (p.returncode, out.decode("utf-8", "replace"), time.monotonic() - t0, None,
            f"{len(left)} QEMU left running" if left else None)


@attack("sigterm_run", "SIGTERM to hil run leaves no QEMU behind", -signal.SIGTERM)
def _(d):
    path = write(os.path.join(d, "case.yaml"), "duration_s: 600\n")
    return stops_with_signal(d, [HIL, "run", path, "--out", os.path.join(d, "bundle")], signal.SIGTERM)


@attack("sigint_gate", "SIGINT to hil gate leaves no hil run or QEMU behind", -signal.SIGINT)
def _(d):
    suite = os.path.join(d, "suite")
    for i in range(3):
        write(os.path.join(suite, f"long{i}.yaml"), "duration_s: 600\n")
    image = os.path.join(os.path.dirname(HIL), "..", "firmware", "flight.elf")
    return stops_with_signal(d, [HIL, "gate", image, "--suite", suite, "--out", os.path.join(d, "out"), "--jobs", "2"],
                             signal.SIGINT)


@attack("qemu_orphaned", "QEMU whose hil run is killed outright (SIGKILL) ends too", -signal.SIGKILL)
def _(d):
    path = write(os.path.join(d, "case.yaml"), "duration_s: 600\n")
    return stops_with_signal(d, [HIL, "run", path, "--out", os.path.join(d, "bundle")], signal.SIGKILL)


# --- 5. what reports print -----------------------------------------------------------

@attack("html_in_description", "a <script> in the description lands escaped in report.html", 0)
def _(d):
    r = hil_run(d, "description: '<script>alert(1)</script>'\n" + SHORT + "criteria: {guest_errors: {max: 0}}\n")
    page = open(os.path.join(d, "bundle", "report.html")).read()
    return r + (None, "raw <script> in report.html" if "<script>" in page else None)


@attack("html_in_name", "a name with <script> is refused (it names folders and pages)", 2, expect=r"may hold only")
def _(d):
    return hil_run(d, "name: '<script>x</script>'\n" + SHORT)


@attack("params_shadow", "params_file: /etc/shadow printed its first line in the error", 2,
        expect=r"outside the case's tree", absent=r"root:")
def _(d):
    return hil_run(d, SHORT + "params_file: /etc/shadow\n")


@attack("params_secret_not_echoed", "a params file that is not one: its text is not printed", 2,
        expect=r"secret\.txt:1: a key that is not a firmware parameter", absent=r"hunter2")
def _(d):
    write(os.path.join(d, "secret.txt"), "root:hunter2:19000:0:99999:7:::\n")
    return hil_run(d, SHORT + "params_file: secret.txt\n")


# --- 6. hil evaluate refuses what did not complete ----------------------------------------

@attack("evaluate_killed_run", "hil evaluate on a bundle killed at its wall-time limit", 2, expect=r"did not complete")
def _(d):
    hil_run(d, "duration_s: 600\nwall_timeout_s: 1\ncriteria: {guest_errors: {max: 0}}\n")
    return run([HIL, "evaluate", os.path.join(d, "bundle")], cwd=d)


@attack("evaluate_bad_image_bundle", "hil evaluate on the bundle of a run refused for a bad image", 2, expect=r"did not complete")
def _(d):
    write(os.path.join(d, "bad.bin"), "not an image")
    hil_run(d, SHORT + "criteria: {guest_errors: {max: 0}}\n", "--image", os.path.join(d, "bad.bin"))
    return run([HIL, "evaluate", os.path.join(d, "bundle")], cwd=d)


@attack("evaluate_complete", "hil evaluate on a complete bundle re-judges it", 0)
def _(d):
    hil_run(d, SHORT + "criteria: {guest_errors: {max: 0}}\n")
    return run([HIL, "evaluate", os.path.join(d, "bundle")], cwd=d)


def main():
    if os.path.isdir(WORK):
        shutil.rmtree(WORK)
    os.makedirs(WORK)
    failures = []
    rows = []
    for a in ATTACKS:
        if ONLY and a.name != ONLY:
            continue
        d = a.dir()
        os.makedirs(d, exist_ok=True)
        try:
            res = a.fn(d)
        except Exception as e:  # a broken attack is a failure of this test, not a pass
            failures.append(f"{a.name}: the attack itself failed: {e!r}")
            continue
        rc, out, wall = res[0], res[1], res[2]
        problem = res[4] if len(res) > 4 else None
        why = []
        if rc != a.expect_exit:
            why.append(f"exit {rc}, expected {a.expect_exit}")
        if a.expect and not re.search(a.expect, out):
            why.append(f"output does not match /{a.expect}/")
        if a.absent and re.search(a.absent, out):
            why.append(f"output matches /{a.absent}/, which it must not")
        if problem:
            why.append(problem)
        rows.append((a.name, rc, wall, size_of(d), "held" if not why else "; ".join(why)))
        if TABLE:
            continue
        status = "ok  " if not why else "FAIL"
        print(f"{status} {a.name:28} exit {rc!s:8} {wall:6.2f} s  {a.what}")
        if why:
            failures.append(f"{a.name}: " + "; ".join(why) + "\n--- output (last 1500 chars):\n" + out[-1500:])
    if TABLE:
        print("| attack | exit | wall [s] | bytes written | outcome |\n|---|---|---|---|---|")
        for name, rc, wall, size, outcome in rows:
            print(f"| {name} | {rc} | {wall:.2f} | {size} | {outcome} |")
    for f in failures:
        print("\n" + f)
    n = len(rows)
    print(f"\n{n - len(failures)} passed, {len(failures)} failed")
    return 1 if failures and not TABLE else 0


if __name__ == "__main__":
    sys.exit(main())
