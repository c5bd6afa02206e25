"""Build step that pyproject.toml cannot state: the wheel carries the top-level data
folders (``tasks/``, ``objects/``, ``assets/``) as ``glbench/_data/``, where an installed
glbench finds them (:mod:`glbench.data`). A checkout keeps them where they are.
"""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

DATA_FOLDERS = ("tasks", "objects", "assets")


class BuildWithData(build_py):
    """``build_py``, then the data folders copied into the built package."""

    def run(self) -> None:
        super().run()
        root = Path(__file__).resolve().parent
        target = Path(self.build_lib) / "glbench" / "_data"
        for name in DATA_FOLDERS:
            shutil.rmtree(target / name, ignore_errors=True)
            shutil.copytree(root / name, target / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))


setup(cmdclass={"build_py": BuildWithData})
