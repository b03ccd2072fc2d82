"""The `deformseg` binary the Python tests run beside the package: `DEFORMSEG_CLI`, or the
release build; a test that needs it is skipped, saying so, when it is not built."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any, Dict

import pytest

ROOT = Path(__file__).resolve().parents[2]


def cli() -> str:
    binary = os.environ.get("DEFORMSEG_CLI", str(ROOT / "target" / "release" / "deformseg"))
    if not Path(binary).exists():
        pytest.skip(f"the deformseg binary is not built at {binary}")
    return binary


def cli_boundaries(path: Path, *flags: str) -> list[int]:
    """The boundaries `deformseg segment PATH --json --method auto FLAGS` prints."""
    printed = subprocess.run(
        [cli(), "segment", str(path), "--json", "--method", "auto", *flags],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    boundaries: list[int] = json.loads(printed)["boundaries"]
    return boundaries


def cli_info(path: Path) -> Dict[str, Any]:
    """What `deformseg info PATH --json` prints."""
    printed = subprocess.run([cli(), "info", str(path), "--json"], check=True, capture_output=True, text=True).stdout
    described: Dict[str, Any] = json.loads(printed)
    return described
