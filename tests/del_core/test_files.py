"""Model files: TOML and JSON round trips, and an error for every malformed input."""

import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

from del_core import ModelFileError
from del_core.examples import muddy_children, three_cards
from del_core.io.files import load_model, model_from_dict, model_to_dict, save_model
from tests.strategies import BASIC_MODEL, formulas, kripke_models

# The schema's example file, with the atom written without a space (atoms are normalised).
EXAMPLE = BASIC_MODEL.read_text().replace("status(ugv1, exploring)", "status(ugv1,exploring)")


def test_load_example_toml(tmp_path):
    path = tmp_path / "m.toml"
    path.write_text(EXAMPLE)
    m = load_model(path)
    assert m.size == 3 and m.agents == ("a", "b") and m.designated == ("w1",)
    assert m.holds("status(ugv1, exploring) & K[a] p & B[a] status(ugv1,exploring)")
    assert m.frame_properties("a").logic == "S5" and m.frame_properties("b").logic == "S4"


@pytest.mark.parametrize("suffix", [".toml", ".json"])
def test_round_trip_preserves_the_model(tmp_path, suffix):
    source = tmp_path / "m.toml"
    source.write_text(EXAMPLE)
    m = load_model(source)
    out = tmp_path / f"out{suffix}"
    save_model(m, out)
    again = load_model(out)
    assert model_to_dict(again) == model_to_dict(m)
    for f in ["K[a] p", "B[a] status(ugv1, exploring)", "C[a,b] p", "M[b] ~p"]:
        assert again.extension(f) == m.extension(f)


@settings(suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(kripke_models(), formulas(max_leaves=6))
def test_random_models_survive_the_dict_round_trip(model, formula):
    again = model_from_dict(json.loads(json.dumps(model_to_dict(model))))
    assert np.array_equal(again.truth_vector(formula), model.truth_vector(formula))


def test_library_models_round_trip(tmp_path):
    for m in (three_cards.model(), muddy_children.model(3, [1, 3])):
        save_model(m, tmp_path / "x.toml")
        again = load_model(tmp_path / "x.toml")
        assert again.extension("C[a,b] true" if "a" in m.agents else "K[c1] m1") == \
            m.extension("C[a,b] true" if "a" in m.agents else "K[c1] m1")


BASE = {
    "agents": ["a"],
    "designated": ["w1"],
    "worlds": {"w1": ["p"], "w2": []},
    "knowledge": {"a": [["w1", "w2"]]},
}


def variant(**changes):
    data = json.loads(json.dumps(BASE))
    for key, value in changes.items():
        if value is None:
            data.pop(key)
        else:
            data[key] = value
    return data


@pytest.mark.parametrize(("data", "key", "problem"), [
    (variant(knowledge={"a": [["w1", "w2"], ["w2"]]}), "knowledge.a", "'w2' is in two blocks"),
    (variant(knowledge={"a": [["w1"]]}), "knowledge.a", "'w2' is in no block"),
    (variant(knowledge={"a": {"edges": [["w1", "w9"]]}}), "knowledge.a.edges[0]", "unknown world 'w9'"),
    (variant(knowledge={"a": {"edges": [["w1"]]}}), "knowledge.a.edges[0]", "[from, to] pair"),
    (variant(knowledge={"a": [["w1", "w2"]], "z": [["w1", "w2"]]}), "knowledge.z", "unknown agent 'z'"),
    (variant(knowledge={}), "knowledge.a", "no knowledge relation"),
    (variant(plausibility={"a": {"w1": "high", "w2": 0}}), "plausibility.a.w1", "must be an integer"),
    (variant(plausibility={"a": {"w1": 1.5, "w2": 0}}), "plausibility.a.w1", "must be an integer"),
    (variant(plausibility={"a": {"w1": True, "w2": 0}}), "plausibility.a.w1", "must be an integer"),
    (variant(plausibility={"a": {"w1": 0}}), "plausibility.a", "no rank for world 'w2'"),
    (variant(plausibility={"a": {"w1": 0, "w2": 0, "w3": 1}}), "plausibility.a.w3", "unknown world"),
    (variant(plausibility={"b": {"w1": 0, "w2": 0}}), "plausibility.b", "unknown agent 'b'"),
    (variant(worlds={"w1": ["p q"], "w2": []}), "worlds.w1[0]", "bad atom 'p q'"),
    (variant(worlds={"w1": "p", "w2": []}), "worlds.w1", "list of atoms"),
    (variant(worlds={}), "worlds", "at least one world"),
    (variant(designated=["w7"]), "designated", "unknown world 'w7'"),
    (variant(designated=None), "designated", "missing key"),
    (variant(agents=["a", "a"]), "agents", "listed twice"),
    (variant(agents="a"), "agents", "list of names"),
    (variant(extra=1), "extra", "unknown key"),
    (variant(belief={"a": {"edges": [["w1", "w1"]]}}, plausibility={"a": {"w1": 0, "w2": 0}}), "belief.a",
     "both plausibility ranks and a belief relation"),
])
def test_every_malformed_model_gets_a_clear_error(data, key, problem):
    with pytest.raises(ModelFileError) as info:
        model_from_dict(data, "model.toml")
    err = info.value
    assert err.key == key and problem in err.problem
    assert str(err).startswith("model.toml: key ")


def test_file_level_errors(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("agents = [")
    with pytest.raises(ModelFileError, match="bad.toml: invalid TOML"):
        load_model(bad)
    js = tmp_path / "bad.json"
    js.write_text("{")
    with pytest.raises(ModelFileError, match="invalid JSON"):
        load_model(js)
    with pytest.raises(ModelFileError, match="unknown file type"):
        load_model(tmp_path / "model.yaml")
    with pytest.raises(ModelFileError, match="cannot read"):
        load_model(tmp_path / "missing.toml")
    arr = tmp_path / "list.json"
    arr.write_text("[1, 2]")
    with pytest.raises(ModelFileError, match="top level"):
        load_model(arr)
