"""Every name the README (and docs/*.md) imports in its Python code blocks still imports (issue 24: the moves keep
the public names users import today).

The names come from the documents themselves: each fenced ``python`` block is parsed with :mod:`ast` and every
``import lfd...`` and ``from lfd... import name`` statement in it is one case, named ``module:name``.
"""

from __future__ import annotations

import ast
import importlib
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCUMENTS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK = re.compile(r"^```python[^\n]*\n(.*?)^```", re.S | re.M)


def _imported(text: str, where: str) -> list[tuple[str, str | None]]:
    """(module, name) for each lfd name the Python blocks of ``text`` import; name None for ``import lfd.x``."""
    found = []
    for number, block in enumerate(BLOCK.findall(text)):
        try:
            tree = ast.parse(block)
        except SyntaxError as error:
            raise AssertionError(f"{where}: Python block {number} does not parse: {error}") from None
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                found.extend((alias.name, None) for alias in node.names if alias.name.split(".")[0] == "lfd")
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and (node.module or "").split(".")[0] == "lfd":
                found.extend((node.module, alias.name) for alias in node.names)
    return found


NAMES = sorted({name for document in DOCUMENTS
                for name in _imported(document.read_text(), document.name)}, key=str)


def _referenced(text: str) -> set[str]:
    """Every dotted ``lfd.a.b`` the Python blocks of ``text`` reach through attributes (``lfd.sampling.sample_set``)."""
    found = set()
    for block in BLOCK.findall(text):
        for node in ast.walk(ast.parse(block)):
            parts = []
            while isinstance(node, ast.Attribute):
                parts.append(node.attr)
                node = node.value
            if parts and isinstance(node, ast.Name) and node.id == "lfd":
                found.add(".".join(["lfd", *reversed(parts)]))
    return found


REFERENCES = sorted({name for document in DOCUMENTS for name in _referenced(document.read_text())})


def test_the_readme_blocks_are_read():
    """The parse finds the README's imports (its quick start reads LASA and fits soft-DTW)."""
    assert len(NAMES) >= 10
    assert {("lfd", None), ("lfd.datasets", "load_lasa"), ("lfd.align", "SoftDTW")} <= set(NAMES)


def test_an_import_statement_is_read_from_a_python_block_only():
    text = "```python\nimport lfd.retime\nfrom lfd.align import GMR, DBA\n```\n```bash\nfrom lfd import x\n```\n"
    assert _imported(text, "probe") == [("lfd.retime", None), ("lfd.align", "GMR"), ("lfd.align", "DBA")]


def _missing(module: str, name: str | None) -> str | None:
    """Why ``import module`` / ``from module import name`` fails, or None when it imports."""
    try:
        package = importlib.import_module(module)
    except ImportError as error:
        return f"documented `import {module}` fails: {error}"
    if name is None or hasattr(package, name):
        return None
    try:
        importlib.import_module(f"{module}.{name}")  # ``from lfd import retime``: a submodule
    except ImportError:
        return f"documented `from {module} import {name}`: {module} has no {name}"
    return None


def test_a_missing_name_is_named():
    assert _missing("lfd.align", "NoSuchAligner") == "documented `from lfd.align import NoSuchAligner`: lfd.align " \
        "has no NoSuchAligner"
    assert _missing("lfd.no_such_module", None).startswith("documented `import lfd.no_such_module` fails")
    assert _missing("lfd", "retime") is None and _missing("lfd.align", "GMR") is None


@pytest.mark.parametrize("module, name", NAMES, ids=[f"{module}:{name}" if name else module for module, name in NAMES])
def test_every_documented_name_imports(module, name):
    problem = _missing(module, name)
    assert problem is None, problem


def test_an_attribute_reference_is_read_whole():
    text = "```python\nimport lfd\nsets = lfd.sampling.sample_set(demos, 0.01).demos[0].x\n```\n"
    assert _referenced(text) == {"lfd.sampling.sample_set", "lfd.sampling"}


@pytest.mark.parametrize("dotted", REFERENCES)
def test_every_documented_attribute_path_resolves(dotted):
    """``lfd.a.b`` as user code reaches it: the longest importable module prefix, then its attributes."""
    parts = dotted.split(".")
    cut = max(cut for cut in range(1, len(parts) + 1) if _missing(".".join(parts[:cut]), None) is None)
    value = importlib.import_module(".".join(parts[:cut]))
    for index in range(cut, len(parts)):
        assert hasattr(value, parts[index]), f"documented `{dotted}`: {'.'.join(parts[:index])} has no {parts[index]}"
        value = getattr(value, parts[index])
