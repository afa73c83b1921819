"""The ``Host`` header allow-list of ``acdm serve`` (against DNS rebinding: a web page
elsewhere whose name resolves to 127.0.0.1 must not reach the configurator).

Starlette's ``TrustedHostMiddleware`` does the same check but answers in plain text;
this one answers with the JSON error object every other refusal of the server has.
"""

from __future__ import annotations

import ipaddress
import json
from collections.abc import Awaitable, Callable, Iterable, MutableMapping
from typing import Any

__all__ = ["LOCAL_NAMES", "host_guard", "host_of", "is_loopback"]

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
ASGIApp = Callable[[Scope, Callable[[], Awaitable[Message]],
                    Callable[[Message], Awaitable[None]]], Awaitable[None]]

#: The names of this machine that are always allowed.
LOCAL_NAMES = ("localhost", "127.0.0.1", "::1")


def host_of(header: str) -> str:
    """The host of a ``Host`` header, lower case, without the port or IPv6 brackets.

    >>> host_of("LocalHost:8765"), host_of("[::1]:80"), host_of("127.0.0.1")
    ('localhost', '::1', '127.0.0.1')
    """
    text = header.strip().lower()
    if text.startswith("["):
        return text[1:text.find("]")] if "]" in text else text
    return text.rsplit(":", 1)[0] if text.count(":") == 1 else text


def is_loopback(host: str) -> bool:
    """Whether binding ``host`` keeps the server on this machine.

    >>> is_loopback("127.0.0.1"), is_loopback("localhost"), is_loopback("0.0.0.0")
    (True, True, False)
    """
    if host.lower() == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def host_guard(app: ASGIApp, hosts: Iterable[str]) -> ASGIApp:
    """ASGI middleware: refuse (400, JSON) an HTTP request whose ``Host`` is not one of
    ``hosts`` (compared without the port)."""
    allowed = {host_of(h) for h in hosts}
    shown = ", ".join(sorted(allowed))

    async def guarded(scope: Scope, receive: Callable[[], Awaitable[Message]],
                      send: Callable[[Message], Awaitable[None]]) -> None:
        if scope["type"] != "http":  # lifespan; the server has no websockets
            await app(scope, receive, send)
            return
        header = dict(scope.get("headers", [])).get(b"host", b"").decode("latin-1")
        if host_of(header) in allowed:
            await app(scope, receive, send)
            return
        message = (f"this server answers requests to {shown} only, not to "
                   f"{header[:80]!r}; start it with --allow-host NAME to add a name")
        body = json.dumps({"error": {"type": "BadHost", "message": message}}).encode()
        await send({"type": "http.response.start", "status": 400,
                    "headers": [(b"content-type", b"application/json"),
                                (b"content-length", str(len(body)).encode())]})
        await send({"type": "http.response.body", "body": body})

    return guarded
