"""The examples the web explorer offers, listed once from the shipped ``examples`` folder.

A request names an example; it never names a file. The catalogue is built at start-up from the
folder installed with the package (``epiplan/examples`` in a wheel) or, in a source checkout, the
repository's ``examples/``, plus the classic puzzles of :mod:`del_core.examples` written as model files.

>>> catalogue = Catalogue.shipped()
>>> catalogue.text("models/basic.toml").kind, "one_task" in catalogue.missions
('model', True)
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Literal

from del_core.errors import ConfigError

__all__ = ["Example", "Catalogue", "Format", "examples_folder"]

Kind = Literal["model", "structure", "smcdel", "action"]
Format = Literal["toml", "json", "smcdel"]


@dataclass(frozen=True, slots=True)
class Example:
    """One example's name (its place under ``examples/``), what it holds, its format and its text."""

    name: str
    kind: Kind
    format: Format
    text: str

    def summary(self) -> dict[str, str]:
        """The example without its text, for the page's lists."""
        return {"name": self.name, "kind": self.kind, "format": self.format}


def examples_folder() -> Path:
    """The shipped examples: inside the installed package, else the source checkout's ``examples/``."""
    packaged = resources.files("epiplan").joinpath("examples")
    if packaged.is_dir():
        return Path(str(packaged))
    return Path(__file__).resolve().parents[2] / "examples"


def _format_of(path: Path) -> Format | None:
    """An example file's format from its name (None for the Python scripts beside them)."""
    if path.name.endswith(".smcdel.txt"):
        return "smcdel"
    if path.suffix == ".toml":
        return "toml"
    return "json" if path.suffix == ".json" else None


def _kind_of(text: str, fmt: Format) -> Kind:
    from del_core.io.files import parse_document

    if fmt == "smcdel":
        return "smcdel"
    data = parse_document(text, fmt)
    if "events" in data:
        return "action"
    return "structure" if "vocabulary" in data and "worlds" not in data else "model"


def _puzzles() -> list[Example]:
    """The classic puzzles of :mod:`del_core.examples`, as TOML model files."""
    import tomli_w

    from del_core.examples import consecutive_numbers, muddy_children, three_cards
    from del_core.explicit.kripke import KripkeStructure
    from del_core.io.files import model_to_dict

    built: list[tuple[str, Callable[[], KripkeStructure]]] = [
        ("muddy_children_3", lambda: muddy_children.model(3, muddy=[1, 2])),
        ("three_cards", three_cards.model),
        ("consecutive_numbers", lambda: consecutive_numbers.model(6)),
    ]
    return [Example(f"puzzles/{name}", "model", "toml", tomli_w.dumps(model_to_dict(make())))
            for name, make in built]


class Catalogue:
    """The examples by name, and the mission files by name (``one_task`` for ``missions/one_task.toml``)."""

    def __init__(self, examples: list[Example], missions: dict[str, Path]) -> None:
        self._examples = {e.name: e for e in examples}
        self.missions = missions

    @classmethod
    def shipped(cls, folder: Path | None = None) -> Catalogue:
        """Every example of the shipped folder (models, puzzles, structures, SMCDEL files, missions)."""
        root = folder or examples_folder()
        found = _puzzles()
        for sub in ("puzzles", "models", "structures", "smcdel"):
            for path in sorted((root / sub).glob("*")):
                fmt = _format_of(path)
                if fmt is None:
                    continue
                text = path.read_text(encoding="utf-8")
                found.append(Example(f"{sub}/{path.name}", _kind_of(text, fmt), fmt, text))
        missions = {path.stem: path for path in sorted((root / "missions").glob("*.toml"))}
        return cls(found, missions)

    def examples(self) -> list[Example]:
        """Every example, in catalogue order."""
        return list(self._examples.values())

    def text(self, name: str) -> Example:
        """The example called ``name``; a :class:`ConfigError` for a name not in the catalogue."""
        try:
            return self._examples[name]
        except KeyError:
            raise ConfigError(f"unknown example {json.dumps(name)}") from None

    def mission(self, name: str) -> Path:
        """The scenario file of the mission called ``name``; a :class:`ConfigError` otherwise."""
        try:
            return self.missions[name]
        except KeyError:
            raise ConfigError(f"unknown mission {name!r} (the examples are {', '.join(self.missions)})") from None
