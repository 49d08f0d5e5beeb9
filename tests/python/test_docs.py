"""The docs are true to the code: every shell example of README.md and docs/*.md is run, and
its sample output compared with what the command prints.

How a page marks its examples (the markers are HTML comments, invisible when rendered):

- a ```console block: `$ COMMAND` lines (a trailing `\\` continues one on the next line), each
  followed by the output it prints, stdout and stderr as a terminal shows them. A line `...`
  stands for any number of lines. Numbers of milliseconds (timings) may differ. A command whose
  sample output holds an `error:` line must fail (exit non-zero), any other must succeed;
- a ```sh block: each line is a command that must succeed; its output is not compared
  (for commands whose output changes with the inputs, e.g. `fixel convert`'s summary);
- `<!-- docs-test: file NAME -->` before a block: the block is the content of the file NAME
  that later examples of the page use;
- `<!-- docs-test: skip "PREFIX" REASON -->` before a block: its commands starting with
  PREFIX are not run, for the reason given (say, `make test`, which runs this test).

A page's examples run in order, in a scratch copy of the repository: every top-level entry
is a symbolic link to the real one but build/, whose entries are links to $B's, so that the
programs and build outputs are the real ones while what an example writes into build/ or the
top level stays in the scratch folder. A block of commands outside these forms (not fenced,
or fenced without `console`/`sh`) fails test_every_command_example_is_marked.
"""

import os
import re
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / os.environ.get("B", "build")
DOCS = ["README.md"] + sorted(f"docs/{p.name}" for p in (ROOT / "docs").glob("*.md"))
MARKER = re.compile(r"<!--\s*docs-test:\s*(.*?)\s*-->")
FENCE = re.compile(r"^(```|~~~)\s*([\w+-]*)\s*$")
# What a command line of these docs starts with: a block of such lines must be marked.
COMMANDISH = re.compile(r"^\s*(\$ |make\b|\.venv/|build/|fixel|valgrind|scripts/|echo )")
TIMING = re.compile(r"\b\d+(\.\d+)? ms\b")


@dataclass
class Block:
    doc: str
    line: int          # 1-based, of the opening fence
    info: str          # the fence's info string
    text: str
    markers: list = field(default_factory=list)


def blocks(doc):
    """The fenced blocks of a page, each with the markers just above it; and the indented
    code lines outside fences (line numbers) that look like commands."""
    lines = (ROOT / doc).read_text().splitlines()
    found, loose, markers = [], [], []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if m:
            start, fence, info = i, m.group(1), m.group(2)
            i += 1
            body = []
            while i < len(lines) and not lines[i].startswith(fence):
                body.append(lines[i])
                i += 1
            found.append(Block(doc, start + 1, info, "\n".join(body) + "\n", markers))
            markers = []
        else:
            mk = MARKER.search(lines[i])
            if mk:
                markers = markers + [mk.group(1)]
            elif lines[i].strip():
                markers = []
                if lines[i].startswith("    ") and COMMANDISH.match(lines[i]):
                    loose.append(i + 1)
        i += 1
    return found, loose


def examples(doc):
    return [b for b in blocks(doc)[0] if b.info in ("console", "sh") or any(
        m.startswith("file ") for m in b.markers)]


def sandbox(tmp_path):
    """A scratch copy of the repository made of links (see the module's docstring)."""
    for entry in ROOT.iterdir():
        if entry.name not in ("build", ".git"):
            (tmp_path / entry.name).symlink_to(entry)
    build = tmp_path / "build"
    build.mkdir()
    if BUILD.is_dir():
        for entry in BUILD.iterdir():
            (build / entry.name).symlink_to(entry)
    return tmp_path


def command_env():
    # No make jobserver or build folder of an outer `make test`: the example's own defaults.
    drop = ("MAKEFLAGS", "MAKELEVEL", "MFLAGS", "MAKEOVERRIDES", "B")
    return {k: v for k, v in os.environ.items() if k not in drop}


def console_items(block):
    """(command, expected output lines) of a console block."""
    items, lines = [], block.text.splitlines()
    i = 0
    while i < len(lines):
        if not lines[i].startswith("$ "):
            raise AssertionError(f"{block.doc}:{block.line}: output before any `$ ` command: {lines[i]!r}")
        cmd = lines[i][2:]
        while cmd.endswith("\\") and i + 1 < len(lines):
            i += 1
            cmd += "\n" + lines[i]  # bash joins the lines
        i += 1
        out = []
        while i < len(lines) and not lines[i].startswith("$ "):
            out.append(lines[i])
            i += 1
        items.append((cmd, out))
    return items


def sh_items(block):
    cmds, pending = [], ""
    for line in block.text.splitlines():
        if pending:
            line, pending = pending + "\n" + line, ""
        if line.endswith("\\"):
            pending = line  # bash joins the lines
            continue
        if line.strip() and not line.lstrip().startswith("#"):
            cmds.append((line, None))
    return cmds


def matches(expected, actual):
    """Line lists equal, `...` matching any run of lines, timings masked."""
    def norm(lines):
        return [TIMING.sub("N ms", line.rstrip()) for line in lines]
    exp, act = norm(expected), norm(actual)
    pattern = "".join(r"(?:.*\n)*?" if e == "..." else re.escape(e) + r"\n" for e in exp)
    return re.fullmatch(pattern, "".join(a + "\n" for a in act)) is not None


def skipped(block, cmd):
    for m in block.markers:
        sk = re.match(r'skip "([^"]+)"\s+\S', m)
        if sk and cmd.startswith(sk.group(1)):
            return True
    return False


def run_block(block, cwd):
    for m in block.markers:
        if m.startswith("file "):
            (cwd / m.split(None, 1)[1]).write_text(block.text)
            return
    items = console_items(block) if block.info == "console" else sh_items(block)
    for cmd, expected in items:
        if skipped(block, cmd):
            continue
        proc = subprocess.run(["bash", "-c", cmd], cwd=cwd, env=command_env(), stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True, timeout=600)
        where = f"{block.doc}:{block.line}: `{cmd}`"
        fails = expected is not None and any(line.startswith("error:") for line in expected)
        assert (proc.returncode != 0) == fails, f"{where} exited {proc.returncode}:\n{proc.stdout}"
        if expected is not None:
            assert matches(expected, proc.stdout.splitlines()), \
                f"{where} printed\n{proc.stdout}\ninstead of\n" + "\n".join(expected)


@pytest.mark.parametrize("doc", DOCS)
def test_docs_examples(doc, tmp_path):
    cwd = sandbox(tmp_path)
    for block in examples(doc):
        run_block(block, cwd)


@pytest.mark.parametrize("doc", DOCS)
def test_every_command_example_is_marked(doc):
    found, loose = blocks(doc)
    assert not loose, f"{doc}: lines {loose}: a command in an indented block: use ```console or ```sh"
    for b in found:
        first = next((line for line in b.text.splitlines() if line.strip()), "")
        if b.info not in ("console", "sh") and not any(m.startswith("file ") for m in b.markers):
            assert not COMMANDISH.match(first), f"{doc}:{b.line}: commands in a ```{b.info} block"
        for m in b.markers:
            assert re.match(r'(file \S+|skip "[^"]+" \S.*)$', m), f"{doc}:{b.line}: unknown marker {m!r}"


def test_the_marker_forms_are_understood():
    # The harness itself: ellipsis, timings, continuation lines.
    assert matches(["a", "...", "z"], ["a", "b", "c", "z"]) and matches(["a", "...", "z"], ["a", "z"])
    assert not matches(["a", "z"], ["a", "b", "z"])
    assert matches(["host time: 0.52 ms per frame"], ["host time: 12.07 ms per frame"])
    assert not matches(["1203 covered pixels"], ["1093 covered pixels"])
    b = Block("x.md", 1, "console", "$ echo a \\\n  b\na b\n$ true\n")
    assert console_items(b) == [("echo a \\\n  b", ["a b"]), ("true", [])]
    assert sh_items(Block("x.md", 1, "sh", "# c\necho a \\\n  b\n")) == [("echo a \\\n  b", None)]
