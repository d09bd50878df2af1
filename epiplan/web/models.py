"""The Models page's work on text from a request: read a model, a knowledge or belief structure or an SMCDEL file,
check a formula, draw the picture, announce a formula or apply an action model.

Every function takes the text and its format and returns JSON-ready data; bad input raises an
:class:`~del_core.errors.EpiplanError` whose message is the one the command line prints. Nothing is kept
between requests: an update returns the new model as text, which the page sends back with the next
request (so undo is the page going back to the text it had).

>>> answer = check(EXAMPLE, "toml", "K[a] p")
>>> answer["holds"], answer["worlds"]
(False, {'w': False, 'v': False})
>>> update(EXAMPLE, "toml", announce="p")["model"].count("[worlds]")
1
"""

from __future__ import annotations

import io
import threading
from typing import Any

from del_core.backend import EpistemicModel
from del_core.errors import ConfigError
from del_core.explicit.explain import explain
from del_core.explicit.kripke import KripkeStructure
from del_core.explicit.models import KripkeModel
from del_core.io.files import action_from_dict, model_from_dict, model_to_dict, parse_document
from del_core.language.parsing import parse
from del_core.symbolic.belief import BeliefStructure
from del_core.symbolic.files import (
    Structure,
    belief_structure_from_dict,
    is_belief_document,
    is_structure_document,
    structure_from_dict,
    structure_to_dict,
)
from del_core.symbolic.structure import KnowledgeStructure
from epiplan.web.examples import Format

__all__ = ["FORMATS", "MAX_PICTURE_WORLDS", "load", "check", "picture", "update", "EXAMPLE"]

FORMATS: tuple[str, ...] = ("toml", "json", "smcdel")
SOURCE = "<model>"
"""How messages name the text of a request (the command line names the file)."""

EXAMPLE = 'agents = ["a"]\ndesignated = ["w"]\n[worlds]\nw = ["p"]\nv = []\n[knowledge]\na = [["w", "v"]]\n'

_DRAWING = threading.Lock()  # matplotlib's text measuring and font caches are not made for threads


def _format(fmt: str) -> Format:
    if fmt not in FORMATS:
        raise ConfigError(f"unknown format {fmt!r} (use {', '.join(FORMATS)})")
    return fmt  # type: ignore[return-value]


def load(text: str, fmt: str) -> KripkeModel | Structure:
    """The explicit model or the knowledge or belief structure the text describes (an SMCDEL file: its
    structure)."""
    if _format(fmt) == "smcdel":
        from del_core.smcdel.parsing import parse_smcdel
        from del_core.smcdel.translate import translate_file

        translated = translate_file(parse_smcdel(text, SOURCE))
        return KnowledgeStructure(translated.vocabulary, translated.law, translated.observables)
    data = parse_document(text, fmt, SOURCE)
    if is_belief_document(data):
        return belief_structure_from_dict(data, SOURCE)
    if is_structure_document(data):
        return structure_from_dict(data, SOURCE)
    return model_from_dict(data, SOURCE)


def check(text: str, fmt: str, formula_text: str) -> dict[str, Any]:
    """``{"holds", "worlds", "explanations"}`` for a model (as ``epiplan check --json --explain-true``
    computes them, at the designated worlds); ``{"holds", "states", "state"}`` for a structure: at its
    state, or valid on every state when it has none."""
    loaded = load(text, fmt)
    formula = parse(formula_text)
    if not isinstance(loaded, KripkeModel):
        model: EpistemicModel = loaded  # holds at its point: the state, else every state
        return {"formula": str(formula), "holds": model.holds(formula), "states": len(model.extension(formula)),
                "of": len(model), "state": None if loaded.state is None else sorted(loaded.state)}
    vector = loaded.truth_vector(formula)
    worlds = {str(w): bool(vector[i]) for i, w in enumerate(loaded.worlds)}
    designated = [str(w) for w in loaded.designated]
    return {"formula": str(formula), "holds": all(worlds[w] for w in designated), "worlds": worlds,
            "explanations": [explain(loaded, formula, w).to_dict() for w in designated]}


def _svg(model: KripkeStructure) -> str:
    import matplotlib

    from del_core.io.render import draw_picture, model_picture

    picture_data = model_picture(model)
    with _DRAWING, matplotlib.rc_context({"svg.hashsalt": "epiplan-web"}):
        figure = draw_picture(picture_data)
        out = io.StringIO()
        figure.savefig(out, format="svg", metadata={"Date": None})
    return out.getvalue()


MAX_PICTURE_WORLDS = 64
"""Most worlds the page draws (a larger picture takes seconds to lay out and cannot be read)."""


def picture(text: str, fmt: str) -> dict[str, Any]:
    """``{"svg", "worlds", "designated", "explicit"}``: the picture of ``epiplan render`` (a structure
    drawn as its explicit model), its boxes ``box-K`` in world order; ``{"svg": None, "note"}`` when
    there are more than :data:`MAX_PICTURE_WORLDS` worlds."""
    loaded = load(text, fmt)
    explicit = isinstance(loaded, KripkeModel)
    size = len(loaded)
    if size > MAX_PICTURE_WORLDS:
        what = "worlds" if explicit else "states"
        return {"svg": None, "note": f"{size} {what}: the page draws at most {MAX_PICTURE_WORLDS}",
                "worlds": [], "designated": [], "explicit": explicit}
    model = loaded if isinstance(loaded, KripkeModel) else loaded.to_model()
    return {"svg": _svg(model), "worlds": [str(w) for w in model.worlds],
            "designated": [str(w) for w in model.designated], "explicit": explicit}


def _as_text(data: dict[str, Any], fmt: Format) -> str:
    import json

    import tomli_w

    return json.dumps(data, indent=2, ensure_ascii=False) + "\n" if fmt == "json" else tomli_w.dumps(data)


def update(text: str, fmt: str, *, announce: str | None = None, action: str | None = None,
           action_format: str = "toml") -> dict[str, Any]:
    """The model after the public announcement of ``announce`` or the product update with the action
    model in the text ``action``: ``{"model": TEXT, "format", "size"}`` (an SMCDEL file comes back as a
    knowledge-structure TOML file)."""
    if (announce is None) == (action is None):
        raise ConfigError("give a formula to announce or an action model, not both")
    loaded = load(text, fmt)
    if announce is not None:
        result = loaded.announce(parse(announce))
    else:
        action_fmt = _format(action_format)
        if action_fmt == "smcdel":
            raise ConfigError("an action model is a TOML or JSON file")
        act = action_from_dict(parse_document(action or "", action_fmt, "<action>"), "<action>")
        result = loaded.update(act)
    out_fmt: Format = "toml" if fmt == "smcdel" else _format(fmt)
    if isinstance(result, BeliefStructure):
        raise ConfigError("a belief structure is not written back as text yet: check and draw it instead")
    data = structure_to_dict(result) if isinstance(result, KnowledgeStructure) else model_to_dict(result)
    return {"model": _as_text(data, out_fmt), "format": out_fmt, "size": len(result)}
