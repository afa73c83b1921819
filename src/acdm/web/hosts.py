"""The ``Host`` header allow-list of ``acdm serve`` (against DNS rebinding: a web page
elsewhere whose name resolves to 127.0.0.1 must not reach the configurator).

Starlette's ``TrustedHostMiddleware`` does the same check but answers in plain text;
this one answers with the JSON error object every other refusal of the server has.
"""

from __future__ import annotations

import ipaddress
import json
import re
from collections.abc import Awaitable, Callable, Iterable, MutableMapping
from typing import Any

__all__ = ["LOCAL_NAMES", "host_guard", "host_of", "is_loopback"]

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
ASGIApp = Callable[[Scope, Callable[[], Awaitable[Message]],
                    Callable[[Message], Awaitable[None]]], Awaitable[None]]

#: The names of this machine that are always allowed.
LOCAL_NAMES = ("localhost", "127.0.0.1", "::1")


#: ``host[:port]`` of RFC 9110 §7.2: a name (letters, digits, ``-``, ``.``, ``_``), an
#: IPv4 address or a bracketed IPv6 address, then optionally ``:`` and a decimal port.
_HOST = re.compile(r"(?:\[(?P<ip6>[0-9a-f:.]+)\]|(?P<name>[a-z0-9._-]+))(?::(?P<port>[0-9]{1,5}))?")


def host_of(header: str) -> str | None:
    """The host of a ``Host`` header, lower case, without the port or IPv6 brackets;
    ``None`` for a header that is not ``host[:port]`` (``localhost:1@evil.com``,
    ``[::1]evil.com``, ``localhost:abc``: each is refused).

    >>> host_of("LocalHost:8765"), host_of("[::1]:80"), host_of("127.0.0.1")
    ('localhost', '::1', '127.0.0.1')
    >>> host_of("localhost:1@evil.com") is None, host_of("[::1]evil.com") is None
    (True, True)
    """
    match = _HOST.fullmatch(header.strip().lower())
    if match is None or (match["port"] is not None and int(match["port"]) > 65535):
        return None
    if match["ip6"] is not None:
        try:
            return str(ipaddress.IPv6Address(match["ip6"]))
        except ValueError:
            return None
    return match["name"]


def _allowed(name: str) -> str:
    """A name of the allow-list as :func:`host_of` gives it (IPv6 addresses bare)."""
    text = name.strip().lower()
    if ":" in text.strip("[]"):  # an IPv6 address, bracketed or not
        return host_of(f"[{text.strip('[]')}]") or text
    return host_of(text) or text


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
    allowed = {_allowed(h) for h in hosts}
    shown = ", ".join(sorted(allowed))

    async def guarded(scope: Scope, receive: Callable[[], Awaitable[Message]],
                      send: Callable[[Message], Awaitable[None]]) -> None:
        if scope["type"] != "http":  # lifespan; the server has no websockets
            await app(scope, receive, send)
            return
        header = dict(scope.get("headers", [])).get(b"host", b"").decode("latin-1")
        host = host_of(header)
        if host is not None and host in allowed:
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
