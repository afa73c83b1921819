"""``acdm serve [FILE]``: the web configurator on a local port."""

from __future__ import annotations

import argparse
import contextlib
import os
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
    p.add_argument("--catalog", action="append", default=[], metavar="FILE",
                   help="a user catalog file (repeatable)")
    p.add_argument("--no-warm-up", action="store_true",
                   help="skip compiling the FK/IK kernels before serving")
    p.set_defaults(run=run)


def initial_state(file: str | None, catalogs: list[str]) -> tuple[dict[str, Any], list[Path]]:
    """The robot mapping to show first and the catalog files (absolute), checked."""
    from acdm.io.robot_file import load_description

    paths = [Path(c).resolve() for c in catalogs]
    if file is None:
        from acdm.web.api import DEFAULT_ROBOT

        robot = dict(DEFAULT_ROBOT)
    else:
        load_description(file)  # reports a bad file here, with its line
        with open(file, encoding="utf-8") as handle:
            robot = yaml.safe_load(handle)
        base = Path(file).resolve().parent
        paths = [(base / c) if not os.path.isabs(c) else Path(c)
                 for c in robot.pop("catalogs", [])] + paths
    for path in paths:
        if not path.is_file():
            raise RobotFileError(f"catalog file {str(path)!r} does not exist")
    return robot, paths


def run(args: argparse.Namespace, out: Output) -> int:
    """Start the server and serve until interrupted."""
    try:
        import uvicorn

        from acdm.web.api import WebConfig, warm_up
        from acdm.web.server import create_app
    except ImportError as error:
        out.stderr.write(f"acdm serve needs the 'web' extra: pip install 'acdm[web]' "
                         f"({error})\n")
        return 2
    robot, catalogs = initial_state(args.file, args.catalog)
    if not args.no_warm_up:
        out.stderr.write("acdm serve: preparing the compiled kernels (slow only on the "
                         "first run)…\n")
        warm_up()
    app = create_app(WebConfig(catalogs=tuple(catalogs), initial=robot))
    config = uvicorn.Config(app, host=args.host, port=args.port, log_level="warning")
    server = uvicorn.Server(config)
    original = server.startup

    async def startup(sockets: Any = None) -> None:
        await original(sockets)
        for s in server.servers:
            for sock in s.sockets:
                host, port = sock.getsockname()[:2]
                out.stdout.write(f"acdm serve: http://{host}:{port}/  (Ctrl-C to stop)\n")
                out.stdout.flush()

    server.startup = startup  # type: ignore[method-assign]
    with contextlib.suppress(KeyboardInterrupt):  # uvicorn stops cleanly, then re-raises
        server.run()
    out.stdout.write("acdm serve: stopped\n")
    return EXIT_OK
