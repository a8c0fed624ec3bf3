"""The examples of README.md and docs/*.md run as written.

Every ```sh block (its commands, a line ending in a backslash joined to the next) and every ```python block
is run, and a `$ COMMAND` line of an unmarked block (a transcript: the command, then what it prints). The
blocks of one document run in order in one folder of their own outside the repository, so an example may
use what an earlier one made (a replay, a run folder); the folder has links to the repository's
`missions/`, `policies/` and `benchmarks/*.py` and its `.venv`, as a clone has, and the package's
commands on PATH.

A block that is too long to run in the suite is preceded by a marker comment saying how to run it smaller:

    <!-- docs-test: "--iterations 100" -> "--iterations 1"; "--population 300" -> "--population 4" -->

(each OLD text must occur in the block, and is replaced before it runs), or why it is not run at all:

    <!-- docs-test: skip: needs a Ray cluster of several machines -->

Blocks tagged as another language (text, yaml, xml, cpp) are not run; an untagged block that starts with
a command fails here, so a new example cannot be left out by forgetting its tag.
"""

from __future__ import annotations

import ast
import importlib.util
import os
import re
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
DOCUMENTS = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
SHELL = {"sh", "bash", "shell"}
TRANSCRIPT = {"", "console"}  # blocks whose `$ ` lines are commands, the rest what they print
MARKER = re.compile(r"<!--\s*docs-test:(.*?)-->", re.S)
FENCE = re.compile(r"^```([\w-]*)[^\n]*\n(.*?)^```[ \t]*$", re.S | re.M)
# What an untagged block that is really a command starts with.
COMMAND_START = re.compile(r"^(\.venv/bin/|swarm-|python3? |make |ray |nice )")
TIMEOUT_S = 300


@dataclass
class Block:
    document: Path
    line: int
    language: str  # "sh" or "python"
    text: str
    skip: str = ""
    replacements: list[tuple[str, str]] = field(default_factory=list)

    @property
    def name(self) -> str:
        return f"{self.document.relative_to(REPO)}:{self.line}"


def parse_marker(text: str, where: str) -> tuple[str, list[tuple[str, str]]]:
    """A marker's body -> (skip reason or "", [(old, new)])."""
    text = text.strip()
    if text.startswith("skip:"):
        return text[len("skip:"):].strip() or "no reason given", []
    pairs = []
    for part in (p.strip() for p in text.split(";")):
        match = re.fullmatch(r'"((?:[^"\\]|\\.)*)"\s*->\s*"((?:[^"\\]|\\.)*)"', part)
        if not match:
            raise ValueError(f'{where}: docs-test marker part {part!r}: expected "OLD" -> "NEW" or skip: REASON')
        pairs.append((match.group(1).replace('\\"', '"'), match.group(2).replace('\\"', '"')))
    return "", pairs


def blocks_of(document: Path) -> tuple[list[Block], list[str]]:
    """The runnable blocks of a document, and its problems (untagged commands, markers before nothing)."""
    text = document.read_text(encoding="utf-8")
    blocks, problems = [], []
    fences = list(FENCE.finditer(text))
    for number, fence in enumerate(fences):
        line = text.count("\n", 0, fence.start()) + 1
        where = f"{document.relative_to(REPO)}:{line}"
        before = text[fences[number - 1].end() if number else 0:fence.start()]
        # A marker belongs to the block right after it: nothing but blank lines between them.
        marker = MARKER.search(before)
        skip, replacements = "", []
        if marker and not before[marker.end():].strip():
            skip, replacements = parse_marker(marker.group(1), where)
        language, body = fence.group(1).lower(), fence.group(2)
        if language in SHELL:
            blocks.append(Block(document, line, "sh", body, skip, replacements))
        elif language == "python":
            blocks.append(Block(document, line, "python", body, skip, replacements))
        elif language in TRANSCRIPT:
            commands = [row[2:] for row in body.splitlines() if row.startswith("$ ")]
            if commands:
                blocks.append(Block(document, line, "sh", "\n".join(commands) + "\n", skip, replacements))
            elif language == "" and COMMAND_START.match(body.lstrip()):
                problems.append(f"{where}: an untagged block that starts with a command; tag it ```sh to run it "
                                f"in the suite, or ```text if it is not meant to run as written")
        elif marker and not before[marker.end():].strip():
            problems.append(f"{where}: a docs-test marker before a ```{language} block, which is never run")
    return blocks, problems


ALL = [block for document in DOCUMENTS for block in blocks_of(document)[0]]


def test_every_document_tags_its_commands():
    problems = [problem for document in DOCUMENTS for problem in blocks_of(document)[1]]
    assert not problems, "\n".join(problems)


def test_the_docs_have_examples_to_run():
    # Guards the extraction itself: a changed fence syntax must not quietly leave nothing to test.
    assert sum(block.language == "sh" for block in ALL) >= 5 and sum(block.language == "python" for block in ALL) >= 2


@pytest.fixture(scope="session")
def folders(tmp_path_factory):
    """document -> its folder, made once per session, laid out as a clone is (see the module docstring)."""
    made: dict[Path, Path] = {}

    def folder(document: Path) -> Path:
        if document not in made:
            root = tmp_path_factory.mktemp(document.stem)
            for name in ("missions", "policies"):
                (root / name).symlink_to(REPO / name)
            (root / ".venv").symlink_to(Path(sys.prefix))
            (root / "benchmarks").mkdir()
            for script in (REPO / "benchmarks").glob("*.py"):
                (root / "benchmarks" / script.name).symlink_to(script)
            (root / "docs" / "images").mkdir(parents=True)
            made[document] = root
        return made[document]

    return folder


def prepared(block: Block) -> str:
    text = block.text
    for old, new in block.replacements:
        assert old in text, f"{block.name}: the docs-test marker replaces {old!r}, which the block does not hold"
        text = text.replace(old, new)
    return text


class Runner:
    """Runs each document's blocks in order, each once; a block's test first runs the ones above it."""

    def __init__(self, folders):
        self.folders = folders
        self.done: dict[str, str] = {}  # block name -> "" (ran) or why it failed

    def run(self, block: Block) -> str:
        if block.name in self.done:
            return self.done[block.name]
        for earlier in ALL:
            if earlier.document == block.document and earlier.line < block.line and earlier.name not in self.done:
                self.run(earlier)
        self.done[block.name] = "" if block.skip else self._execute(block)
        return self.done[block.name]

    def _execute(self, block: Block) -> str:
        text = prepared(block)
        if block.language == "sh":
            command = ["bash", "-e", "-o", "pipefail", "-c", text]
        else:
            command = [sys.executable, "-c", text]
        bin_folder = str(Path(sys.executable).parent)
        env = dict(os.environ, PATH=os.pathsep.join([bin_folder, os.environ.get("PATH", "")]), MPLBACKEND="Agg")
        try:
            result = subprocess.run(command, cwd=self.folders(block.document), env=env, capture_output=True,
                                    text=True, timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            return f"{block.name}: did not finish in {TIMEOUT_S} s; add a docs-test marker that runs it smaller"
        if result.returncode != 0:
            tail = "\n".join((result.stdout + result.stderr).strip().splitlines()[-15:])
            return f"{block.name}: exited {result.returncode}\n--- block as run:\n{text}--- output (end):\n{tail}"
        return ""


@pytest.fixture(scope="session")
def runner(folders):
    return Runner(folders)


def missing_modules(block: Block) -> list[str]:
    """The top-level modules a python block imports that this interpreter cannot find: an optional extra
    (e.g. `rl`) not installed here, where the block is skipped as the extra's own tests are."""
    if block.language != "python":
        return []
    names = set()
    for node in ast.walk(ast.parse(block.text)):
        if isinstance(node, ast.Import):
            names.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            names.add(node.module.split(".")[0])
    return sorted(name for name in names if importlib.util.find_spec(name) is None)


@pytest.mark.parametrize("block", ALL, ids=[block.name for block in ALL])
def test_the_example_runs_as_written(block, runner):
    if block.skip:
        pytest.skip(f"{block.name}: {block.skip}")
    missing = missing_modules(block)
    if missing:
        pytest.skip(f"{block.name}: needs {', '.join(missing)}, an optional extra not installed here")
    failure = runner.run(block)
    assert not failure, failure


def test_markers_parse_and_replace():
    assert parse_marker(' "--iterations 100" -> "--iterations 1"; "a \\"b\\"" -> "" ', "x") == (
        "", [("--iterations 100", "--iterations 1"), ('a "b"', "")])
    assert parse_marker("skip: needs a cluster", "x") == ("needs a cluster", [])
    with pytest.raises(ValueError, match='x: docs-test marker part .*expected "OLD" -> "NEW"'):
        parse_marker("--iterations 1", "x")
    block = Block(REPO / "README.md", 1, "sh", "run --iterations 100\n", replacements=[("--iterations 9", "")])
    with pytest.raises(AssertionError, match="replaces '--iterations 9', which the block does not hold"):
        prepared(block)


def test_a_failing_example_fails_naming_its_place(runner):
    block = Block(REPO / "docs" / "example.md", 7, "sh", "echo made it here\nexit 3\necho never\n")
    failure = runner.run(block)
    output = failure.split("--- output (end):")[1]
    assert failure.startswith("docs/example.md:7: exited 3") and output.strip() == "made it here"
