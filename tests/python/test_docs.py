"""docs/python.md documents every public name of the type hints, and the hints match the
module."""

import ast
import re

import wheeltrack as wt
from conftest import SOURCE_DIR

STUB = SOURCE_DIR / "python" / "wheeltrack" / "__init__.pyi"
DOC = SOURCE_DIR / "docs" / "python.md"
TYPE_ALIASES = {"FloatArray", "ComplexArray"}


def public_names():
    """Top-level classes and functions of the stub, and Class.member for their members."""
    names = []
    for node in ast.parse(STUB.read_text()).body:
        if isinstance(node, ast.FunctionDef) and not node.name.startswith("_"):
            names.append(node.name)
        elif isinstance(node, ast.ClassDef):
            names.append(node.name)
            for member in node.body:
                name = (member.name if isinstance(member, ast.FunctionDef) else
                        member.target.id if isinstance(member, ast.AnnAssign) else None)
                if name and not name.startswith("_"):
                    names.append(f"{node.name}.{name}")
    return names


def test_every_public_name_is_documented():
    text = DOC.read_text()
    missing = [n for n in public_names() if not re.search(r"`" + re.escape(n) + r"[`(]", text)]
    assert missing == []


def test_the_stub_matches_the_module():
    top = {n for n in public_names() if "." not in n}
    assert top == set(wt.__all__)
    for name in public_names():
        owner, _, member = name.partition(".")
        assert hasattr(getattr(wt, owner), member) if member and owner != "Fit" else True, name
    fit_attributes = {n.split(".")[1] for n in public_names() if n.startswith("Fit.")}
    source = (SOURCE_DIR / "python" / "wheeltrack" / "__init__.py").read_text()
    for attribute in fit_attributes:
        assert f"self.{attribute}" in source, attribute


def test_docstrings_are_there():
    for name in wt.__all__:
        assert getattr(wt, name).__doc__, name
    for member in ("load", "from_dict", "set", "get", "to_dict"):
        assert getattr(wt.Case, member).__doc__, member
    for member in ("time", "channels", "units", "contact_force", "save"):
        assert getattr(wt.Result, member).__doc__, member
