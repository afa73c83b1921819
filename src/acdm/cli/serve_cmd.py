"""``acdm serve [FILE]``: the web configurator on a local port."""

from __future__ import annotations

import argparse
import contextlib
import os
import socket
from pathlib import Path
from typing import Any

import yaml

from acdm.cli.common import EXIT_OK, Output
from acdm.errors import RobotFileError


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``serve`` command."""
    p = sub.add_parser("serve", parents=[common], help="web configurator on a local port",
                       description="Serve the web configurator (needs the 'web' extra: "
                       "pip install 'acdm[web]'). Prints the address; opens nothing.")
    p.add_argument("file", nargs="?", metavar="FILE",
                   help="robot file to start with (its catalogs are the user's catalogs)")
    p.add_argument("--host", default="127.0.0.1",
                   help="address to bind (default 127.0.0.1, this machine only)")
    p.add_argument("--port", type=int, default=8765, help="port (default 8765; 0: any free)")
    p.add_argument("--allow-host", action="append", default=[], metavar="NAME",
                   help="a host name the page may be opened with besides localhost and the "
                   "bound address (repeatable; e.g. this machine's name on the network)")
    p.add_argument("--catalog", action="append", default=[], metavar="FILE",
                   help="a user catalog file, or a module set that ships with acdm by its "
                   "name (acdm:improv; repeatable)")
    p.add_argument("--examples", metavar="DIR", default=None,
                   help="folder of the robot files the page's example menu offers (default: "
                   "FILE's folder; without FILE ./examples or the examples of the source "
                   "checkout)")
    p.add_argument("--no-warm-up", action="store_true",
                   help="do not compile the kernels in the background (the page then "
                   "uses the numpy kernels, without collision checks, until `acdm "
                   "warm-up` has built them)")
    p.set_defaults(run=run)


def initial_state(file: str | None, catalogs: list[str]) -> tuple[dict[str, Any], list[Path]]:
    """The robot mapping to show first and the catalog files (absolute), checked."""
    from acdm.catalog.portable import catalog_source, is_portable, shipped_set
    from acdm.io.robot_file import load_description

    paths = [catalog_source(c, path="--catalog").resolve() for c in catalogs]
    if file is None:
        from acdm.web.api import DEFAULT_ROBOT

        robot = dict(DEFAULT_ROBOT)
    else:
        load_description(file)  # reports a bad file here, with its line
        with open(file, encoding="utf-8") as handle:
            robot = yaml.safe_load(handle)
        base = Path(file).resolve().parent
        paths = [shipped_set(c, path=file) if is_portable(c)
                 else (base / c) if not os.path.isabs(c) else Path(c)
                 for c in robot.pop("catalogs", [])] + paths
    for path in paths:
        if not path.is_file():
            raise RobotFileError(f"catalog file {str(path)!r} does not exist")
    return robot, paths


def examples_folder(file: str | None, examples: str | None) -> Path | None:
    """The folder of the page's example menu (see ``--examples``), or ``None``."""
    if examples is not None:
        folder = Path(examples)
        if not folder.is_dir():
            raise RobotFileError(f"--examples {examples!r} is not a folder")
        return folder.resolve()
    if file is not None:
        return Path(file).resolve().parent
    for folder in (Path("examples"), Path(__file__).resolve().parents[3] / "examples"):
        if folder.is_dir():
            return folder.resolve()
    return None


def web_config(args: argparse.Namespace) -> Any:
    """The server's :class:`~acdm.web.api.WebConfig` from the command's arguments."""
    from acdm.web.api import WebConfig
    from acdm.web.examples import (
        DEFAULT_EXAMPLE,
        example_catalogs,
        example_pose,
        list_examples,
        read_example,
    )
    from acdm.web.hosts import LOCAL_NAMES

    robot, catalogs = initial_state(args.file, args.catalog)
    folder = examples_folder(args.file, args.examples)
    q = None
    if args.file is not None and folder is not None \
            and Path(args.file).resolve() == folder / f"{Path(args.file).stem}.yaml":
        q = example_pose(Path(args.file).stem)  # an example opens at its own pose
    if args.file is None and DEFAULT_EXAMPLE in {e["name"] for e in list_examples(folder)}:
        robot, q = read_example(folder, DEFAULT_EXAMPLE), example_pose(DEFAULT_EXAMPLE)
    bound = () if args.host in ("0.0.0.0", "::", "") else (args.host,)
    return WebConfig(catalogs=tuple(catalogs), initial=robot, examples=folder,
                     known_catalogs=example_catalogs(folder),
                     initial_q=None if q is None else tuple(q),
                     hosts=(*LOCAL_NAMES, *bound, *args.allow_host))


def listening_socket(host: str, port: int) -> socket.socket:
    """A TCP socket bound to ``host:port`` (bound here, so that an address in use or not
    of this machine is one line of error rather than the server's log).

    Raises:
        OSError: The address cannot be bound.
    """
    family, kind, proto, _, address = socket.getaddrinfo(
        host or None, port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE)[0]
    sock = socket.socket(family, kind, proto)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind(address)
    except OSError:
        sock.close()
        raise
    return sock


def run(args: argparse.Namespace, out: Output) -> int:
    """Start the server and serve until interrupted."""
    if not 0 <= args.port <= 65535:
        out.stderr.write(f"acdm serve: --port {args.port} is not a port number (0 to "
                         "65535; 0 picks a free one)\n")
        return 2
    try:
        import uvicorn

        from acdm.web.connections import server_config
        from acdm.web.hosts import is_loopback
        from acdm.web.kernels import start_compile, stop_compile
        from acdm.web.server import create_app
    except ImportError as error:
        out.stderr.write(f"acdm serve needs the 'web' extra: pip install 'acdm[web]' "
                         f"({error})\n")
        return 2
    cfg = web_config(args)
    try:
        sock = listening_socket(args.host, args.port)
    except (OSError, OverflowError) as error:
        out.stderr.write(f"acdm serve: cannot listen on {args.host}:{args.port}: "
                         f"{getattr(error, 'strerror', None) or error}\n")
        return 2
    if not is_loopback(args.host):
        out.stderr.write(f"acdm serve: warning: listening on {args.host}, so other machines "
                         "can reach the page, which has no login; it answers requests to "
                         f"{', '.join(cfg.hosts)} (add names with --allow-host)\n")
    compiling = not args.no_warm_up and start_compile()
    if compiling:
        out.stderr.write("acdm serve: compiling the kernels in the background (once, about "
                         "a minute); the page answers with the numpy kernels meanwhile\n")
    app = create_app(cfg)
    server = uvicorn.Server(server_config(app, cfg.limits, log_level="warning"))
    original = server.startup

    async def startup(sockets: Any = None) -> None:
        await original(sockets)
        for s in server.servers:
            for sock in s.sockets:
                host, port = sock.getsockname()[:2]
                out.stdout.write(f"acdm serve: http://{host}:{port}/  (Ctrl-C to stop)\n")
                out.stdout.flush()

    server.startup = startup  # type: ignore[method-assign]
    try:
        with sock, contextlib.suppress(KeyboardInterrupt):  # uvicorn stops, then re-raises
            server.run(sockets=[sock])
    finally:
        if compiling:  # nothing this command started outlives it
            stop_compile()
    out.stdout.write("acdm serve: stopped\n")
    return EXIT_OK
