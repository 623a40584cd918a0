"""Shared fixtures of the Python API tests: the source tree, the CLI binary, a CLI runner.

ctest sets WHEELTRACK_SOURCE_DIR, WHEELTRACK_BINARY and PYTHONPATH (python/CMakeLists.txt);
by hand: PYTHONPATH=build/python WHEELTRACK_BINARY=build/wheeltrack /usr/bin/python3 -m pytest
tests/python.
"""

import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("WHEELTRACK_SOURCE_DIR",
                                 Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("WHEELTRACK_BINARY", str(SOURCE_DIR / "build" / "wheeltrack"))
CLI_ERROR_PREFIX = "wheeltrack: error: "


def data(*parts: str) -> str:
    return str(SOURCE_DIR.joinpath("data", *parts))


def cli(*args: str, check: bool = True, **kwargs) -> subprocess.CompletedProcess:
    """Runs the wheeltrack binary; returns the completed process (text output)."""
    result = subprocess.run([BINARY, *args], capture_output=True, text=True, **kwargs)
    if check and result.returncode != 0:
        raise AssertionError(f"wheeltrack {' '.join(args)} exited {result.returncode}: "
                             f"{result.stderr}")
    return result


def cli_error(*args: str) -> str:
    """The one-line message of a CLI run that must fail with exit 2 (bad input)."""
    result = cli(*args, check=False)
    assert result.returncode == 2, result.stderr
    line = result.stderr.strip().splitlines()[-1]
    assert line.startswith(CLI_ERROR_PREFIX), line
    return line[len(CLI_ERROR_PREFIX):]


@pytest.fixture(scope="session")
def twin_case_file() -> str:
    return data("cases", "twin-short.toml")


@pytest.fixture(scope="session")
def paper_case_file() -> str:
    return data("cases", "paper-60kmh.toml")
