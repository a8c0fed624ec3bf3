"""The type stub `_core.pyi` declares every name the compiled module exports, so editors and type checkers
see the whole engine boundary."""

import ast
from pathlib import Path

from swarm_evolve import _core

STUB = Path(_core.__file__).with_name("_core.pyi")
if not STUB.exists():  # an editable or in-tree run: the stub beside the sources
    STUB = Path(__file__).parents[2] / "python" / "swarm_evolve" / "_core.pyi"


def declared() -> set[str]:
    tree = ast.parse(STUB.read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
    return names


def test_the_stub_declares_every_exported_name():
    exported = {n for n in dir(_core) if not n.startswith("_") or n == "_testing"}  # _testing: the test hooks
    assert exported - declared() == set()
    assert declared() - exported == set()
