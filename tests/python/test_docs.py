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


def test_cmake_install_gives_an_importable_package(tmp_path):
    """docs/python.md's install command: the package under P/lib/python3/dist-packages."""
    import os
    import shutil
    import subprocess
    import sys
    from conftest import BINARY
    cmake = shutil.which("cmake")
    build = os.path.dirname(BINARY)
    subprocess.run([cmake, "--install", build, "--prefix", str(tmp_path)], check=True,
                   capture_output=True)
    site = tmp_path / "lib" / "python3" / "dist-packages"
    code = ("import wheeltrack as wt, sys; assert wt.__file__.startswith(sys.argv[1]); "
            "print(wt.Case.load(sys.argv[2]).name)")
    out = subprocess.run([sys.executable, "-c", code, str(site),
                          str(SOURCE_DIR / "data" / "cases" / "twin-short.toml")],
                         env=dict(os.environ, PYTHONPATH=str(site)), check=True,
                         capture_output=True, text=True).stdout
    assert out.strip() == "twin-short"
    assert (site / "wheeltrack" / "py.typed").exists()
    assert (site / "wheeltrack" / "__init__.pyi").exists()
