"""The object set: every folder of ``objects/`` with a ``spec.toml``.

Hand-written specs (YCB-style objects, the paper's test objects, fragile items, the
elastic ring) sit next to the generated specs of the graded cylinders
(:mod:`glbench.objects.family`). :func:`render_objects` produces every generated file
(the family's specs and, for every object, its meshes and URDF); :func:`generate_objects`
writes them and :func:`stale_objects` lists those whose committed copy differs.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from glbench.data import data_dir
from glbench.errors import AssetError
from glbench.io import write_atomic
from glbench.mechanism import DEFAULT_PARAMS, GLRobotParams
from glbench.objects.build import BuiltObject, build, render_object, urdf_name
from glbench.objects.family import family, family_names, render_family_spec
from glbench.objects.spec import SPEC_NAME, ObjectSpec, ObjectSpecError, load_spec, parse_spec

__all__ = [
    "OBJECTS_DIR",
    "ObjectSet",
    "generate_objects",
    "object_set",
    "render_objects",
    "stale_objects",
]

OBJECTS_DIR = data_dir("objects")


class ObjectSet:
    """The specs of ``objects_dir``, read once; objects are built on first use.

    Args:
        objects_dir: the folder holding one folder per object.
        specs: the specs by name (read from ``objects_dir`` if not given).
    """

    def __init__(self, objects_dir: Path = OBJECTS_DIR, specs: dict[str, ObjectSpec] | None = None) -> None:
        self.objects_dir = objects_dir
        if specs is None:
            specs = {}
            for folder in sorted(p for p in objects_dir.iterdir() if p.is_dir()):
                if (folder / SPEC_NAME).is_file():
                    specs[folder.name] = load_spec(folder)
        self.specs = specs
        self._built: dict[str, BuiltObject] = {}

    def names(self, category: str | None = None) -> list[str]:
        """Object names (of one category, if given), sorted."""
        return sorted(n for n, s in self.specs.items() if category is None or s.category == category)

    def spec(self, name: str) -> ObjectSpec:
        """The spec of ``name``."""
        if name not in self.specs:
            raise ObjectSpecError(name, "name", f"no such object in {self.objects_dir}")
        return self.specs[name]

    def built(self, name: str) -> BuiltObject:
        """The geometry and mass properties of ``name``."""
        if name not in self._built:
            self._built[name] = build(self.spec(name), self.objects_dir)
        return self._built[name]

    def urdf_path(self, name: str) -> Path:
        """The committed URDF of ``name``.

        Raises:
            AssetError: if it is missing (run ``glbench objects``).
        """
        spec = self.spec(name)
        path = self.objects_dir / name / urdf_name(spec)
        if not path.is_file():
            raise AssetError(f"{path} is missing: run `glbench objects` to generate it")
        return path


def object_set(objects_dir: Path = OBJECTS_DIR) -> ObjectSet:
    """The object set of ``objects_dir``."""
    return ObjectSet(objects_dir)


def _family_specs(objects_dir: Path, params: GLRobotParams) -> dict[Path, str]:
    return {objects_dir / m.name / SPEC_NAME: render_family_spec(m) for m in family(params)}


def render_objects(objects_dir: Path = OBJECTS_DIR, params: GLRobotParams = DEFAULT_PARAMS) -> dict[Path, bytes]:
    """Every generated file under ``objects_dir`` (path → content): the graded
    cylinders' specs, then every object's meshes and URDF.
    """
    files: dict[Path, bytes] = {}
    specs: dict[str, ObjectSpec] = {}
    # the hand-written specs first: a bad one is refused before the family's minutes of
    # model work (the family's folders hold generated specs, rewritten below)
    members = set(family_names())
    for folder in sorted(p for p in objects_dir.iterdir() if p.is_dir()):
        if folder.name not in members and (folder / SPEC_NAME).is_file():
            specs[folder.name] = load_spec(folder)
    generated = _family_specs(objects_dir, params)
    for path, text in generated.items():
        files[path] = text.encode()
        specs[path.parent.name] = parse_spec(path.parent.name, tomllib.loads(text), path.parent)
    for name in sorted(specs):
        for rel, data in render_object(build(specs[name], objects_dir)).items():
            files[objects_dir / name / rel] = data
    return files


def generate_objects(objects_dir: Path = OBJECTS_DIR, params: GLRobotParams = DEFAULT_PARAMS) -> list[Path]:
    """Write every generated file; nothing is written if any spec is bad."""
    files = render_objects(objects_dir, params)
    for path, data in files.items():
        write_atomic(path, data)
    return list(files)


def stale_objects(objects_dir: Path = OBJECTS_DIR, params: GLRobotParams = DEFAULT_PARAMS) -> list[Path]:
    """Generated files whose committed copy is missing or differs from a fresh generation."""
    return [p for p, data in render_objects(objects_dir, params).items() if not p.is_file() or p.read_bytes() != data]
