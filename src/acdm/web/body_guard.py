"""The body guard of ``acdm serve``: ASGI middleware that bounds a request body, reads it
within a deadline and checks it (:func:`acdm.web.bodies.check_body`) before any route
sees it, and stamps each request's arrival for ``Server-Timing``
(:func:`acdm.web.server.server_timing`).

Written as plain ASGI because neither Starlette nor uvicorn bounds a body's size or the
time it takes to arrive.
"""

from __future__ import annotations

import asyncio
import json
from collections.abc import Awaitable, Callable, MutableMapping
from typing import Any

from acdm.web.bodies import BadBody, check_body

__all__ = ["ARRIVED", "ASGIApp", "body_guard"]

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]


async def _reply(send: Send, status: int, message: str) -> None:
    body = json.dumps({"error": {"type": "BadRequest", "message": message}}).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"),
                            (b"content-length", str(len(body)).encode())]})
    await send({"type": "http.response.body", "body": body})


#: The scope key of the time (the event loop's clock, s) a request came in.
ARRIVED = "acdm.arrived"


def body_guard(app: ASGIApp, limit: int, depth: int = 64, keys: int = 10_000,
               seconds: float = 10.0) -> ASGIApp:
    """ASGI middleware: bound the body, check it (:func:`acdm.web.bodies.check_body`:
    finite JSON, no duplicate keys, at most ``depth`` levels and ``keys`` keys), then
    pass it on. A body not complete within ``seconds`` is answered 408 (uvicorn has no
    such deadline)."""

    async def guarded(scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http":  # the read stage of Server-Timing starts here
            scope[ARRIVED] = asyncio.get_running_loop().time()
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
        deadline = asyncio.get_running_loop().time() + seconds
        while more:
            try:
                message = await asyncio.wait_for(
                    receive(), deadline - asyncio.get_running_loop().time())
            except TimeoutError:
                await _reply(send, 408, f"the request body did not arrive within "
                             f"{seconds:g} s")
                return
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
            check_body(body, depth, keys)
        except BadBody as error:
            await _reply(send, 400, str(error))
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
