"""Reading our YAML data with errors that name the file and the key.

Scenes, rubrics and mistake headers are data edited by TAs; a typo must end in one line such as
``scenes/shadow-mapping/scene.yaml: poses.canonical[2].eye: expected 3 numbers, got 'up'``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import yaml

from grader.errors import ConfigError

_MISSING: Any = object()


def load_yaml(path: Path) -> Any:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read ({exc.strerror})") from exc
    try:
        # libyaml's parser when PyYAML has it: the scene file parsed 4x faster
        return yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: not valid YAML ({exc})".replace("\n", " ")) from exc


class Node:
    """A mapping read from a file; each accessor checks a type, ``done()`` rejects unknown keys."""

    def __init__(self, data: Any, file: Path | str, key: str = "") -> None:
        if not isinstance(data, dict):
            raise ConfigError(
                f"{file}: {key or 'top level'}: expected a mapping, got {_show(data)}"
            )
        self.data: dict[str, Any] = data
        self.file = file
        self.key = key
        self.used: set[str] = set()

    def where(self, name: str) -> str:
        return f"{self.key}.{name}" if self.key else name

    def error(self, name: str, message: str) -> ConfigError:
        return ConfigError(f"{self.file}: {self.where(name)}: {message}")

    def has(self, name: str) -> bool:
        return name in self.data

    def raw(self, name: str, default: Any = _MISSING) -> Any:
        if name not in self.data:
            if default is _MISSING:
                import difflib

                near = difflib.get_close_matches(
                    name, [k for k in self.data if isinstance(k, str)], 1
                )
                raise self.error(name, "missing" + (f" (is {near[0]!r} a typo?)" if near else ""))
            return default
        self.used.add(name)
        return self.data[name]

    def text(self, name: str, default: Any = _MISSING) -> Any:
        value = self.raw(name, default)
        if value is not default and not isinstance(value, str):
            raise self.error(name, f"expected text, got {_show(value)}")
        return value

    def num(
        self, name: str, default: Any = _MISSING, *, lo: float = -math.inf, hi: float = math.inf
    ) -> Any:
        value = self.raw(name, default)
        if value is default:
            return value
        if (
            isinstance(value, bool)
            or not isinstance(value, int | float)
            or not math.isfinite(value)
        ):
            raise self.error(name, f"expected a number, got {_show(value)}")
        if not lo <= value <= hi:
            raise self.error(name, f"{value} is outside [{lo}, {hi}]")
        return float(value)

    def whole(self, name: str, default: Any = _MISSING, *, lo: int = 0, hi: int = 1 << 30) -> Any:
        value = self.raw(name, default)
        if value is default:
            return value
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(name, f"expected a whole number, got {_show(value)}")
        if not lo <= value <= hi:
            raise self.error(name, f"{value} is outside [{lo}, {hi}]")
        return value

    def flag(self, name: str, default: Any = _MISSING) -> Any:
        value = self.raw(name, default)
        if value is not default and not isinstance(value, bool):
            raise self.error(name, f"expected true or false, got {_show(value)}")
        return value

    def vec(self, name: str, n: int = 3, default: Any = _MISSING) -> Any:
        value = self.raw(name, default)
        if value is default:
            return value
        return as_vec(value, n, self.file, self.where(name))

    def choice(self, name: str, options: tuple[str, ...], default: Any = _MISSING) -> Any:
        value = self.text(name, default)
        if value is not default and value not in options:
            raise self.error(name, f"expected one of {', '.join(options)}, got {value!r}")
        return value

    def node(self, name: str, default: Any = _MISSING) -> Any:
        value = self.raw(name, default)
        if value is default:
            return value
        return Node(value, self.file, self.where(name))

    def nodes(self, name: str, default: Any = _MISSING) -> Any:
        value = self.raw(name, default)
        if value is default:
            return value
        if not isinstance(value, list):
            raise self.error(name, f"expected a list, got {_show(value)}")
        return [Node(v, self.file, f"{self.where(name)}[{i}]") for i, v in enumerate(value)]

    def done(self) -> None:
        unknown = sorted(set(self.data) - self.used)
        if unknown:
            raise self.error(
                unknown[0], f"unknown key (known here: {', '.join(sorted(self.used))})"
            )


def as_vec(value: Any, n: int, file: Path | str, where: str) -> tuple[float, ...]:
    ok = isinstance(value, list | tuple) and len(value) == n
    ok = ok and all(
        isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in value
    )
    if not ok:
        raise ConfigError(f"{file}: {where}: expected {n} numbers, got {_show(value)}")
    return tuple(float(v) for v in value)


def _show(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."
