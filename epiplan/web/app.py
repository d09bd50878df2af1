"""The Starlette app of ``epiplan serve``: two pages, their scripts, and the JSON API they use.

``POST /api/check``, ``/api/picture``, ``/api/update`` work on the model text in the request;
``POST /api/missions``, ``GET /api/missions/ID``, ``/api/missions/ID/frames``, ``/api/missions/ID/ask``
run and ask missions; ``GET /api/examples`` and ``/api/example?name=N`` list and read the shipped
examples. Bad input answers 400 ``{"error": MESSAGE}`` with the command line's message; a body larger
than ``max_body`` bytes answers 413. Static files are read once at start-up, so no path of a request
reaches the file system.
"""

from __future__ import annotations

import contextlib
import json
import logging
from collections.abc import AsyncIterator, Awaitable, Callable
from importlib import resources
from typing import Any

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.requests import Request
from starlette.responses import JSONResponse, Response
from starlette.routing import Route

from del_core.errors import EpiplanError
from epiplan.web import models
from epiplan.web.examples import Catalogue
from epiplan.web.missions import Missions, methods

__all__ = ["create_app", "MAX_BODY"]

log = logging.getLogger(__name__)

MAX_BODY = 1 << 20
"""Largest request body, in bytes (1 MiB: the largest shipped example is 6 KiB)."""

_TYPES = {".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8",
          ".css": "text/css; charset=utf-8"}


class BadRequest(Exception):
    """A request the API refuses: its status and one-line message."""

    def __init__(self, message: str, status: int = 400) -> None:
        super().__init__(message)
        self.status = status


def _static_files() -> dict[str, tuple[bytes, str]]:
    """Every file of ``epiplan/web/static``, read once: name -> (content, media type)."""
    folder = resources.files("epiplan.web").joinpath("static")
    found = {}
    for entry in folder.iterdir():
        suffix = "." + entry.name.rsplit(".", 1)[-1]
        if entry.is_file() and suffix in _TYPES:
            found[entry.name] = (entry.read_bytes(), _TYPES[suffix])
    return found


def _text(data: dict[str, Any], key: str, default: str | None = None) -> str:
    value = data.get(key, default)
    if not isinstance(value, str):
        raise BadRequest(f"{key!r}: expected text" if key in data else f"{key!r}: missing")
    return value


Handler = Callable[[Request], Awaitable[Any]]


def _api(handler: Handler) -> Callable[[Request], Awaitable[Response]]:
    """Answer the handler's value as JSON; bad input as 400 (or the request's status) with its message."""

    async def endpoint(request: Request) -> Response:
        try:
            return JSONResponse(await handler(request))
        except BadRequest as exc:
            return JSONResponse({"error": str(exc)}, status_code=exc.status)
        except EpiplanError as exc:
            return JSONResponse({"error": str(exc)}, status_code=400)
        except (MemoryError, RecursionError):
            return JSONResponse({"error": "the input is too large for this server"}, status_code=400)
        except Exception:  # a bug: logged, never shown as a traceback
            log.exception("%s %s failed", request.method, request.url.path)
            return JSONResponse({"error": "internal error (see the server's log)"}, status_code=500)

    return endpoint


def create_app(*, catalogue: Catalogue | None = None, mission_time_limit_s: float = 120.0,
               max_body: int = MAX_BODY, mission_workers: int = 1) -> Starlette:
    """The app; ``mission_time_limit_s`` is the wall-clock limit of one mission run."""
    catalogue = catalogue or Catalogue.shipped()
    missions = Missions(catalogue, time_limit_s=mission_time_limit_s, workers=mission_workers)
    static = _static_files()

    async def body(request: Request) -> dict[str, Any]:
        declared = request.headers.get("content-length")
        if declared is not None and declared.isdigit() and int(declared) > max_body:
            raise BadRequest(f"the request is larger than {max_body} bytes", 413)
        raw = bytearray()
        async for chunk in request.stream():
            raw += chunk
            if len(raw) > max_body:
                raise BadRequest(f"the request is larger than {max_body} bytes", 413)
        try:
            data = json.loads(raw.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise BadRequest(f"the request body is not JSON: {exc}") from None
        if not isinstance(data, dict):
            raise BadRequest("the request body must be a JSON object")
        return data

    def page(name: str) -> Callable[[Request], Awaitable[Response]]:
        async def endpoint(request: Request) -> Response:
            content, media = static[name]
            return Response(content, media_type=media)
        return endpoint

    async def static_file(request: Request) -> Response:
        found = static.get(request.path_params["name"])
        if found is None:
            return JSONResponse({"error": "not found"}, status_code=404)
        return Response(found[0], media_type=found[1])

    async def examples(request: Request) -> Any:
        return {"examples": [e.summary() for e in catalogue.examples()], "missions": list(catalogue.missions),
                "methods": await run_in_threadpool(methods)}

    async def example(request: Request) -> Any:
        found = catalogue.text(request.query_params.get("name", ""))
        return {**found.summary(), "text": found.text}

    async def check(request: Request) -> Any:
        data = await body(request)
        return await run_in_threadpool(models.check, _text(data, "model"), _text(data, "format", "toml"),
                                       _text(data, "formula"))

    async def picture(request: Request) -> Any:
        data = await body(request)
        return await run_in_threadpool(models.picture, _text(data, "model"), _text(data, "format", "toml"))

    async def update(request: Request) -> Any:
        data = await body(request)
        announce = _text(data, "announce") if "announce" in data else None
        action = _text(data, "action") if "action" in data else None
        return await run_in_threadpool(lambda: models.update(
            _text(data, "model"), _text(data, "format", "toml"), announce=announce, action=action,
            action_format=_text(data, "action_format", "toml")))

    async def submit(request: Request) -> Any:
        data = await body(request)
        seed = data.get("seed")
        if seed is not None and (not isinstance(seed, int) or isinstance(seed, bool)):
            raise BadRequest("'seed': expected an integer")
        job = await run_in_threadpool(missions.submit, _text(data, "mission"), _text(data, "method", "proposed"),
                                      seed)
        return {"id": job.id}

    def job_of(request: Request) -> Any:
        job = missions.get(request.path_params["id"])
        if job is None:
            raise BadRequest(f"unknown mission id {request.path_params['id']!r}", 404)
        return job

    async def status(request: Request) -> Any:
        return job_of(request).status_dict()

    async def frames(request: Request) -> Any:
        job = job_of(request)
        if job.frames is None:
            raise BadRequest(f"mission {job.id} is {job.status}: its frames come when it is done")
        return job.frames

    async def ask(request: Request) -> Any:
        job = job_of(request)
        query = request.query_params
        for key in ("robot", "t", "formula"):
            if key not in query:
                raise BadRequest(f"{key!r}: missing")
        holds = await run_in_threadpool(missions.ask, job, query["robot"], query["t"], query["formula"])
        return {"holds": holds}

    routes = [
        Route("/", page("index.html")),
        Route("/missions", page("missions.html")),
        Route("/static/{name}", static_file),
        Route("/api/examples", _api(examples)),
        Route("/api/example", _api(example)),
        Route("/api/check", _api(check), methods=["POST"]),
        Route("/api/picture", _api(picture), methods=["POST"]),
        Route("/api/update", _api(update), methods=["POST"]),
        Route("/api/missions", _api(submit), methods=["POST"]),
        Route("/api/missions/{id}", _api(status)),
        Route("/api/missions/{id}/frames", _api(frames)),
        Route("/api/missions/{id}/ask", _api(ask)),
    ]
    @contextlib.asynccontextmanager
    async def lifespan(app: Starlette) -> AsyncIterator[None]:
        yield
        missions.shutdown()

    return Starlette(routes=routes, lifespan=lifespan)
