"""Reading mission files of either syntax into one plain tree plus the line of every key.

The tree is nested dicts and lists. XML attribute values stay text (``XmlText``) and are converted by
the validator against the schema; YAML values keep the types YAML gave them, so ``count: "10"`` is a
wrong type while ``count="10"`` in XML is an integer. ``lines`` maps a key path such as
``("entities", 0, "count")`` to its line number in the file.

Files are read as bytes: XML is handed to expat as they are, so its encoding declaration or byte-order
mark (UTF-8, UTF-16, ISO-8859-1, US-ASCII) decides; YAML is UTF-8, or UTF-16 with a byte-order mark.
"""

from __future__ import annotations

from pathlib import Path
from xml.parsers import expat

import yaml

from swarm_evolve.errors import MissionError
from swarm_evolve.mission.yaml_text import MAX_DEPTH, compose_and_load

# Repeated XML elements and the list each one is collected into.
XML_LISTS = {"team": "teams", "entity": "entities", "interaction": "interactions", "policy": "policies",
             "weights": "weights", "gain": "gains", "block": "blocks"}  # the last three: entries of <optimize>
# Elements an entity may repeat to list plugins applied in order (schema.CHAINS): one stays a mapping,
# as a mission with one safety plugin has always read; a second turns them into a list, in file order.
XML_CHAINS = ("safety",)
ROOT_TAG = "mission"
MAX_BYTES = 16 * 2**20  # shipped missions are a few kilobytes; anything this big is not a mission


class XmlText(str):
    """Text of an XML attribute, converted to the schema's type during validation."""


Lines = dict  # key path -> line number


def read_source(path: str | Path) -> tuple[dict, Lines]:
    path = Path(path)
    file = str(path)
    data = _read_bytes(path)
    suffix = path.suffix.lower()
    if suffix not in (".xml", ".yaml", ".yml"):
        raise MissionError(f"{path}: unknown mission file type '{suffix}'; expected .xml, .yaml or .yml", file=file)
    if suffix == ".xml":
        return _read_xml(data, file)
    return _read_yaml(_yaml_text(data, file), file)


def _read_bytes(path: Path) -> bytes:
    file = str(path)
    try:
        if not path.exists():
            raise MissionError(f"{path}: mission file not found", file=file)
        if not path.is_file():  # a folder, a device or a pipe: reading it could block or never end
            raise MissionError(f"{path}: not a regular file; expected a mission file", file=file)
        with open(path, "rb") as f:
            data = f.read(MAX_BYTES + 1)
    except OSError as error:
        raise MissionError(f"{path}: cannot read the mission file: {error.strerror or error}", file=file) from None
    if len(data) > MAX_BYTES:
        raise MissionError(f"{path}: file is larger than {MAX_BYTES // 2**20} MiB; expected a mission file", file=file)
    return data


def _yaml_text(data: bytes, file: str) -> str:
    utf16 = data[:2] in (b"\xff\xfe", b"\xfe\xff")  # a byte-order mark
    try:
        return data.decode("utf-16" if utf16 else "utf-8-sig")
    except UnicodeDecodeError as error:
        line = data[: error.start].count(b"\n") + 1 if not utf16 else None
        where = f"{file}:{line}" if line else file
        raise MissionError(f"{where}: byte 0x{data[error.start]:02x} at offset {error.start} is not "
                           f"{'UTF-16' if utf16 else 'UTF-8'} text; expected a UTF-8 YAML file",
                           file=file, line=line) from None


def _read_xml(data: bytes, file: str) -> tuple[dict, Lines]:
    parser = expat.ParserCreate()
    lines: Lines = {}
    stack: list[tuple[dict, tuple]] = []
    root: dict = {}

    def start(tag: str, attrs: dict) -> None:
        line = parser.CurrentLineNumber
        if len(stack) >= MAX_DEPTH:  # every element keeps its key path, so depth must stay small
            raise MissionError(f"{file}:{line}: <{tag}> is nested more than {MAX_DEPTH} levels deep; "
                               f"expected a mission's few levels", file=file, line=line)
        if not stack:
            if tag != ROOT_TAG:
                raise MissionError(f"{file}:{line}: root element is <{tag}>; expected <{ROOT_TAG}>", file=file, line=line)
            node, path = root, ()
        else:
            parent, parent_path = stack[-1]
            node = {}
            if tag in XML_LISTS:
                key = XML_LISTS[tag]
                items = parent.setdefault(key, [])
                if not isinstance(items, list):  # a <teams> element came first and took the key
                    raise MissionError(f"{file}:{line}: <{tag}> after a <{key}> element; expected <{tag}> "
                                       f"elements alone, with no <{key}> element", file=file, line=line, key=key)
                lines.setdefault(parent_path + (key,), line)
                path = parent_path + (key, len(items))
                items.append(node)
            elif tag in XML_CHAINS and tag in parent:
                if isinstance(parent[tag], dict):  # the second: the first becomes item 0, its lines with it
                    parent[tag] = [parent[tag]]
                    first = parent_path + (tag,)
                    for key_path in [k for k in lines if k[:len(first)] == first and len(k) > len(first)]:
                        lines[first + (0,) + key_path[len(first):]] = lines[key_path]
                    lines[first + (0,)] = lines[first]
                path = parent_path + (tag, len(parent[tag]))
                parent[tag].append(node)
            else:
                if tag in parent:
                    raise MissionError(f"{file}:{line}: <{tag}> appears twice; expected it once", file=file, line=line, key=tag)
                parent[tag] = node
                path = parent_path + (tag,)
        lines[path] = line
        for name, value in attrs.items():
            node[name] = XmlText(value)
            lines[path + (name,)] = line
        stack.append((node, path))

    def end(tag: str) -> None:
        stack.pop()

    def text_data(data: str) -> None:
        if data.strip():
            line = parser.CurrentLineNumber
            raise MissionError(
                f"{file}:{line}: unexpected text {data.strip()[:40]!r}; values go in attributes", file=file, line=line
            )

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = text_data
    try:
        parser.Parse(data, True)
    except expat.ExpatError as error:
        line = error.lineno
        message = expat.ErrorString(error.code)
        raise MissionError(f"{file}:{line}: malformed XML: {message}", file=file, line=line) from None
    except (LookupError, ValueError) as error:  # an encoding Python has no codec for, or one expat cannot use
        line = parser.CurrentLineNumber
        raise MissionError(f"{file}:{line}: unusable XML encoding ({error}); expected UTF-8, UTF-16, ISO-8859-1 "
                           f"or US-ASCII", file=file, line=line) from None
    return root, lines


def _read_yaml(text: str, file: str) -> tuple[dict, Lines]:
    try:
        node, data = compose_and_load(text)
    except yaml.reader.ReaderError as error:  # a control byte: it has a character position, no mark
        line = text[: error.position].count("\n") + 1
        raise MissionError(f"{file}:{line}: character #x{error.character:04x} is not allowed in YAML; "
                           f"expected printable text", file=file, line=line) from None
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None) or getattr(error, "context_mark", None)
        line = mark.line + 1 if mark else None
        problem = getattr(error, "problem", None) or str(error).replace("\n", " ")
        where = f"{file}:{line}" if line else file
        raise MissionError(f"{where}: malformed YAML: {problem}", file=file, line=line) from None
    if not isinstance(data, dict):
        raise MissionError(f"{file}:1: the mission must be a mapping of sections; got {type(data).__name__}", file=file, line=1)
    lines: Lines = {(): 1}
    _yaml_lines(node, (), lines, file, set())
    return data, lines


def _yaml_lines(node, path: tuple, lines: Lines, file: str, visited: set) -> None:
    """Records each key's line. An aliased node is walked once only, where it is first reached: walking
    it at every alias would expand a nested alias chain exponentially."""
    if id(node) in visited:
        return
    visited.add(id(node))
    if isinstance(node, yaml.MappingNode):
        seen = set()
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                continue  # a complex key; the validator reports it as an unknown key
            key = key_node.value
            line = key_node.start_mark.line + 1
            if key in seen:
                raise MissionError(f"{file}:{line}: key '{key}' appears twice; expected it once", file=file, line=line, key=key)
            seen.add(key)
            lines[path + (key,)] = line
            _yaml_lines(value_node, path + (key,), lines, file, visited)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            lines[path + (i,)] = item.start_mark.line + 1
            _yaml_lines(item, path + (i,), lines, file, visited)
