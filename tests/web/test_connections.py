"""The connections of ``acdm serve`` (:mod:`acdm.web.connections`): Nagle's algorithm is
off on every connection, however the listening socket was made."""

from __future__ import annotations

import asyncio
import socket
from typing import Any

import pytest

pytest.importorskip("uvicorn", reason="the web extra (fastapi, uvicorn) is not installed")

import uvicorn
from uvicorn.server import ServerState

from acdm.web.config import Limits
from acdm.web.connections import guarded_protocol


async def _app(scope: Any, receive: Any, send: Any) -> None:  # never called here
    raise AssertionError("no request is sent")


def _nodelay_of_accepted(proto: int) -> int:
    """TCP_NODELAY of the server's end of one connection to a guarded server listening
    on a socket made with protocol number ``proto``."""
    config = uvicorn.Config(_app, log_level="warning")
    limits = Limits()
    guarded = guarded_protocol(limits)
    seen: list[int] = []

    async def main() -> None:
        listening = socket.socket(socket.AF_INET, socket.SOCK_STREAM, proto)
        listening.bind(("127.0.0.1", 0))
        port = listening.getsockname()[1]
        state = ServerState()
        made = asyncio.Event()

        class Probe(guarded):  # type: ignore[misc, valid-type]
            def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
                super().connection_made(transport)
                sock = transport.get_extra_info("socket")
                seen.append(sock.getsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY))
                made.set()

        server = await asyncio.get_running_loop().create_server(
            lambda: Probe(config=config, server_state=state, app_state={}), sock=listening)
        try:
            _, writer = await asyncio.open_connection("127.0.0.1", port)
            await asyncio.wait_for(made.wait(), 10)
            writer.close()
        finally:
            server.close()
            for connection in list(state.connections):
                connection.transport.close()

    asyncio.run(main())
    (value,) = seen
    return value


@pytest.mark.parametrize("proto", [0, socket.IPPROTO_TCP])
def test_every_connection_is_no_delay(proto: int) -> None:
    # protocol 0: asyncio leaves Nagle on (a kept-alive answer's body then waited 40 ms
    # for the client's delayed ACK of its headers)
    assert _nodelay_of_accepted(proto) != 0


def test_asyncio_alone_leaves_protocol_0_sockets_with_nagle() -> None:
    """Why :func:`~acdm.web.connections.no_delay` is needed: the accepted socket of a
    protocol-0 listening socket has Nagle on under plain asyncio."""
    seen: list[int] = []

    async def main() -> None:
        listening = socket.socket(socket.AF_INET, socket.SOCK_STREAM, 0)
        listening.bind(("127.0.0.1", 0))
        made = asyncio.Event()

        class Plain(asyncio.Protocol):
            def connection_made(self, transport: asyncio.BaseTransport) -> None:
                sock = transport.get_extra_info("socket")
                seen.append(sock.getsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY))
                made.set()
                transport.close()

        server = await asyncio.get_running_loop().create_server(Plain, sock=listening)
        try:
            _, writer = await asyncio.open_connection(*listening.getsockname()[:2])
            await asyncio.wait_for(made.wait(), 10)
            writer.close()
        finally:
            server.close()

    asyncio.run(main())
    assert seen == [0]
