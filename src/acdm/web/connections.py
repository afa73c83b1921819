"""The connections of ``acdm serve``: how uvicorn is configured against slow and many
clients (slowloris), and the one part uvicorn lacks.

uvicorn gives, and :func:`server_config` sets:

- ``timeout_keep_alive``: an idle kept-alive connection is closed after 5 s;
- ``h11_max_incomplete_event_size``: request headers of at most 16 KiB;
- ``limit_concurrency``: past :attr:`Limits.connections` connections, requests are
  answered 503;
- ``backlog``: connections waiting to be accepted.

uvicorn (0.58, h11) has no timeout for a request whose headers never finish: a
connection that sends one byte every few seconds, or nothing after connecting, is held
for ever, and 20,000 such sockets exhaust the server's file descriptors. Nor does it
limit the connections of one client. :func:`guarded_protocol` adds both to uvicorn's
h11 protocol: the headers must be complete within :attr:`Limits.header_seconds` of the
connection (or of the previous response), else the connection is answered 408 and
closed; a client (an IP address) with :attr:`Limits.connections_per_client` open
connections has the next one answered 503 and closed at once, as has any connection
past :attr:`Limits.connections`. The body's own deadline is the body guard's
(:func:`acdm.web.body_guard.body_guard`).

Every connection is set ``TCP_NODELAY`` (:func:`no_delay`): uvicorn writes a response's
headers and its body as two packets, and with Nagle's algorithm on, the body waits for
the client's ACK of the headers, which a client delays by up to 40 ms on a kept-alive
connection. asyncio sets it only for a listening socket made with ``IPPROTO_TCP`` as its
protocol number; one made as ``socket.socket(AF_INET, SOCK_STREAM)`` (protocol 0) got
every answer after the first 40 ms late (the page's pose updates: 44 ms for 1 ms of work).
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import socket
from collections import Counter
from typing import Any

import h11
import uvicorn
from uvicorn.protocols.http.h11_impl import H11Protocol

from acdm.web.config import Limits

__all__ = ["guarded_protocol", "no_delay", "raw_reply", "server_config"]


def no_delay(transport: asyncio.BaseTransport) -> None:
    """Switch Nagle's algorithm off for ``transport``'s TCP socket (see the module
    docstring); nothing for other sockets (a Unix socket) or a socket already gone."""
    sock = transport.get_extra_info("socket")
    if sock is not None and sock.family in (socket.AF_INET, socket.AF_INET6):
        with contextlib.suppress(OSError):
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)


def raw_reply(status: int, reason: str, message: str, retry: float | None = None) -> bytes:
    """A complete HTTP/1.1 response (JSON error body, ``connection: close``) as bytes,
    for a connection refused before a request could be read."""
    body = json.dumps({"error": {"type": "TooSlow" if status == 408 else "Busy",
                                 "message": message}}).encode()
    head = [f"HTTP/1.1 {status} {reason}", "content-type: application/json",
            f"content-length: {len(body)}", "connection: close"]
    if retry is not None:
        head.append(f"retry-after: {max(1, round(retry))}")
    return ("\r\n".join(head) + "\r\n\r\n").encode() + body


def guarded_protocol(limits: Limits) -> type[asyncio.Protocol]:
    """uvicorn's h11 protocol with a header deadline and a cap of connections per client
    (see the module docstring); one class per server, which holds its clients' counts."""
    open_by_client: Counter[str] = Counter()

    class Guarded(H11Protocol):
        _peer = ""
        _refused = False
        _header_timer: asyncio.TimerHandle | None = None

        def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
            super().connection_made(transport)
            no_delay(transport)
            self._peer = self.client[0] if self.client else ""
            open_by_client[self._peer] += 1
            if open_by_client[self._peer] > limits.connections_per_client:
                self._refuse(f"this client has {limits.connections_per_client} connections "
                             "open already; close one first")
            elif len(self.connections) > limits.connections:
                self._refuse(f"the server has {limits.connections} connections open; try "
                             "again shortly")
            else:
                self._watch()

        def _refuse(self, message: str) -> None:
            """Answer 503 and close. The close lingers (reading and dropping what the
            client sends) for a second: closing with its request unread would reset
            the connection, and the client could lose the answer."""
            self._refused = True
            self.transport.write(raw_reply(503, "Service Unavailable", message,
                                           retry=limits.header_seconds))
            try:
                if self.transport.can_write_eof():
                    self.transport.write_eof()
            except OSError:  # the client is gone already
                self.transport.close()
                return
            self.loop.call_later(1.0, self.transport.close)

        def _too_slow(self) -> None:
            self._header_timer = None
            if self.transport.is_closing() or self.conn.their_state is not h11.IDLE:
                return
            self.transport.write(raw_reply(408, "Request Timeout", "the request's headers "
                                           f"did not arrive within {limits.header_seconds:g} s"))
            self.transport.close()

        def _watch(self) -> None:
            """Arm the header deadline while a request's headers are awaited (h11's
            ``their_state`` is ``IDLE``); disarm it once they are in."""
            waiting = self.conn.their_state is h11.IDLE and not self.transport.is_closing()
            if waiting and self._header_timer is None:
                self._header_timer = self.loop.call_later(limits.header_seconds,
                                                          self._too_slow)
            elif not waiting and self._header_timer is not None:
                self._header_timer.cancel()
                self._header_timer = None

        def data_received(self, data: bytes) -> None:
            if self._refused:
                return
            super().data_received(data)
            self._watch()

        def on_response_complete(self) -> None:
            super().on_response_complete()
            self._watch()

        def connection_lost(self, exc: Exception | None) -> None:
            if self._header_timer is not None:
                self._header_timer.cancel()
                self._header_timer = None
            open_by_client[self._peer] -= 1
            if open_by_client[self._peer] <= 0:
                del open_by_client[self._peer]
            super().connection_lost(exc)

    return Guarded


def server_config(app: Any, limits: Limits, **options: Any) -> uvicorn.Config:
    """The uvicorn configuration of ``acdm serve`` (``options``: more of
    :class:`uvicorn.Config`'s, e.g. ``log_level``)."""
    return uvicorn.Config(app, http=guarded_protocol(limits), timeout_keep_alive=5,
                          h11_max_incomplete_event_size=16 * 1024,
                          limit_concurrency=limits.connections, backlog=1024, **options)
