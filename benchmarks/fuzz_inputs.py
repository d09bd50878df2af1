"""Hostile inputs: random model files, mutated SMCDEL files and random mission files through the command.

Each input goes through ``epiplan.cli.main`` in this process (as ``epiplan check FILE FORMULA``,
``epiplan check FILE.smcdel.txt`` or ``epiplan sim run FILE --method ideal``). An input passes when the
command returns 0, 1 or 2, says one error line on stderr when it returns 2 (a syntax error may add the
offending line and a caret under the place), raises nothing, and takes under 60 s. Prints, per kind,
the inputs, the exit statuses, the failures (the first few) and the slowest input's time. Model
documents mix valid and invalid keys and values, or are an example with one key deleted or replaced
(TOML or JSON); SMCDEL files are the examples with
random characters deleted, repeated or replaced; missions are the strategy of
``tests/robotics/test_random_missions.py`` (small worlds, short time limits).

    python benchmarks/fuzz_inputs.py [--n 5000] [--missions 1000] [--seed 0]
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import importlib.util
import io
import json
import tempfile
import time
import tomllib
from collections.abc import Callable, Iterator
from pathlib import Path

import tomli_w
from hypothesis import HealthCheck, given, seed, settings
from hypothesis import strategies as st

from epiplan.cli import main as epiplan

ROOT = Path(__file__).resolve().parents[1]
LIMIT_S = 60.0

_NAMES = st.one_of(st.sampled_from(["w1", "w2", "w3", "a", "b", "p", "q"]), st.text(max_size=3))
_JUNK = st.one_of(st.integers(-2, 3), st.floats(allow_nan=False), st.booleans(), st.text(max_size=5),
                  st.lists(st.integers(), max_size=2))
_ATOMS = st.lists(st.one_of(st.sampled_from(["p", "q", "status(ugv1, exploring)", "p(", "K[a] p"]), _JUNK),
                  max_size=3)
_PARTITION = st.lists(st.lists(_NAMES, max_size=3), max_size=3)
MODELS = st.fixed_dictionaries({}, optional={
    "agents": st.one_of(st.lists(st.sampled_from(["a", "b", "c", "", "1x"]), max_size=3), _JUNK),
    "designated": st.one_of(st.lists(_NAMES, max_size=2), _JUNK),
    "worlds": st.one_of(st.dictionaries(_NAMES, st.one_of(_ATOMS, _JUNK), max_size=4), _JUNK),
    "knowledge": st.one_of(st.dictionaries(st.sampled_from(["a", "b", "z"]), st.one_of(
        _PARTITION, st.fixed_dictionaries({"edges": st.lists(st.lists(_NAMES, max_size=3), max_size=4)}), _JUNK),
        max_size=3), _JUNK),
    "plausibility": st.one_of(st.dictionaries(st.sampled_from(["a", "b"]), st.one_of(
        st.dictionaries(_NAMES, st.one_of(st.integers(-1, 3), _JUNK), max_size=3), _JUNK), max_size=2), _JUNK),
    "extra": _JUNK,
})
_EXAMPLES = [tomllib.loads(path.read_text(encoding="utf-8"))
             for path in sorted((ROOT / "examples" / "models").glob("*.toml"))]


@st.composite
def edited_models(draw: st.DrawFn) -> dict:
    """An example model with one top-level key deleted or replaced, or left as it is."""
    document = dict(_EXAMPLES[draw(st.integers(0, len(_EXAMPLES) - 1))])
    key = draw(st.sampled_from(sorted(document)))
    edit = draw(st.sampled_from(["keep", "delete", "replace"]))
    if edit == "delete":
        del document[key]
    elif edit == "replace":
        document[key] = draw(MODELS).get(key, draw(_JUNK))
    return document


FORMULAS = st.sampled_from(["K[a] p", "p & ~q", "C[a,b] p", "[!p] K[b] p", "B[a] q", "K[z] p", "p(", "", "K[a]"])
_SMCDEL = sorted((ROOT / "examples" / "smcdel").glob("*.smcdel.txt"))


@st.composite
def smcdel_texts(draw: st.DrawFn) -> str:
    """An SMCDEL example with a few random edits."""
    text = _SMCDEL[draw(st.integers(0, len(_SMCDEL) - 1))].read_text(encoding="utf-8")
    for _ in range(draw(st.integers(1, 4))):
        at = draw(st.integers(0, max(len(text) - 1, 0)))
        edit = draw(st.sampled_from(["delete", "repeat", "replace"]))
        chunk = text[at:at + draw(st.integers(1, 8))]
        text = (text[:at] + text[at + len(chunk):] if edit == "delete" else
                text[:at] + chunk * draw(st.integers(2, 50)) + text[at:] if edit == "repeat" else
                text[:at] + draw(st.text(alphabet="()[]{}&|~!?:,;01234pqK ", max_size=4)) + text[at + len(chunk):])
    return text


def _missions() -> st.SearchStrategy[dict]:
    path = ROOT / "tests" / "robotics" / "test_random_missions.py"
    spec = importlib.util.spec_from_file_location("random_missions", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.MISSIONS


def _one_error(lines: list[str]) -> bool:
    """One ``epiplan ...: error: ...`` line, optionally followed by the offending source line and a caret
    under the error (as syntax errors show it), and no traceback."""
    return (bool(lines) and lines[0].startswith("epiplan") and ": error: " in lines[0]
            and (len(lines) == 1 or (len(lines) == 3 and lines[2].strip() == "^")))


class Tally:
    """Exit statuses, failures and the slowest run of one kind of input."""

    def __init__(self) -> None:
        self.statuses: collections.Counter[str] = collections.Counter()
        self.failures: list[str] = []
        self.slowest = 0.0

    def run(self, argv: list[str]) -> None:
        err = io.StringIO()
        start = time.perf_counter()
        try:
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                status = epiplan(argv)
        except BaseException as exc:  # noqa: BLE001 - anything escaping the command is a failure
            status, why = None, f"{type(exc).__name__}: {exc}"[:200]
        else:
            text = err.getvalue()
            lines = text.strip().splitlines()
            why = None if status in (0, 1) or (status == 2 and _one_error(lines)) else \
                f"status {status}, stderr {len(lines)} lines: {text[:200]!r}"
        elapsed = time.perf_counter() - start
        self.slowest = max(self.slowest, elapsed)
        if elapsed > LIMIT_S:
            why = f"took {elapsed:.0f} s"
        self.statuses[str(status)] += 1
        if why is not None:
            self.failures.append(f"{argv[:2]}: {why}")

    def line(self, kind: str) -> str:
        shown = " ".join(f"exit {k}: {v}" for k, v in sorted(self.statuses.items()))
        return (f"{kind:<9} {sum(self.statuses.values()):>6} inputs  {shown:<36} failures {len(self.failures):>4}  "
                f"slowest {self.slowest:6.2f} s")


def _drive(strategy: st.SearchStrategy, n: int, rng_seed: int, consume: Callable[..., None]) -> None:
    @seed(rng_seed)
    @settings(max_examples=n, database=None, deadline=None, suppress_health_check=list(HealthCheck))
    @given(strategy)
    def run(value: object) -> None:
        consume(value)

    run()


@contextlib.contextmanager
def _folder() -> Iterator[Path]:
    with tempfile.TemporaryDirectory() as name:
        yield Path(name)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=5000, help="model files and SMCDEL files each")
    parser.add_argument("--missions", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    with _folder() as folder:
        models, smcdel, missions = Tally(), Tally(), Tally()
        counter = iter(range(10**9))

        def model(value: tuple[dict, bool, str]) -> None:
            document, as_json, formula = value
            path = folder / f"m{next(counter)}.{'json' if as_json else 'toml'}"
            path.write_text(json.dumps(document) if as_json else tomli_w.dumps(document), encoding="utf-8")
            models.run(["check", str(path), formula])

        def smcdel_file(text: str) -> None:
            path = folder / f"s{next(counter)}.smcdel.txt"
            path.write_text(text, encoding="utf-8")
            smcdel.run(["check", str(path)])

        def mission(document: dict) -> None:
            path = folder / f"r{next(counter)}.toml"
            path.write_text(tomli_w.dumps(document), encoding="utf-8")
            missions.run(["sim", "run", str(path), "--method", "ideal", "--no-progress", "--seed", "0"])

        _drive(st.tuples(st.one_of(MODELS, edited_models()), st.booleans(), FORMULAS), args.n, args.seed, model)
        print(models.line("models"), flush=True)
        _drive(smcdel_texts(), args.n, args.seed, smcdel_file)
        print(smcdel.line("smcdel"), flush=True)
        _drive(_missions(), args.missions, args.seed, mission)
        print(missions.line("missions"), flush=True)
    for kind, tally in (("models", models), ("smcdel", smcdel), ("missions", missions)):
        for failure in tally.failures[:5]:
            print(f"  {kind}: {failure}")


if __name__ == "__main__":
    main()
