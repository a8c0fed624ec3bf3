"""Hostile inputs from the shipped files, and a sandbox that runs one case within a time and memory limit.

Mutants cover the classes of issue #18: byte flips, truncation, deletions, huge and non-finite numbers,
wrong types, deep nesting, aliases and encodings; and those of issue #33: XML encodings without a codec,
names that are no file name or hold a lone surrogate, integers of hundreds of digits, shared YAML
sections, hostile zip members, and inputs that are no regular file (special_files). Case i of seed s is
the same on every machine.

A case runs in a forked child (so a hang, a crash or an allocation past the limit cannot take the test
down) and ends as "ok" (a clean run), "error" (one line naming the file; exit 2 at the CLI) or a failure
the caller reports: a traceback, a signal, a timeout or more than one line.
"""

from __future__ import annotations

import io
import os
import random
import re
import resource
import signal
import traceback
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
MISSIONS = sorted((REPO / "missions").glob("*.*"))
TIME_LIMIT_S = 20
MEMORY_LIMIT = 3 * 2**30          # address space of the child
MISSION_MEMORY = 1 * 2**30        # the memory the validator is told the machine has

_NUMBER = re.compile(rb"-?\d+(?:\.\d+)?(?:e-?\d+)?")
_HOSTILE_NUMBERS = [b"9" * 400, b"1e308", b"-1e308", b"1e400", b"inf", b"-inf", b"nan", b".nan", b".inf", b"1e-6",
                    b"0", b"-1", b"2147483648", b"4294967297", b"1_0", "\u0661\u0660".encode(), b"0x10", b"010",
                    b"1:30", b"-0", b"1e-320", b"100000", b"1000000"]
_HOSTILE_VALUES = [b"[1, 2]", b"{a: 1}", b"abc", b"true", b"null", b"''", b"[]", b"!!binary aGk=", b"2001-01-01",
                   b"&x [*x]", b"\x01", b"\xff\xfe", b"\"\\ud800\""]


@dataclass(frozen=True)
class Mutant:
    name: str       # file name, with the source's suffix
    data: bytes
    how: str        # the mutation, for messages


def _flip(rng: random.Random, data: bytes) -> tuple[bytes, str]:
    out = bytearray(data)
    for _ in range(rng.randint(1, 4)):
        i = rng.randrange(len(out))
        out[i] = rng.randrange(256)
    return bytes(out), "byte flips"


def _truncate(rng, data):
    return data[: rng.randrange(len(data))], "truncation"


def _delete(rng, data):
    i = rng.randrange(len(data))
    return data[:i] + data[i + rng.randint(1, 200):], "deletion"


def _number(rng, data):
    spans = [m.span() for m in _NUMBER.finditer(data)]
    if not spans:
        return _flip(rng, data)
    i, j = rng.choice(spans)
    value = rng.choice(_HOSTILE_NUMBERS)
    return data[:i] + value + data[j:], f"number -> {value[:20]!r}"


def _wrong_type(rng, data):
    spans = [m.span() for m in _NUMBER.finditer(data)]
    i, j = rng.choice(spans)
    value = rng.choice(_HOSTILE_VALUES)
    return data[:i] + value + data[j:], f"value -> {value!r}"


def _nest(rng, data, suffix):
    depth = rng.choice([40, 1000, 100_000])
    if suffix == ".xml":
        i = data.index(b">", data.index(b"<mission")) + 1
        return data[:i] + b"<a>" * depth + b"</a>" * depth + data[i:], f"XML nested {depth} deep"
    spans = [m.span() for m in _NUMBER.finditer(data)]
    i, j = rng.choice(spans)
    depth = min(depth, 5000)
    return data[:i] + b"[" * depth + data[i:j] + b"]" * depth + data[j:], f"YAML nested {depth} deep"


def _alias_bomb(rng, data, suffix):
    if suffix == ".xml":
        bomb = b'<!DOCTYPE mission [<!ENTITY a "aaaaaaaaaa">' + b"".join(
            b'<!ENTITY %c "%s">' % (98 + k, b"&%c;" % (97 + k) * 10) for k in range(8)) + b"]>\n"
        i = data.index(b"<mission")
        j = data.index(b'name="', i) + 6
        return data[:i] + bomb + data[i:j] + b"&i;" + data[j:], "XML entity bomb"
    levels = [b'a0: &a0 ["x","x","x","x","x","x","x","x","x"]']
    levels += [b"a%d: &a%d [%s]" % (k, k, b",".join([b"*a%d" % (k - 1)] * 9)) for k in range(1, rng.randint(6, 12))]
    return b"\n".join(levels) + b"\n" + data, "YAML alias bomb"


def _encoding(rng, data, suffix):
    text = data.decode("utf-8")
    choice = rng.randrange(4)
    if choice == 0 and suffix == ".xml":
        body = re.sub(r"^<\?xml[^>]*\?>", "", text)
        return ('<?xml version="1.0" encoding="UTF-16"?>' + body).encode("utf-16"), "UTF-16 XML"
    if choice == 1 and suffix == ".xml":
        body = re.sub(r"^<\?xml[^>]*\?>", "", text)
        return ('<?xml version="1.0" encoding="ISO-8859-1"?><!-- caf\xe9 -->' + body).encode("latin-1"), "ISO-8859-1 XML"
    if choice == 2:
        return text.encode("utf-16"), "UTF-16 with a byte-order mark"
    i = rng.randrange(len(data))
    junk = rng.choice([b"\xff", b"\x00", b"\x01", b"\xc3\x28", b"\x1b[31m", b"\xef\xbb\xbf"])
    return data[:i] + junk + data[i:], f"inserted {junk!r}"


_NAME = re.compile(rb"(name|team)(=\"|: )([A-Za-z_][A-Za-z0-9_.]*)")
_HOSTILE_NAMES = [b"../../x", b"/abs/path", b"blue/", b"..", b".hidden", b"-x", b"a b", b"x" * 300, b"Blue",
                  b"\\ud800", b"\xed\xa0\x80", b"caf\xc3\xa9"]


def _hostile_encoding(rng, data, suffix):
    """Issue #33: an XML encoding Python has no codec for, or one expat cannot use."""
    if suffix != ".xml":
        return _encoding(rng, data, suffix)
    body = re.sub(rb"^<\?xml[^>]*\?>", b"", data)
    name = rng.choice([b"EBCDIC-NOPE", b"x-unknown", b"UTF-32", b"UTF-7", b"cp037", b"\xff\xfe"])
    return b'<?xml version="1.0" encoding="' + name + b'"?>' + body, f"XML encoding {name!r}"


def _hostile_name(rng, data, suffix):
    """Issue #33: a team, group or policy name that is no file name, too long, or a lone surrogate (written
    as a YAML escape, or as the bytes a UTF-8 encoder would refuse)."""
    spans = [m.span(3) for m in _NAME.finditer(data)]
    if not spans:
        return _flip(rng, data)
    i, j = rng.choice(spans)
    name = rng.choice(_HOSTILE_NAMES)
    if name == b"\\ud800" and suffix != ".xml":
        name = b'"m\\ud800"'
    return data[:i] + name + data[j:], f"name -> {name[:20]!r}"


def _huge_integer(rng, data, suffix):
    """Issue #33: integers of hundreds of digits where counts, layer sizes and seeds go."""
    spans = [m.span() for m in re.finditer(rb"(?<![.\d])\d+(?![.\de])", data)]
    i, j = rng.choice(spans)
    digits = rng.choice([20, 401, 4299, 5000])
    return data[:i] + b"9" * digits + data[j:], f"{digits}-digit integer"


def _alias(rng, data, suffix):
    """Issue #33: a YAML anchor on one section and an alias to it in another, so the two share a node."""
    if suffix == ".xml":
        return _alias_bomb(rng, data, suffix)
    spawns = [m.start() for m in re.finditer(rb"\n  spawn:", data)]
    if len(spawns) < 2:
        return _alias_bomb(rng, data, suffix)
    first, second = spawns[0] + len(b"\n  spawn:"), spawns[1] + len(b"\n  spawn:")
    end = data.index(b"\n  motion:", second)
    return (data[:first] + b" &box" + data[first:second] + b" *box" + data[end:],
            "entity 1's spawn aliases entity 0's")


_MUTATIONS = (_flip, _truncate, _delete, _number, _number, _wrong_type, _nest, _alias_bomb, _encoding,
              _hostile_encoding, _hostile_name, _huge_integer, _alias)
_WITH_SUFFIX = (_nest, _alias_bomb, _encoding, _hostile_encoding, _hostile_name, _huge_integer, _alias)


def mission_mutants(seed: int, cases: int):
    rng = random.Random(seed)
    for case in range(cases):
        source = rng.choice(MISSIONS)
        mutate = _MUTATIONS[case % len(_MUTATIONS)]
        data = source.read_bytes()
        if mutate in _WITH_SUFFIX:
            data, how = mutate(rng, data, source.suffix)
        else:
            data, how = mutate(rng, data)
        yield Mutant(f"case{case:05d}{source.suffix}", data, f"{source.name}: {how}")


# -- the sandbox -------------------------------------------------------------------------------------------

def warm() -> None:
    """Imports the package and reads the plugin registry once here, so each forked case starts warm."""
    from swarm_evolve import registry, sim  # noqa: F401

    registry.plugins()


def run_sandboxed(body, timeout_s: float = TIME_LIMIT_S) -> tuple[str, str]:
    """Runs body() in a forked child (call warm() first); returns (outcome, text): body's own (outcome, text), or
    ("crash", ...) for a traceback, a signal, a timeout or an exit without an answer."""
    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: limits, then the case; it never returns into the caller's code
        os.close(read_end)
        try:
            resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
            signal.alarm(int(timeout_s))  # SIGALRM's default action ends even a loop inside the engine
            outcome, text = body()
        except BaseException:  # noqa: BLE001 - reporting every escape is the point
            outcome, text = "crash", traceback.format_exc()
        os.write(write_end, f"{outcome}\n{text}".encode("utf-8", "replace"))
        os._exit(0)
    os.close(write_end)
    with io.open(read_end, "rb") as pipe:
        answer = pipe.read().decode("utf-8", "replace")
    _, status = os.waitpid(pid, 0)
    if os.WIFSIGNALED(status):
        return "crash", f"child died of signal {os.WTERMSIG(status)} (SIGALRM = timeout after {timeout_s} s)"
    outcome, _, text = answer.partition("\n")
    return (outcome, text) if outcome else ("crash", "child exited without an answer")


def load_and_run(path: Path, steps: int = 10, run_up_to: int = 2000) -> tuple[str, str]:
    """A mission case as swarm-run sees it: load, compile and (if small) run a few steps."""
    import dataclasses

    from swarm_evolve.errors import MissionError
    from swarm_evolve.mission import limits, load_mission
    from swarm_evolve.sim import Simulator

    limits.physical_memory = lambda: MISSION_MEMORY
    try:
        spec = load_mission(path)
        run = dataclasses.replace(spec.run, duration=min(spec.run.duration, steps * spec.run.dt))
        sim = Simulator(dataclasses.replace(spec, run=run))
        if spec.n_agents <= run_up_to:
            sim.run()
    except MissionError as error:
        return "error", str(error)
    return "ok", ""


def check_error_line(text: str, file: str) -> str | None:
    """None if `text` is one clean error line for `file`; else what is wrong with it."""
    if "\n" in text.strip():
        return "more than one line"
    if file not in text:
        return "does not name the file"
    if "Traceback" in text:
        return "holds a traceback"
    return None


# -- policy files and replays ------------------------------------------------------------------------------

def _npz_bytes(arrays: dict, compressed: bool = False) -> bytes:
    import numpy as np

    buffer = io.BytesIO()
    (np.savez_compressed if compressed else np.savez)(buffer, **arrays)
    return buffer.getvalue()


def _claim_shape(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """An uncompressed archive whose first .npy header claims a huge shape (same header length)."""
    i = data.find(b"'shape': (")
    if i < 0:
        return data, "unchanged"
    j = data.index(b")", i)
    claim = rng.choice([b"'shape': (1000000000000,", b"'shape': (-1,", b"'shape': (99999999, 99999999,"])
    return data[:i] + claim.ljust(j - i)[: j - i] + data[j:], f"header claims {claim!r}"


def _file_mutants(seed: int, cases: int, originals: list[tuple[str, bytes]], specials):
    rng = random.Random(seed)
    for case in range(cases):
        name, data = rng.choice(originals)
        kind = case % 5
        if kind == 0:
            data, how = _flip(rng, data)
        elif kind == 1:
            data, how = _truncate(rng, data)
        elif kind == 2:
            data, how = _claim_shape(data, rng)
        else:
            how, data = rng.choice(specials)
        yield Mutant(f"case{case:05d}.npz", data, f"{name}: {how}")


def policy_mutants(seed: int, cases: int):
    import numpy as np

    layers = np.array([102, 8, 3])
    good = dict(format=np.str_("swarm-policy-1"), params=np.zeros(102 * 8 + 8 + 8 * 3 + 3, np.float32),
                layers=layers, activation=np.str_("tanh"), obs_version=np.int64(1))
    buffer = io.BytesIO()
    np.save(buffer, np.zeros(3))
    specials = [
        ("a single .npy", buffer.getvalue()),
        ("float layer sizes", _npz_bytes({**good, "layers": np.array([102.0, 8.5, 3.0])})),
        ("string layer sizes", _npz_bytes({**good, "layers": np.array(["102", "8", "3"])})),
        ("NaN parameters", _npz_bytes({**good, "params": np.full_like(good["params"], np.nan)})),
        ("huge layers", _npz_bytes({**good, "layers": np.array([102, 2**40, 3])})),
        ("a member inflating to 200 MB", _npz_bytes({**good, "params": np.zeros(50_000_000, np.float32)}, True)),
        ("object array", b"PK" + b"\0" * 30),
        ("activation as a number", _npz_bytes({**good, "activation": np.float64(1.0)})),
        # issue #33: zip members that are encrypted, damaged LZMA, or smaller than their headers declare;
        # metadata nested past the decoder's stack, or with a number where the mission hash goes
        ("an encrypted member", _encrypted(_npz_bytes(good))),
        ("a damaged LZMA member", _damaged_lzma(good)),
        ("a member smaller than its header", _claim_shape(_npz_bytes(good), random.Random(1))[0]),
        ("metadata nested 8,000 deep", _npz_bytes({**good, "metadata": np.str_("[" * 8000 + "]" * 8000)})),
        ("a number as the mission hash", _npz_bytes({**good, "metadata": np.str_('{"mission_sha256": 5}')})),
    ]
    return _file_mutants(seed, cases, [("policy", _npz_bytes(good))], specials)


def _encrypted(data: bytes) -> bytes:
    """The archive with every member flagged encrypted, in its local and its central header."""
    out = bytearray(data)
    for signature, flag_at in ((b"PK\x03\x04", 6), (b"PK\x01\x02", 8)):
        start = 0
        while (start := out.find(signature, start)) >= 0:
            out[start + flag_at] |= 0x01
            start += 4
    return bytes(out)


def _damaged_lzma(arrays: dict) -> bytes:
    import zipfile

    import numpy as np

    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", compression=zipfile.ZIP_LZMA) as archive:
        for key, value in arrays.items():
            member = io.BytesIO()
            np.save(member, value)
            archive.writestr(f"{key}.npy", member.getvalue())
    out = bytearray(buffer.getvalue())
    start = out.index(b"params.npy") + 50
    out[start : start + 64] = bytes(64)
    return bytes(out)


def special_files(folder: Path) -> list[tuple[str, Path]]:
    """Issue #33: inputs that are no regular file (a reader would block on a pipe or never end on a device)
    and names the system refuses, each beside what it is."""
    pipe = folder / "pipe.npz"
    if not pipe.exists():
        os.mkfifo(pipe)
    (folder / "folder.yaml").mkdir(exist_ok=True)
    return [("a pipe", pipe), ("a folder", folder / "folder.yaml"), ("a device", Path("/dev/zero")),
            ("a name over 255 bytes", folder / ("n" * 300 + ".yaml"))]


def load_policy(path: Path) -> tuple[str, str]:
    from swarm_evolve.policy import PolicyError, load

    try:
        load(path)
    except PolicyError as error:
        return "error", str(error)
    return "ok", ""


def replay_mutants(seed: int, cases: int):
    from swarm_evolve.sim import Simulator

    result = Simulator(REPO / "missions" / "base_attack_small.yaml", ["run.duration=3"]).run(record=True)
    good = dict(result.replay)

    def changed(key, fill):
        array = good[key].copy()
        array.flat[0] = fill
        return _npz_bytes({**good, key: array})

    specials = [
        ("NaN team_base", changed("team_base", float("nan"))),
        ("infinite position", changed("pos", float("inf"))),
        ("NaN time", changed("t", float("nan"))),
        ("negative index", changed("shot_shooter", -5) if good["shot_shooter"].size else changed("dt", -1.0)),
        ("wrong shape", _npz_bytes({**good, "vel": good["vel"][:, :1]})),
    ]
    return _file_mutants(seed, cases, [("replay", _npz_bytes(good)), ("compressed replay", _npz_bytes(good, True))],
                         specials)


def load_replay_file(path: Path) -> tuple[str, str]:
    from swarm_evolve.viz import ReplayError, load_replay

    try:
        load_replay(path)
    except ReplayError as error:
        return "error", str(error)
    return "ok", ""


KINDS = {"mission": (mission_mutants, load_and_run), "policy": (policy_mutants, load_policy),
         "replay": (replay_mutants, load_replay_file)}
