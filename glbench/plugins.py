"""Registries, and how plugins reach them.

Each registry maps a name to an object, or to the import path ``"module:attr"`` of one,
resolved on first use: registering imports nothing. A registry also finds the entry
points of its group (``glbench.<group>``, e.g. ``glbench.grippers``: ``name =
"module:attr"``) the first time it is asked for its names or an unknown name; a module
given to the command line's ``--plugin`` is imported, and registers what it brings when
it is (:func:`load_plugins`).
"""

from __future__ import annotations

import importlib
import importlib.metadata
from collections.abc import Iterable, Iterator
from typing import Generic, TypeVar

from glbench.errors import ParameterError

__all__ = ["Registry", "load_plugins", "loaded_plugins", "resolve"]

T = TypeVar("T")

_PLUGINS: list[str] = []


def resolve(path: str) -> object:
    """The object at ``"module:attr"`` (``attr`` may be dotted).

    Raises:
        ParameterError: if the path is malformed, the module cannot be imported or it
            has no such attribute.
    """
    module, sep, attr = path.partition(":")
    if not (module and sep and attr):
        raise ParameterError("plugin", f"must be 'module:attr', got {path!r}")
    try:
        obj: object = importlib.import_module(module)
    except ImportError as exc:
        raise ParameterError("plugin", f"cannot import {module!r} (from {path!r}): {exc}") from None
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise ParameterError("plugin", f"{module!r} has no {attr!r} (from {path!r})")
        obj = getattr(obj, part)
    return obj


class Registry(Generic[T]):
    """Named objects of one kind (``what``), extensible through entry-point group
    ``glbench.<group>``.
    """

    def __init__(self, group: str, what: str) -> None:
        self.group = f"glbench.{group}"
        self.what = what
        self._items: dict[str, T | str] = {}
        self._entry_points_read = False

    def register(self, name: str, target: T | str, *, replace: bool = False) -> None:
        """Register ``target`` (an object, or its ``"module:attr"`` path) as ``name``.

        Raises:
            ParameterError: if ``name`` is empty, has a ``/`` or is taken (unless ``replace``).
        """
        if not isinstance(name, str) or not name or "/" in name or name != name.strip():
            raise ParameterError(self.what, f"a {self.what} name must be a non-empty string without '/', got {name!r}")
        if name in self._items and not replace:
            raise ParameterError(self.what, f"a {self.what} named {name!r} is registered already")
        self._items[name] = target

    def unregister(self, name: str) -> None:
        """Remove ``name`` (tests and plugins that replace a built-in)."""
        self._items.pop(name, None)

    def _read_entry_points(self) -> None:
        if self._entry_points_read:
            return
        self._entry_points_read = True
        for ep in importlib.metadata.entry_points(group=self.group):
            if ep.name not in self._items:
                self._items[ep.name] = ep.value

    def names(self) -> list[str]:
        """Every registered name, entry points included, in registration order."""
        self._read_entry_points()
        return list(self._items)

    def __getitem__(self, name: str) -> T:
        return self.get(name)

    def __len__(self) -> int:
        return len(self.names())

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and name in self.names()

    def get(self, name: str, field: str | None = None) -> T:
        """The object registered as ``name`` (its import path resolved, once).

        Raises:
            ParameterError: naming ``field`` (default: the registry's ``what``) for an
                unknown name, listing the known ones.
        """
        if name not in self._items:
            self._read_entry_points()
        if name not in self._items:
            known = ", ".join(self.names())
            raise ParameterError(field or self.what, f"unknown {self.what} {name!r} (known: {known})")
        item = self._items[name]
        if isinstance(item, str):
            item = resolve(item)  # type: ignore[assignment]
            self._items[name] = item
        return item  # type: ignore[return-value]


def load_plugins(modules: Iterable[str]) -> None:
    """Import each plugin module (it registers what it brings); remembered, so that the
    runner's worker processes import them too (:func:`loaded_plugins`).

    Raises:
        ParameterError: naming ``plugin``, if a module cannot be imported.
    """
    for module in modules:
        if module in _PLUGINS:
            continue
        if not all(part.isidentifier() for part in module.split(".")):
            raise ParameterError("plugin", f"must be a module's dotted name (as `import` takes it), got {module!r}")
        try:
            importlib.import_module(module)
        except ImportError as exc:
            raise ParameterError("plugin", f"cannot import plugin module {module!r}: {exc}") from None
        _PLUGINS.append(module)


def loaded_plugins() -> list[str]:
    """The plugin modules imported so far, in order."""
    return list(_PLUGINS)
