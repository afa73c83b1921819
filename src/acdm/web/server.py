"""The HTTP layer of ``acdm serve``: FastAPI routes over :mod:`acdm.web.api`.

FastAPI is used because it derives the OpenAPI schema (``/openapi.json``, browsable at
``/docs``) from the request models of :mod:`acdm.web.schemas`. Bounds on every request:

- the body is at most :attr:`Limits.body_bytes` (413), valid JSON (400), free of
  ``NaN``/``Infinity``/overflowing numbers and of duplicate keys, at most
  :attr:`Limits.json_depth` levels deep with at most :attr:`Limits.json_keys` keys
  (400), checked before any route runs (:mod:`acdm.web.bodies`);
- the ``Host`` header names this server (:mod:`acdm.web.hosts`; 400 otherwise);
- fields are validated (422) and acdm errors are 422 with the message, line/column or
  key path; numbers that overflow in a computation are 422 too;
- every computation runs in a worker process (:mod:`acdm.web.workers`) and is answered
  with 503 after :attr:`Limits.seconds`: the worker is killed then (and when the client
  goes away, e.g. the page's *cancel*), so a slow request never holds the server;
- quick endpoints (:data:`QUICK`) have a lane of workers of their own (limit
  :attr:`Limits.quick_seconds`); a heavy request waits at most
  :attr:`Limits.queue_seconds` for a worker, then is 503 with ``Retry-After``;
- the page's pose updates (a scene with ``poses_only``, no assembly-mode search) have a
  lane of their own too, not niced (the heavy lane's workers are): a slider drag is
  answered by a worker that holds the robot built, without queueing behind heavy
  requests or yielding to the other processes of a busy machine;
- connections: :mod:`acdm.web.connections` (header and body deadlines, connections per
  client).

Answers of 1 KB or more are gzip-compressed for clients that accept it; meshes
(``/api/mesh/{id}``) carry an ``ETag`` and ``Cache-Control``, the page's files
``Cache-Control`` (:class:`CachedStatic`).
"""

from __future__ import annotations

import asyncio
import base64
import hashlib
import json
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from dataclasses import asdict
from importlib import resources
from typing import Annotated, Any, Literal

from fastapi import FastAPI, Path, Query, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from fastapi.staticfiles import StaticFiles
from starlette.middleware.gzip import GZipMiddleware
from starlette.types import Scope as StarletteScope

from acdm.errors import AcdmError
from acdm.web import api, jobs, kernels
from acdm.web.body_guard import ARRIVED, body_guard
from acdm.web.hosts import host_guard
from acdm.web.ik_solutions import solutions_job
from acdm.web.schemas import (
    DiffRequest,
    IKRequest,
    OpenRequest,
    ParseRequest,
    PoseRequest,
    RobotRequest,
    SceneRequest,
    SymbolicRequest,
    TorqueRequest,
)
from acdm.web.workers import Busy, Failure, Job, TimedOut, Timing, WorkerPool, error_data

__all__ = ["ARRIVED", "QUICK", "body_guard", "create_app", "server_timing"]

#: The jobs of the quick lane: bounded by :attr:`Limits.quick_seconds`, never queued
#: behind the heavy ones.
QUICK = frozenset({jobs.parse, jobs.fk, jobs.catalog, jobs.examples, jobs.example})

def server_timing(read: float, timing: Timing, lane: str) -> str:
    """The ``Server-Timing`` header of an answer: ``read`` (from the request's arrival to
    its route: the body read and checked, the fields validated), ``wait`` (for a
    worker), ``job`` (the computation and its JSON in the worker) and ``hop`` (the
    rest of the round trip to the worker), in ms as the header wants, and the ``lane``
    of workers that answered (``quick``, ``poses`` or ``heavy``). The page's Resource
    Timing entries carry them (``serverTiming``); the browser tests split a request's
    time with them.

    >>> server_timing(0.0005, Timing(wait=0.0, job=0.0012, hop=0.0003), "poses")
    'read;dur=0.500, wait;dur=0.000, job;dur=1.200, hop;dur=0.300, lane;desc=poses'
    """
    parts = (("read", read), ("wait", timing.wait), ("job", timing.job), ("hop", timing.hop))
    return ", ".join([f"{name};dur={1000 * value:.3f}" for name, value in parts]
                     + [f"lane;desc={lane}"])


#: How long a browser may keep a mesh without asking again (s); the ETag answers later.
MESH_MAX_AGE = 86400
#: How long a browser may keep the page's fonts without asking again (s).
FONT_MAX_AGE = 7 * 86400


class CachedStatic(StaticFiles):
    """The page's files with ``Cache-Control``: the fonts for a week, the rest
    ``no-cache`` (asked again each time, answered 304 by their ``ETag`` when unchanged:
    their names carry no hash, so a new version must not be kept)."""

    async def get_response(self, path: str, scope: StarletteScope) -> Response:
        response: Response = await super().get_response(path, scope)
        if response.status_code in (200, 304):
            response.headers["cache-control"] = (
                f"public, max-age={FONT_MAX_AGE}" if path.startswith("fonts/")
                else "no-cache")
        return response


def create_app(config: api.WebConfig | None = None) -> Any:
    """The ASGI application: FastAPI wrapped in the body guard and the host guard.

    The worker processes start with the application (its lifespan) and stop with it.
    """
    cfg = config or api.WebConfig()
    lim = cfg.limits
    # Two lanes: the quick endpoints (parse, FK, catalog, examples) have workers of their
    # own, so that they answer at once however many heavy requests (a closed chain's
    # assembly, a symbolic model) keep the heavy lane busy; the heavy lane's workers run
    # niced, yielding the cores to the quick lane and to this process.
    heavy = WorkerPool(cfg, size=cfg.workers, max_size=2 * cfg.workers, nice=5,
                       waiting=2 * cfg.workers)
    quick = WorkerPool(cfg, size=1, max_size=2, waiting=64)
    poses = WorkerPool(cfg, size=1, max_size=2, waiting=64)

    async def switch_when_compiled() -> None:
        """While the kernels compile in the background: once they are built, let each
        ready worker load them (a job of its own), so that no user's request pays it."""
        while kernels.status()["state"] == "compiling":
            await asyncio.sleep(2.0)
        if kernels.status()["state"] != "ready":
            return
        for pool, size in ((quick, 1), (poses, 1), (heavy, cfg.workers)):
            await asyncio.gather(*(pool.run(jobs.load_kernels, (), lim.seconds)
                                   for _ in range(size)), return_exceptions=True)

    @asynccontextmanager
    async def lifespan(_: FastAPI) -> AsyncIterator[None]:
        heavy.start()
        quick.start()
        poses.start()
        follow = (asyncio.create_task(switch_when_compiled())
                  if kernels.status()["state"] == "compiling" else None)
        try:
            yield
        finally:
            if follow is not None:
                follow.cancel()
            heavy.close()
            quick.close()
            poses.close()

    app = FastAPI(title="acdm web configurator", version="1", lifespan=lifespan,
                  description="JSON endpoints over the acdm library. Lengths in the robot's "
                  "length unit, angles in rad, torques in N·m (forces N), masses kg.")

    async def run(request: Request, fn: Job, *args: Any, pose: bool = False) -> Response:
        """``fn(cfg, *args)`` in a worker of its lane (``pose``: the pose lane)."""
        robot = args[0] if args and isinstance(args[0], dict) else None
        key = None if robot is None else json.dumps(robot, sort_keys=True)
        fast = fn in QUICK
        pool, seconds = (quick, lim.quick_seconds) if fast else (heavy, lim.seconds)
        wait = lim.quick_seconds if fast else lim.queue_seconds
        lane = "quick" if fast else "heavy"
        if pose:
            pool, lane = poses, "poses"
        loop = asyncio.get_running_loop()
        read = loop.time() - request.scope.get(ARRIVED, loop.time())
        try:
            text, timing = await pool.run_timed(fn, args, seconds, request.is_disconnected,
                                                key, wait)
        except Busy:
            return JSONResponse({"error": {"type": "Busy", "message":
                                           "every worker of the server is busy; try again "
                                           f"in {lim.queue_seconds:g} s"}}, status_code=503,
                                headers={"retry-after": str(max(1, round(wait)))})
        except TimedOut:
            return JSONResponse({"error": {"type": "Timeout", "message":
                                           f"the computation took longer than "
                                           f"{seconds:g} s and was stopped; try a "
                                           "smaller robot"}}, status_code=503)
        except Failure as failure:
            return JSONResponse({"error": failure.error}, status_code=failure.status)
        return Response(text, media_type="application/json",
                        headers={"server-timing": server_timing(read, timing, lane)})

    @app.exception_handler(AcdmError)
    async def acdm_error(_: Request, error: AcdmError) -> JSONResponse:
        return JSONResponse({"error": error_data(error)}, status_code=422)

    @app.exception_handler(Exception)
    async def internal(_: Request, error: Exception) -> JSONResponse:  # a bug in acdm
        return JSONResponse({"error": {"type": "InternalError", "message":
                                       f"internal error ({type(error).__name__}); please "
                                       "report it"}}, status_code=500)

    @app.exception_handler(RequestValidationError)
    async def invalid(_: Request, error: RequestValidationError) -> JSONResponse:
        problems = [f"{'.'.join(str(p) for p in e['loc'] if p != 'body') or 'body'}: "
                    f"{e['msg']}" for e in error.errors()]
        return JSONResponse({"error": {"type": "ValidationError",
                                       "message": "; ".join(problems)}}, status_code=422)

    @app.get("/api/catalog", summary="Module types: built-in, the user's and those of the "
             "example catalogs named")
    async def catalog(request: Request, catalogs: Annotated[list[str] | None, Query(
            max_length=20)] = None) -> Response:
        return await run(request, jobs.catalog, catalogs or [])

    @app.get("/api/initial", summary="The robot file the server was started with")
    async def initial() -> dict[str, Any]:
        q = None if cfg.initial_q is None else list(cfg.initial_q)
        return {"robot": dict(cfg.initial), "q": q, "limits": asdict(cfg.limits),
                "examples": cfg.examples is not None}

    @app.get("/api/examples", summary="The example robots: name and one-line title")
    async def examples(request: Request) -> Response:
        return await run(request, jobs.examples)

    @app.get("/api/examples/{name}", summary="An example's robot-file content")
    async def example(request: Request, name: str) -> Response:
        return await run(request, jobs.example, name[:100])

    @app.post("/api/open", summary="Read a robot file's text (YAML or JSON) as a robot")
    async def open_file(request: Request, req: OpenRequest) -> Response:
        return await run(request, jobs.open_file, req.text, req.name)

    @app.post("/api/parse", summary="Parse an expression: canonical form, DOF or the error")
    async def parse(request: Request, req: ParseRequest) -> Response:
        return await run(request, jobs.parse, req.expression)

    @app.post("/api/diff", summary="Build plan from the robot to the target robot")
    async def diff(request: Request, req: DiffRequest) -> Response:
        return await run(request, jobs.diff, req.robot, req.target, req.costs)

    @app.post("/api/model", summary="DOF, joint ranges, bindings, D-H tables; for a closed "
              "chain the actuated joints and the mobility")
    async def model(request: Request, req: RobotRequest) -> Response:
        return await run(request, jobs.model, req.robot)

    @app.post("/api/fk", summary="Tool pose at q")
    async def fk(request: Request, req: PoseRequest) -> Response:
        return await run(request, jobs.fk, req.robot, req.q, req.q_full)

    @app.post("/api/scene", summary="3D scene (module shapes, axes, frames), collisions and "
              "tool pose at q; a closed chain's assembly")
    async def scene(request: Request, req: SceneRequest) -> Response:
        return await run(request, jobs.scene, req.robot, req.q, req.q_full, req.search,
                         req.mode, req.poses_only, req.floor,
                         pose=req.poses_only and not req.search)

    @app.post("/api/geometry", summary="The robot's shapes once (no poses), each mesh's URL")
    async def geometry(request: Request, req: RobotRequest) -> Response:
        return await run(request, jobs.geometry, req.robot)

    @app.get("/api/mesh/{mesh_id}", summary="One mesh by id: vertices and triangles "
             "(cacheable: ETag, Cache-Control)")
    async def mesh(request: Request, mesh_id: Annotated[str, Path(
            max_length=200, pattern=r"^[A-Za-z0-9_.\-]+$")]) -> Response:
        answer = await run(request, jobs.mesh, mesh_id)
        if answer.status_code == 422:  # no such mesh
            return Response(bytes(answer.body), status_code=404,
                            media_type="application/json")
        if answer.status_code != 200:
            return answer
        body = bytes(answer.body)
        tag = '"' + hashlib.sha1(body).hexdigest() + '"'
        headers = {"etag": tag, "cache-control": f"public, max-age={MESH_MAX_AGE}"}
        if tag in request.headers.get("if-none-match", ""):
            return Response(status_code=304, headers=headers)
        return Response(body, media_type="application/json", headers=headers)

    @app.post("/api/meshes", summary="The robot's meshes: vertices and triangles by id")
    async def meshes(request: Request, req: RobotRequest) -> Response:
        return await run(request, jobs.meshes, req.robot)

    @app.post("/api/symbolic", summary="Symbolic A_i and T as LaTeX")
    async def symbolic(request: Request, req: SymbolicRequest) -> Response:
        return await run(request, jobs.symbolic, req.robot, req.end_effector, req.part)

    @app.post("/api/torque", summary="Joint-level check: gravity torques vs ratings")
    async def torque(request: Request, req: TorqueRequest) -> Response:
        return await run(request, jobs.torque, req.robot, req.q, req.payload_kg, req.com,
                         req.end_effector)

    @app.post("/api/ik", summary="Inverse kinematics of a target pose")
    async def ik(request: Request, req: IKRequest) -> Response:
        return await run(request, jobs.ik, req.robot, req.target.xyz, req.target.rpy,
                         req.q0, req.q_full, req.end_effector, req.orientation)

    @app.post("/api/ik/solutions", summary="Every IK solution of a target pose, one per "
              "branch, named (elbow up/down, …), nearest to q0 first")
    async def ik_solutions(request: Request, req: IKRequest) -> Response:
        return await run(request, solutions_job, req.robot, req.target.xyz, req.target.rpy,
                         req.q0, req.end_effector, req.orientation)

    @app.post("/api/export/{fmt}", summary="Download: robot file (alone or zipped with its "
              "catalogs), URDF or MJCF zipped with their meshes, or the report",
              response_class=Response)
    async def export(request: Request,
                     fmt: Literal["robot", "bundle", "urdf", "mjcf", "report"],
                     req: RobotRequest) -> Response:
        answer = await run(request, jobs.export, req.robot, fmt)
        if answer.status_code != 200:
            return answer
        data = json.loads(bytes(answer.body))
        return Response(base64.b64decode(data["base64"]), media_type=data["media"], headers={
            "content-disposition": f'attachment; filename="{data["name"]}"'})

    @app.get("/api/status", summary="The worker processes (how many, busy, killed, pids) "
             "and the compiled kernels' state")
    async def status() -> dict[str, Any]:
        lanes = {"quick": quick.stats(), "poses": poses.stats(), "heavy": heavy.stats()}
        total = {k: sum(lane[k] for lane in lanes.values())
                 for k in ("workers", "busy", "killed")}
        return {**total, "pids": [p for lane in lanes.values() for p in lane["pids"]],
                "lanes": lanes, "kernels": kernels.status()}

    static = resources.files("acdm.web") / "dist"  # built by web/build.mjs
    app.mount("/", CachedStatic(directory=str(static), html=True), name="static")
    app.add_middleware(GZipMiddleware, minimum_size=1000)
    lim = cfg.limits
    return host_guard(body_guard(app, lim.body_bytes, lim.json_depth, lim.json_keys,
                                 lim.body_seconds), cfg.hosts)
