#!/usr/bin/env python3
"""Runs every test suite of fixel and ends with one line: `N passed, N failed, N skipped`.

Suites:
  --gtest BIN     a GoogleTest binary; each test case counts once (a crash fails the suite);
                  GTEST_SKIP() and DISABLED_ tests count as skipped
  --check SCRIPT  a shell check (tests/checks/*.sh); counts as one test, passes on exit 0
  --pytest DIR    the Python tests, run with the venv's pytest; each case counts once,
                  pytest.skip / skipif / xfail count as skipped
Every suite prints `ok|FAIL KIND TARGET: N passed, N failed, N skipped (T s)`, then the
names (and reasons) of what it skipped or failed.

Rules:
  - a suite that ran no test case at all (an empty binary, pytest's "no tests collected",
    a report that cannot be read) fails;
  - test selection from the environment is dropped before a suite starts (GTEST_* such as
    GTEST_FILTER, TESTBRIDGE_TEST_ONLY, PYTEST_ADDOPTS, PYTEST_PLUGINS): `make test` always
    runs everything;
  - with CI=true in the environment every skip is a failure (in CI ../shared/models, Mesa
    and QEMU are always present, so a skip there means something is broken).
The exit status is non-zero when anything failed.
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

# Environment variables that select, repeat, shard or reorder tests: never passed on.
DROP_PREFIXES = ("GTEST_", "TESTBRIDGE_")
DROP_NAMES = {"PYTEST_ADDOPTS", "PYTEST_PLUGINS"}


def clean_env(**extra):
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(DROP_PREFIXES) and k not in DROP_NAMES}
    env.update(extra)
    return env


def in_ci():
    return os.environ.get("CI", "").strip().lower() in ("true", "1", "yes")


class Result:
    def __init__(self):
        self.passed = 0
        self.failed = []   # names (with a short reason where there is one)
        self.skipped = []  # names with the reason
        self.out = ""
        self.secs = 0.0


def run(cmd, env, timeout=1800):
    start = time.monotonic()
    try:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              env=env, timeout=timeout, stdin=subprocess.DEVNULL)
        code, out = proc.returncode, proc.stdout
    except subprocess.TimeoutExpired as exc:
        code, out = None, exc.stdout or b""
    except OSError as exc:
        code, out = -1, str(exc).encode()
    return code, out.decode("utf-8", "replace"), time.monotonic() - start


def tail(text, lines=60):
    """The last lines of a suite's output, without GoogleTest's per-test RUN / OK lines."""
    keep = [l for l in text.rstrip().splitlines() if not re.match(r"\[ +(RUN|OK) +\]", l)]
    return "\n".join(keep[-lines:])


def gtest_skip_reasons(out):
    """{test name: message} from GoogleTest's console output (RUN ... Skipped ... SKIPPED)."""
    reasons, current, msg, in_skip = {}, None, [], False
    for line in out.splitlines():
        m = re.match(r"\[ RUN      \] (\S+)", line)
        if m:
            current, msg, in_skip = m.group(1), [], False
            continue
        m = re.match(r"\[  SKIPPED \] (\S+)", line)
        if m and current == m.group(1):
            reasons[current] = " ".join(x.strip() for x in msg if x.strip()) or "GTEST_SKIP"
            current = None
            continue
        if current and re.search(r": Skipped$", line):
            in_skip = True
            continue
        if current and in_skip:
            msg.append(line)
    return reasons


def gtest_suite(binary, workdir):
    r = Result()
    report = os.path.join(workdir, os.path.basename(os.path.dirname(os.path.dirname(binary)))
                          + "-" + os.path.basename(binary) + ".json")
    code, r.out, r.secs = run([binary, f"--gtest_output=json:{report}"], env=clean_env())
    cases = 0
    try:
        with open(report) as fh:
            data = json.load(fh)
        reasons = gtest_skip_reasons(r.out)
        for suite in data.get("testsuites", []):
            for case in suite.get("testsuite", []):
                name = f"{suite['name']}.{case['name']}"
                cases += 1
                if case.get("result") == "SUPPRESSED" or case.get("status") == "NOTRUN":
                    r.skipped.append(f"{name} (disabled)")
                elif case.get("failures"):
                    r.failed.append(name)
                elif case.get("result") == "SKIPPED":
                    r.skipped.append(f"{name} ({reasons.get(name, 'GTEST_SKIP')})")
                else:
                    r.passed += 1
    except (OSError, ValueError, KeyError, TypeError):
        pass
    if code is None:
        r.failed.append("(timed out)")
    elif code != 0 and not r.failed:
        r.failed.append("(binary exited with status %d)" % code)
    if cases == 0 and code is not None:
        r.failed.append("(no test case ran: empty binary or unreadable report)")
    return r


def check_suite(script, build):
    r = Result()
    code, r.out, r.secs = run(["bash", script], env=clean_env(B=build))
    if code == 0:
        r.passed = 1
    else:
        r.failed.append(os.path.basename(script) + (" (timed out)" if code is None else ""))
    return r


def pytest_suite(folder, workdir, build):
    r = Result()
    report = os.path.join(workdir, "pytest-" + folder.strip("/").replace("/", "_") + ".xml")
    cmd = [sys.executable, "-m", "pytest", "-q", "-rs", "-p", "no:cacheprovider",
           f"--junitxml={report}", folder]
    code, r.out, r.secs = run(cmd, env=clean_env(B=build))
    cases = 0
    try:
        root = ET.parse(report).getroot()
        for case in root.iter("testcase"):
            cases += 1
            name = f"{case.get('classname')}.{case.get('name')}"
            skipped = case.find("skipped")
            if case.find("failure") is not None or case.find("error") is not None:
                r.failed.append(name)
            elif skipped is not None:
                reason = (skipped.get("message") or skipped.get("type") or "skipped").strip()
                r.skipped.append(f"{name} ({reason})")
            else:
                r.passed += 1
    except (OSError, ET.ParseError):
        pass
    if code is None:
        r.failed.append("(timed out)")
    elif code == 5:
        r.failed.append("(pytest collected no tests)")
    elif code != 0 and not r.failed:
        r.failed.append("(pytest exited with status %d)" % code)
    if cases == 0 and code not in (None, 5):
        r.failed.append("(no test case ran)")
    return r


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build", help="build folder (exported to checks as $B)")
    ap.add_argument("--gtest", action="append", default=[], metavar="BIN")
    ap.add_argument("--check", action="append", default=[], metavar="SCRIPT")
    ap.add_argument("--pytest", action="append", default=[], metavar="DIR")
    args = ap.parse_args()

    ci = in_ci()
    total_pass = total_fail = total_skip = 0
    with tempfile.TemporaryDirectory(prefix="fixel-tests-") as work:
        jobs = [("gtest", b) for b in args.gtest] + [("check", c) for c in args.check] + \
               [("pytest", p) for p in args.pytest]
        if not jobs:
            print("no suite given (--gtest, --check, --pytest)")
        for kind, target in jobs:
            if kind == "gtest":
                r = gtest_suite(target, work)
            elif kind == "check":
                r = check_suite(target, args.build)
            else:
                r = pytest_suite(target, work, args.build)
            if ci and r.skipped:
                r.failed += [f"{s} [skipped under CI=true]" for s in r.skipped]
                r.skipped = []
            total_pass += r.passed
            total_fail += len(r.failed)
            total_skip += len(r.skipped)
            status = "ok  " if not r.failed else "FAIL"
            print(f"{status} {kind:6s} {target}: {r.passed} passed, {len(r.failed)} failed, "
                  f"{len(r.skipped)} skipped ({r.secs:.1f} s)", flush=True)
            if r.skipped:
                print("     skipped: " + ", ".join(r.skipped))
            if r.failed:
                print("     failed: " + ", ".join(r.failed))
                print("\n".join("     | " + line for line in tail(r.out).splitlines()))
    print(f"{total_pass} passed, {total_fail} failed, {total_skip} skipped")
    return 1 if total_fail or not jobs else 0


if __name__ == "__main__":
    sys.exit(main())
