"""The HTTP layer of ``acdm serve``: FastAPI routes over :mod:`acdm.web.api`.

FastAPI is used because it derives the OpenAPI schema (``/openapi.json``, browsable at
``/docs``) from the request models of :mod:`acdm.web.schemas`. Bounds on every request:

- the body is at most :attr:`Limits.body_bytes` (413), valid JSON (400) and free of
  ``NaN``/``Infinity``/overflowing numbers (400), checked before any route runs;
- fields are validated (422) and acdm errors are 422 with the message, line/column or
  key path;
- every library call runs in a small thread pool and is answered with 503 after
  :attr:`Limits.seconds` (the thread finishes in the background; the pool bounds how
  many such calls run at once, so the server itself never hangs).
"""

from __future__ import annotations

import asyncio
import json
import math
from collections.abc import Awaitable, Callable, MutableMapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict
from importlib import resources
from typing import Any, Literal, TypeVar

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from fastapi.staticfiles import StaticFiles

from acdm.errors import AcdmError
from acdm.web import api
from acdm.web.schemas import (
    DiffRequest,
    IKRequest,
    ParseRequest,
    PoseRequest,
    RobotRequest,
    SymbolicRequest,
    TorqueRequest,
)

__all__ = ["create_app"]

T = TypeVar("T")
Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]


class ComputationTimeout(Exception):
    """A library call that ran past the time limit."""


def _no_constants(name: str) -> float:
    raise ValueError(f"{name} is not a valid number here; send finite numbers only")


def _finite(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"the number {text[:30]} overflows; send finite numbers only")
    return value


async def _reply(send: Send, status: int, message: str) -> None:
    body = json.dumps({"error": {"type": "BadRequest", "message": message}}).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"),
                            (b"content-length", str(len(body)).encode())]})
    await send({"type": "http.response.body", "body": body})


def body_guard(app: ASGIApp, limit: int) -> ASGIApp:
    """ASGI middleware: bound the body, check it is finite JSON, then pass it on."""

    async def guarded(scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or scope["method"] not in ("POST", "PUT", "PATCH"):
            await app(scope, receive, send)
            return
        headers = dict(scope.get("headers", []))
        declared = headers.get(b"content-length")
        if declared is not None and declared.isdigit() and int(declared) > limit:
            await _reply(send, 413, f"the request body is {int(declared)} bytes; at most "
                         f"{limit} are accepted")
            return
        chunks: list[bytes] = []
        size = 0
        more = True
        while more:
            message = await receive()
            if message["type"] == "http.disconnect":
                return
            chunk = message.get("body", b"")
            size += len(chunk)
            if size > limit:
                await _reply(send, 413, f"the request body is over {limit} bytes")
                return
            chunks.append(chunk)
            more = message.get("more_body", False)
        body = b"".join(chunks)
        try:
            json.loads(body.decode("utf-8"), parse_constant=_no_constants,
                       parse_float=_finite)
        except UnicodeDecodeError:
            await _reply(send, 400, "the request body is not UTF-8 text")
            return
        except json.JSONDecodeError as error:
            await _reply(send, 400, f"malformed JSON at line {error.lineno}, column "
                         f"{error.colno}: {error.msg}")
            return
        except (ValueError, RecursionError) as error:
            await _reply(send, 400, f"bad JSON: {error}")
            return
        sent = False

        async def replay() -> Message:
            nonlocal sent
            if sent:
                return await receive()
            sent = True
            return {"type": "http.request", "body": body, "more_body": False}

        await app(scope, replay, send)

    return guarded


def create_app(config: api.WebConfig | None = None) -> Any:
    """The ASGI application (FastAPI wrapped in the body guard)."""
    cfg = config or api.WebConfig()
    pool = ThreadPoolExecutor(max_workers=2, thread_name_prefix="acdm-web")
    app = FastAPI(title="acdm web configurator", version="1",
                  description="JSON endpoints over the acdm library. Lengths in the robot's "
                  "length unit, angles in rad, torques in N·m (forces N), masses kg.")

    async def run(fn: Callable[[], T]) -> T:
        loop = asyncio.get_running_loop()
        try:
            return await asyncio.wait_for(loop.run_in_executor(pool, fn), cfg.limits.seconds)
        except TimeoutError:
            raise ComputationTimeout(
                f"the computation took longer than {cfg.limits.seconds:g} s and was "
                "abandoned; try a smaller robot") from None

    @app.exception_handler(AcdmError)
    async def acdm_error(_: Request, error: AcdmError) -> JSONResponse:
        return JSONResponse({"error": api.error_data(error)}, status_code=422)

    @app.exception_handler(ComputationTimeout)
    async def timeout(_: Request, error: ComputationTimeout) -> JSONResponse:
        return JSONResponse({"error": {"type": "Timeout", "message": str(error)}},
                            status_code=503)

    @app.exception_handler(Exception)
    async def internal(_: Request, error: Exception) -> JSONResponse:  # a bug in acdm
        return JSONResponse({"error": {"type": "InternalError", "message":
                                       f"internal error: {type(error).__name__}: {error}; "
                                       "please report it"}}, status_code=500)

    @app.exception_handler(RequestValidationError)
    async def invalid(_: Request, error: RequestValidationError) -> JSONResponse:
        problems = [f"{'.'.join(str(p) for p in e['loc'] if p != 'body') or 'body'}: "
                    f"{e['msg']}" for e in error.errors()]
        return JSONResponse({"error": {"type": "ValidationError",
                                       "message": "; ".join(problems)}}, status_code=422)

    @app.get("/api/catalog", summary="Module types: built-in and the user's")
    async def catalog() -> dict[str, Any]:
        return await run(lambda: api.catalog_data(cfg))

    @app.get("/api/initial", summary="The robot file the server was started with")
    async def initial() -> dict[str, Any]:
        return {"robot": dict(cfg.initial), "limits": asdict(cfg.limits)}

    @app.post("/api/parse", summary="Parse an expression: canonical form, DOF or the error")
    async def parse(req: ParseRequest) -> dict[str, Any]:
        return await run(lambda: api.parse_data(req.expression))

    @app.post("/api/diff", summary="Build plan from the robot to the target robot")
    async def diff(req: DiffRequest) -> dict[str, Any]:
        return await run(lambda: api.diff_data(api.robot_from(req.robot, cfg),
                                               api.robot_from(req.target, cfg), req.costs))

    @app.post("/api/model", summary="DOF, joint ranges, bindings and the D-H tables")
    async def model(req: RobotRequest) -> dict[str, Any]:
        return await run(lambda: api.model_data(api.robot_from(req.robot, cfg)))

    @app.post("/api/fk", summary="Tool pose at q")
    async def fk(req: PoseRequest) -> dict[str, Any]:
        return await run(lambda: api.fk_data(api.robot_from(req.robot, cfg), req.q))

    @app.post("/api/scene", summary="3D scene (module shapes, axes, frames), collisions and "
              "tool pose at q")
    async def scene(req: PoseRequest) -> dict[str, Any]:
        return await run(lambda: api.scene_data(api.robot_from(req.robot, cfg), req.q))

    @app.post("/api/meshes", summary="The robot's meshes: vertices and triangles by id")
    async def meshes(req: RobotRequest) -> dict[str, Any]:
        return await run(lambda: api.mesh_data(api.robot_from(req.robot, cfg)))

    @app.post("/api/symbolic", summary="Symbolic A_i and T as LaTeX")
    async def symbolic(req: SymbolicRequest) -> dict[str, Any]:
        return await run(lambda: api.symbolic_data(api.robot_from(req.robot, cfg),
                                                   req.end_effector, cfg.limits, req.part))

    @app.post("/api/torque", summary="Joint-level check: gravity torques vs ratings")
    async def torque(req: TorqueRequest) -> dict[str, Any]:
        return await run(lambda: api.torque_data(api.robot_from(req.robot, cfg), req.q,
                                                 req.payload_kg, req.com, req.end_effector))

    @app.post("/api/ik", summary="Inverse kinematics of a target pose")
    async def ik(req: IKRequest) -> dict[str, Any]:
        return await run(lambda: api.ik_data(api.robot_from(req.robot, cfg), req.target.xyz,
                                             req.target.rpy, req.q0, req.end_effector))

    @app.post("/api/export/{fmt}", summary="Download: robot file, URDF, MJCF or report",
              response_class=Response)
    async def export(fmt: Literal["robot", "urdf", "mjcf", "report"],
                     req: RobotRequest) -> Response:
        text, name, media = await run(
            lambda: api.export(api.any_robot_from(req.robot, cfg), fmt, cfg))
        return Response(text, media_type=media,
                        headers={"content-disposition": f'attachment; filename="{name}"'})

    static = resources.files("acdm.web") / "dist"  # built by web/build.mjs
    app.mount("/", StaticFiles(directory=str(static), html=True), name="static")
    return body_guard(app, cfg.limits.body_bytes)
