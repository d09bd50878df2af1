"""The JSON API of ``epiplan serve`` (Starlette's TestClient): answers as the command line gives them,
bad input as 400 with the command line's message, the limits, and no file named by a request."""

from __future__ import annotations

import json
import sys
import time
import urllib.request
from concurrent.futures import ThreadPoolExecutor

import pytest
from starlette.testclient import TestClient

from epiplan.cli import main
from epiplan.web.app import create_app
from tests.epiplan.web.conftest import ROOT, wait_done
from tests.epiplan.web.test_browser import QUESTIONS

BASIC = ROOT / "examples" / "models" / "basic.toml"
STRUCTURE = ROOT / "examples" / "structures" / "muddy3.toml"
SMCDEL = ROOT / "examples" / "smcdel" / "muddy_readme.smcdel.txt"
ONE_TASK = ROOT / "examples" / "missions" / "one_task.toml"


def _cli(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _check(client: TestClient, text: str, formula: str, fmt: str = "toml") -> tuple[int, dict]:
    response = client.post("/api/check", json={"model": text, "format": fmt, "formula": formula})
    return response.status_code, response.json()


@pytest.mark.parametrize("formula", ["K[a] p", "p & ~K[b] p", "B[a] status(ugv1, exploring)", "C[a,b] p"])
def test_check_answers_as_the_command_line(client, capsys, formula):
    code, out, _ = _cli(capsys, "check", str(BASIC), formula, "--json")
    expected = json.loads(out)
    status, answer = _check(client, BASIC.read_text(), formula)
    assert status == 200
    assert answer["holds"] == expected["holds"] == (code == 0)
    assert {w: answer["worlds"][w] for w in expected["worlds"]} == expected["worlds"]
    assert [w for w, value in answer["worlds"].items() if value] == expected["extension"]
    assert [tree["world"] for tree in answer["explanations"]] == ["w1"]


def test_check_on_a_structure_and_an_smcdel_file(client, capsys):
    code, _, _ = _cli(capsys, "check", str(STRUCTURE), "K[c1] m2 & ~Kw[c1] m1")
    status, answer = _check(client, STRUCTURE.read_text(), "K[c1] m2 & ~Kw[c1] m1")
    assert status == 200 and answer["holds"] is (code == 0) is True and "worlds" not in answer
    status, answer = _check(client, SMCDEL.read_text(), "[!(p1 | p2 | p3)] (p1 -> Kw[alice] p1)", "smcdel")
    assert status == 200 and answer["holds"] is False and answer["state"] is None  # no state: asked on every state


def test_the_picture_has_one_box_per_world(client):
    drawn = client.post("/api/picture", json={"model": BASIC.read_text(), "format": "toml"}).json()
    assert drawn["worlds"] == ["w1", "w2", "w3"] and drawn["designated"] == ["w1"]
    assert all(f'id="box-{k}"' in drawn["svg"] for k in range(3))


def test_an_announcement_and_an_action_model_update_the_text(client):
    muddy = client.get("/api/example", params={"name": "puzzles/muddy3.toml"}).json()
    father = client.get("/api/example", params={"name": "puzzles/father.toml"}).json()
    announced = client.post("/api/update", json={"model": muddy["text"], "announce": "m1 | m2 | m3"}).json()
    updated = client.post("/api/update", json={"model": muddy["text"], "action": father["text"]}).json()
    assert announced["size"] == updated["size"] == 7
    status, answer = _check(client, announced["model"], "~Kw[c1] m1 & ~Kw[c2] m2 & K[c3] m3")
    assert status == 200 and answer["holds"] is False  # c3 sees m1 and m2: m3 is open for it
    structure = client.post("/api/update", json={"model": STRUCTURE.read_text(), "announce": "m1 | m2 | m3"}).json()
    assert structure["size"] == 7 and "vocabulary" in structure["model"]


@pytest.mark.parametrize(("model", "formula", "argv_model"), [
    (BASIC, "K[a] (p &", None),             # a malformed formula: line and column
    (BASIC, "K[z] p", None),                # an unknown agent
    (None, "p", 'agents = ["a"]\nworlds = 3\n'),  # a bad model text
    (None, "p", "agents = [\n"),            # a model text that is not TOML
])
def test_bad_input_is_400_with_the_command_lines_message(client, capsys, tmp_path, model, formula, argv_model):
    path = model if model is not None else tmp_path / "bad.toml"
    if model is None:
        path.write_text(argv_model)
    code, _, err = _cli(capsys, "check", str(path), formula)
    assert code == 2
    expected = err.removeprefix("epiplan check: error: ").rstrip("\n").replace(str(path), "<model>")
    status, answer = _check(client, path.read_text(), formula)
    assert status == 400 and answer == {"error": expected}


@pytest.mark.parametrize(("request_body", "message"), [
    ({"model": "", "format": "yaml", "formula": "p"}, "unknown format 'yaml'"),
    ({"format": "toml", "formula": "p"}, "'model': missing"),
    ({"model": 3, "formula": "p"}, "'model': expected text"),
    ({"model": "", "announce": "p", "action": "x"}, "not both"),
])
def test_malformed_requests_are_400(client, request_body, message):
    path = "/api/update" if "announce" in request_body else "/api/check"
    response = client.post(path, json=request_body)
    assert response.status_code == 400 and message in response.json()["error"]
    assert client.post("/api/check", content=b"{not json").status_code == 400


def test_a_request_larger_than_the_limit_is_refused():
    with TestClient(create_app(max_body=1000)) as small:
        response = small.post("/api/check", json={"model": "x" * 2000, "formula": "p"})
        assert response.status_code == 413 and "larger than 1000 bytes" in response.json()["error"]


def test_no_request_names_a_file(client):
    for name in ("../pyproject.toml", "/etc/passwd", "models/../../pyproject.toml", "missions/one_task.toml"):
        response = client.get("/api/example", params={"name": name})
        assert response.status_code == 400 and "unknown example" in response.json()["error"]
    assert client.get("/static/..%2F..%2Fpyproject.toml").status_code == 404
    response = client.post("/api/missions", json={"mission": "../../examples/missions/one_task"})
    assert response.status_code == 400 and "unknown mission" in response.json()["error"]


def test_fifty_concurrent_checks_all_answer_right(server):
    text = BASIC.read_text()
    formulas = ["K[a] p", "p", "~K[b] p", "B[a] p", "K[b] status(ugv1, exploring)"] * 10
    expected = {"K[a] p": True, "p": True, "~K[b] p": False, "B[a] p": True, "K[b] status(ugv1, exploring)": False}

    def ask(formula: str) -> bool:
        body = json.dumps({"model": text, "format": "toml", "formula": formula}).encode()
        request = urllib.request.Request(server + "/api/check", body, {"Content-Type": "application/json"})
        with urllib.request.urlopen(request, timeout=60) as response:
            return bool(json.load(response)["holds"])

    with ThreadPoolExecutor(max_workers=50) as pool:
        answers = list(pool.map(ask, formulas))
    assert answers == [expected[f] for f in formulas]


def test_the_one_task_questions_are_answered_as_ask_does(client, capsys, one_task):
    assert one_task["status"] == "done" and one_task["results"]["completed"]
    argv = ["sim", "run", str(ONE_TASK), "--no-progress"]
    for robot, t, formula, _ in QUESTIONS:
        argv += ["--ask", f"{robot}@{t}: {formula}"]
    code, out, _ = _cli(capsys, *argv)
    cli_answers = [line.rsplit(": ", 1)[1] for line in out.splitlines()[-len(QUESTIONS):]]
    api_answers = []
    for robot, t, formula, _ in QUESTIONS:
        response = client.get(f"/api/missions/{one_task['id']}/ask", params={"robot": robot, "t": t,
                                                                            "formula": formula})
        assert response.status_code == 200
        api_answers.append("true" if response.json()["holds"] else "false")
    assert code == 0 and api_answers == cli_answers == [q[3] for q in QUESTIONS]
    frames = client.get(f"/api/missions/{one_task['id']}/frames").json()
    assert [r["name"] for r in frames["robots"]] == ["uav1", "ugv1", "ugv2"] and len(frames["frames"]) > 100


@pytest.mark.parametrize(("robot", "t", "formula", "message"), [
    ("ugv9", "3", "K[ugv9] p", "--ask: unknown robot 'ugv9'"),
    ("uav1", "3", "K[uav1] (track(ugv2, 1)", "line 1, column"),
    ("uav1", "3", "K[uav1] flying(uav1)", "--ask: unknown atom flying(uav1)"),
    ("uav1", "9999", "K[uav1] track(ugv2, 1)", "outside the mission"),
    ("uav1", "soon", "K[uav1] track(ugv2, 1)", "--ask: the time must be a number"),
])
def test_bad_questions_are_400_with_the_command_lines_message(client, one_task, robot, t, formula, message):
    response = client.get(f"/api/missions/{one_task['id']}/ask", params={"robot": robot, "t": t,
                                                                        "formula": formula})
    assert response.status_code == 400 and message in response.json()["error"]


@pytest.mark.parametrize(("request_body", "message"), [
    ({"mission": "nowhere"}, "unknown mission 'nowhere' (the examples are"),
    ({"mission": "one_task", "method": "telepathy"}, "--method: invalid choice: 'telepathy'"),
    ({"mission": "one_task", "seed": -1}, "--seed: must be >= 0"),
    ({"mission": "one_task", "seed": "1"}, "'seed': expected an integer"),
])
def test_bad_missions_are_400(client, request_body, message):
    response = client.post("/api/missions", json=request_body)
    assert response.status_code == 400 and message in response.json()["error"]


def test_unknown_ids_are_404(client):
    assert client.get("/api/missions/999999").status_code == 404
    assert client.get("/api/missions/999999/ask", params={"robot": "a", "t": "1", "formula": "p"}).status_code == 404


def test_a_mission_past_the_time_limit_fails_with_one_line():
    with TestClient(create_app(mission_time_limit_s=0.2)) as limited:
        job = limited.post("/api/missions", json={"mission": "paper_default", "method": "proposed"}).json()
        started = time.monotonic()
        status = wait_done(limited, job["id"], timeout_s=60)
        assert status["status"] == "failed" and "time limit of 0.2 s" in status["error"]
        assert time.monotonic() - started < 30
        response = limited.get(f"/api/missions/{job['id']}/ask", params={"robot": "uav1", "t": "1", "formula": "p"})
        assert response.status_code == 400 and "failed" in response.json()["error"]


def test_serve_without_the_web_extra_says_so_in_one_line(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "uvicorn", None)
    code, _, err = _cli(capsys, "serve", "--port", "0")
    assert code == 2 and err.count("\n") == 1 and "epiplan[web]" in err
