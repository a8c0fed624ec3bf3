"""Reading YAML text for missions, overrides and options: bounded, and with plain number rules.

PyYAML's SafeLoader follows YAML 1.1, which reads `1e-6` as a string (no dot), `1_0` as 10, `010` as
octal and `1:30` as 90. Mission values are written by people who expect the usual rules, so this loader
reads a decimal integer as an int, any ordinary decimal or exponent spelling as a float, and leaves
everything else (underscores, other bases, sexagesimal) a string, which the validator then rejects.

The composer and constructor recurse once per nesting level, so the events are scanned first and a
document nested deeper than MAX_DEPTH is refused before either runs. Aliases are not expanded here:
the constructor shares the anchored object, and every walk of the node graph must visit a node once.
"""

from __future__ import annotations

import re

import yaml

MAX_DEPTH = 32  # a mission is at most about six levels deep
_INT_TAG = "tag:yaml.org,2002:int"
_FLOAT_TAG = "tag:yaml.org,2002:float"
# Longer digit strings resolve as floats (inf), so int() never meets Python's 4300-digit limit.
_INT = re.compile(r"^[-+]?(?:0|[1-9][0-9]{0,3999})$")
_FLOAT = re.compile(r"""^(?:[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?
                        |[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$""", re.X)


class Loader(yaml.SafeLoader):
    """SafeLoader with decimal-only integers and ordinary float spellings."""


Loader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag not in (_INT_TAG, _FLOAT_TAG)]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
Loader.add_implicit_resolver(_INT_TAG, _INT, list("-+0123456789"))  # before floats: "10" is an int
Loader.add_implicit_resolver(_FLOAT_TAG, _FLOAT, list("-+0123456789."))


class TooDeep(yaml.YAMLError):
    def __init__(self, mark):
        super().__init__(f"nested more than {MAX_DEPTH} levels deep")
        self.problem = str(self)
        self.problem_mark = mark


def _check_depth(text: str) -> None:
    depth = 0
    for event in yaml.parse(text, Loader=Loader):
        if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
            depth += 1
            if depth > MAX_DEPTH:
                raise TooDeep(event.start_mark)
        elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
            depth -= 1


def compose_and_load(text: str):
    """(node graph, Python value) of one YAML document; raises yaml.YAMLError for anything malformed."""
    _check_depth(text)
    loader = Loader(text)
    try:
        node = loader.get_single_node()
        return node, (loader.construct_document(node) if node is not None else None)
    finally:
        loader.dispose()


def load_value(text: str):
    """One value as an override or an option writes it, e.g. `1e-6`, `[0, 0, 0]` or `tanh`."""
    return compose_and_load(text)[1]
