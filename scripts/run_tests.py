#!/usr/bin/env python3
"""Runs every test suite of fixel and ends with one line: `N passed, N failed`.

Suites:
  --gtest BIN     a GoogleTest binary; each test case counts once (a crash fails the suite)
  --check SCRIPT  a shell check (tests/checks/*.sh); counts as one test, passes on exit 0
  --pytest DIR    the Python tests, run with the venv's pytest; each case counts once
The exit status is non-zero when anything failed.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET


def run(cmd, env=None, timeout=1800):
    start = time.monotonic()
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          env=env, timeout=timeout, stdin=subprocess.DEVNULL)
    return proc.returncode, proc.stdout.decode("utf-8", "replace"), time.monotonic() - start


def tail(text, lines=60):
    return "\n".join(text.rstrip().splitlines()[-lines:])


def gtest_suite(binary, workdir):
    report = os.path.join(workdir, os.path.basename(os.path.dirname(os.path.dirname(binary)))
                          + "-" + os.path.basename(binary) + ".json")
    code, out, secs = run([binary, f"--gtest_output=json:{report}", "--gtest_brief=1"])
    passed = failed = 0
    failures = []
    try:
        with open(report) as fh:
            data = json.load(fh)
        for suite in data.get("testsuites", []):
            for case in suite.get("testsuite", []):
                if case.get("result") == "SUPPRESSED" or case.get("status") == "NOTRUN":
                    continue
                if case.get("failures"):
                    failed += 1
                    failures.append(f"{suite['name']}.{case['name']}")
                else:
                    passed += 1
    except (OSError, ValueError):
        pass
    if code != 0 and failed == 0:
        failed += 1
        failures.append("(binary exited with status %d)" % code)
    return passed, failed, failures, out, secs


def check_suite(script, build):
    env = dict(os.environ, B=build)
    code, out, secs = run(["bash", script], env=env)
    if code == 0:
        return 1, 0, [], out, secs
    return 0, 1, [os.path.basename(script)], out, secs


def pytest_suite(folder, workdir, build):
    report = os.path.join(workdir, "pytest.xml")
    env = dict(os.environ, B=build)
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
           f"--junitxml={report}", folder]
    code, out, secs = run(cmd, env=env)
    passed = failed = 0
    failures = []
    try:
        root = ET.parse(report).getroot()
        for case in root.iter("testcase"):
            if case.find("skipped") is not None:
                continue
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
                failures.append(f"{case.get('classname')}.{case.get('name')}")
            else:
                passed += 1
    except (OSError, ET.ParseError):
        pass
    if code not in (0, 5) and failed == 0:  # 5: no tests collected
        failed += 1
        failures.append("(pytest exited with status %d)" % code)
    return passed, failed, failures, out, secs


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build", help="build folder (exported to checks as $B)")
    ap.add_argument("--gtest", action="append", default=[], metavar="BIN")
    ap.add_argument("--check", action="append", default=[], metavar="SCRIPT")
    ap.add_argument("--pytest", action="append", default=[], metavar="DIR")
    args = ap.parse_args()

    total_pass = total_fail = 0
    with tempfile.TemporaryDirectory(prefix="fixel-tests-") as work:
        jobs = [("gtest", b) for b in args.gtest] + [("check", c) for c in args.check] + \
               [("pytest", p) for p in args.pytest]
        for kind, target in jobs:
            if kind == "gtest":
                p, f, fails, out, secs = gtest_suite(target, work)
            elif kind == "check":
                p, f, fails, out, secs = check_suite(target, args.build)
            else:
                p, f, fails, out, secs = pytest_suite(target, work, args.build)
            total_pass += p
            total_fail += f
            status = "ok  " if f == 0 else "FAIL"
            print(f"{status} {kind:6s} {target}: {p} passed, {f} failed ({secs:.1f} s)", flush=True)
            if f:
                print("     failed: " + ", ".join(fails))
                print("\n".join("     | " + line for line in tail(out).splitlines()))
    print(f"{total_pass} passed, {total_fail} failed")
    return 1 if total_fail else 0


if __name__ == "__main__":
    sys.exit(main())
