"""Where glbench's data lives: the top-level ``tasks/``, ``objects/`` and ``assets/`` of a
checkout (a source tree or an editable install, where ``glbench objects`` and
``glbench assets`` regenerate them), or the copies an installed wheel carries in
``glbench/_data/`` (``setup.py`` puts them there at build time).
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

__all__ = ["CHECKOUT", "PACKAGED", "DataFolder", "data_dir", "in_checkout"]

DataFolder = Literal["tasks", "objects", "assets"]
CHECKOUT = Path(__file__).resolve().parents[1]
"""The folder above the package: a checkout's root when glbench runs from one."""
PACKAGED = Path(__file__).resolve().parent / "_data"
"""The data folders of an installed wheel."""


def in_checkout() -> bool:
    """Whether glbench runs from a checkout (its ``pyproject.toml`` and data beside it)."""
    return (CHECKOUT / "pyproject.toml").is_file() and all((CHECKOUT / d).is_dir() for d in ("tasks", "objects"))


def data_dir(name: DataFolder) -> Path:
    """The folder ``name``: the checkout's when glbench runs from one, else the wheel's."""
    return (CHECKOUT if in_checkout() else PACKAGED) / name
