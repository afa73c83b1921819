"""Killable worker processes: every computation of ``acdm serve`` runs in one, so that a
request past its time limit (or whose client went away) is really stopped.

A thread cannot be stopped from outside in Python; a process can. The pool keeps
``size`` worker processes ready and forks more, up to ``max_size``, when all are busy
(so a slow request does not make a cheap one wait). A worker past the time limit is
killed and replaced; nothing of its computation goes on.

On Linux the workers are forked from the server process, so that they start at once
with the library imported and its compiled kernels built (``acdm serve`` warms them up
before it serves); elsewhere they are spawned (each then imports the library itself).

A job is ``fn(config, *args)`` with ``fn`` a module-level function (picklable by
name) that returns JSON-ready data. The worker answers with the JSON text (numbers
must be finite: NaN and ±inf cannot be sent) or with an error as data:

- an :class:`~acdm.errors.AcdmError` becomes its :func:`error_data` (answered 422);
- arithmetic that overflows (``OverflowError``, ``FloatingPointError``, a non-finite
  result, a singular matrix) becomes a ``ModelError`` in words (422);
- anything else is a bug, reported as ``InternalError`` (500, with the class name).
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import multiprocessing
import sys
import warnings
from collections.abc import Awaitable, Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from multiprocessing.connection import Connection
from multiprocessing.process import BaseProcess
from typing import Any

__all__ = ["Busy", "Failure", "Job", "TimedOut", "Timing", "WorkerPool", "error_data"]

#: A job function: ``fn(config, *args)`` → JSON-ready data.
Job = Callable[..., Any]

_NUMERIC = (OverflowError, FloatingPointError, ZeroDivisionError)


class TimedOut(Exception):
    """A job that ran past its time limit (its worker was killed)."""


class Busy(Exception):
    """No worker came free within the wait allowed (the job was not started)."""


@dataclass(frozen=True)
class Failure(Exception):
    """A job that failed: ``status`` (422, 500 or 503) and the error as data."""

    status: int
    error: dict[str, Any]


@dataclass(frozen=True)
class Timing:
    """Where a job's time went, in seconds (the ``Server-Timing`` of its answer).

    Attributes:
        wait: Waiting for a free worker.
        job: The job in the worker: its computation and the JSON of its answer.
        hop: The rest of the round trip to the worker and back (the pipe, pickling,
            the threads and processes waking up).
    """

    wait: float
    job: float
    hop: float


def error_data(error: Exception) -> dict[str, Any]:
    """An acdm error as JSON: type, message, and where (line/column/expected, key path).

    A file error's message is given without the ``<mapping>`` stand-in for a file name
    (the page sends data, not a file), with where it is in the page's words in front
    (``R1's binding: …``, :func:`acdm.web.wording.key_words`; ``key_path`` keeps the
    file's key path).
    """
    from acdm.errors import FileError, ParseError

    data: dict[str, Any] = {"type": type(error).__name__, "message": str(error)}
    if isinstance(error, ParseError):
        data.update(message=error.message, detail=str(error), line=error.line,
                    column=error.column, text=error.text, expected=list(error.expected))
    elif isinstance(error, FileError) and error.path in ("<mapping>", "<string>"):
        from acdm.web.wording import key_words, page_message

        where = key_words(error.key_path)  # the page shows no file, so no key path
        text = page_message(error.message)
        data["message"] = f"{where}: {text}" if where else text
    for key in ("key_path", "line", "column"):
        value = getattr(error, key, None)
        if value is not None and key not in data:
            data[key] = list(value) if isinstance(value, tuple) else value
    return data


def _answer(config: Any, fn: Job, args: tuple[Any, ...]) -> tuple[str, Any, float]:
    """Run one job: ``("ok", json text, seconds)`` or ``(status, error data, seconds)``;
    ``seconds``: the job's time in the worker (its computation and JSON)."""
    import time

    started = time.perf_counter()
    status, data = _outcome(config, fn, args)
    return status, data, time.perf_counter() - started


def _outcome(config: Any, fn: Job, args: tuple[Any, ...]) -> tuple[str, Any]:
    import numpy as np

    from acdm.errors import AcdmError

    try:
        from acdm.web.kernels import choose

        choose()  # numpy kernels until the background compile is done
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)  # overflow: checked below
            result = fn(config, *args)
        return "ok", json.dumps(result, allow_nan=False, separators=(",", ":"))
    except AcdmError as error:
        return "422", error_data(error)
    except (*_NUMERIC, ValueError, np.linalg.LinAlgError):
        # Numbers that overflow float64 (a length of 1e308) or a computation that is
        # not defined for them; a ValueError here is JSON refusing a non-finite result.
        return "422", {"type": "ModelError", "message":
                       "the numbers of this robot are too large to compute with (a length "
                       "or a value overflows); use the lengths and values of a real robot"}
    except RecursionError:
        return "422", {"type": "ModelError", "message": "the robot is nested too deeply"}
    except MemoryError:
        return "422", {"type": "ModelError", "message": "the robot needs more memory "
                       "than this server has; try a smaller one"}
    except Exception as error:  # a bug in acdm: say so, still as JSON
        return "500", {"type": "InternalError", "message": "internal error "
                       f"({type(error).__name__}); please report it with the robot file"}


def _drop_inherited_sockets(keep: int) -> None:
    """Let go of the server's sockets that a forked worker holds copies of (the listening
    socket, the clients' connections): else a connection the server closes stays open
    for the client while the worker lives. Each is replaced by ``/dev/null`` rather
    than closed, so that a stale socket object of the parent that closes its number
    later cannot close a file the worker opened since."""
    import os
    import stat

    if not os.path.isdir("/proc/self/fd"):
        return
    null = os.open(os.devnull, os.O_RDWR)
    try:
        for name in os.listdir("/proc/self/fd"):
            fd = int(name)
            if fd < 3 or fd in (keep, null):
                continue
            with contextlib.suppress(OSError):  # (the listing's own descriptor is gone)
                if stat.S_ISSOCK(os.fstat(fd).st_mode):
                    os.dup2(null, fd)
    finally:
        os.close(null)


def _serve(config: Any, conn: Connection, inherited: list[int], nice: int = 0) -> None:
    """A worker's loop: read a job, send its answer; end when the server goes.

    ``inherited``: the server's ends of the other workers' pipes, which a forked worker
    holds copies of; closed, so that each worker's pipe closes with its own ends.
    ``nice``: added to the worker's scheduling niceness (a heavy lane's workers yield
    the cores to the quick lane and the server's own process)."""
    import os

    if nice and hasattr(os, "nice"):
        with contextlib.suppress(OSError):
            os.nice(nice)
    for fd in inherited:
        with contextlib.suppress(OSError):
            os.close(fd)
    if inherited:  # forked
        _drop_inherited_sockets(keep=conn.fileno())
    while True:
        try:
            fn, args = conn.recv()
        except (EOFError, OSError, KeyboardInterrupt):
            return
        try:
            conn.send(_answer(config, fn, args))
        except (BrokenPipeError, OSError):
            return


class _Worker:
    """One worker process and the server's end of its pipe."""

    def __init__(self, context: Any, config: Any, others: list[_Worker], nice: int = 0
                 ) -> None:
        mine, theirs = context.Pipe(duplex=True)
        inherited = [mine.fileno()] + [w.conn.fileno() for w in others] \
            if context.get_start_method() == "fork" else []
        self.process: BaseProcess = context.Process(
            target=_serve, args=(config, theirs, inherited, nice), daemon=True,
            name="acdm-web-worker")
        self.process.start()
        theirs.close()  # the server keeps its end only: a dead worker is then an EOF
        self.conn: Connection = mine
        self.key: str | None = None  # what the last job was about (its robot)

    def exchange(self, job: tuple[Job, tuple[Any, ...]]) -> tuple[str, Any, float]:
        self.conn.send(job)
        answer: tuple[str, Any, float] = self.conn.recv()
        return answer

    def kill(self) -> None:
        if self.process.is_alive():
            self.process.kill()
        self.process.join(timeout=5)
        self.conn.close()


class WorkerPool:
    """Worker processes for the server's jobs (see the module docstring).

    Args:
        config: Passed to every job as its first argument.
        size: Workers kept ready.
        max_size: Most workers at once (more are forked while all are busy).
        nice: Niceness added to the workers (see :func:`_serve`).
        waiting: Most jobs waiting for a worker; a job past them is :class:`Busy` at once.
    """

    def __init__(self, config: Any, size: int = 2, max_size: int = 4, nice: int = 0,
                 waiting: int = 1000) -> None:
        method = "fork" if sys.platform.startswith("linux") else "spawn"
        self._context = multiprocessing.get_context(method)
        self._config = config
        self._size, self._max = size, max(size, max_size)
        self._idle: list[_Worker] = []
        self._all: list[_Worker] = []
        self._freed: asyncio.Condition | None = None
        self._threads: ThreadPoolExecutor | None = None
        self.killed = 0
        self._nice, self._max_waiting, self._waiting = nice, waiting, 0

    def start(self) -> None:
        """Start the ready workers (also done on the first job)."""
        if self._threads is None:
            self._threads = ThreadPoolExecutor(max_workers=self._max,
                                               thread_name_prefix="acdm-web-wait")
        while len(self._all) < self._size:
            self._add()

    def _add(self) -> _Worker:
        worker = _Worker(self._context, self._config, self._all, self._nice)
        self._all.append(worker)
        self._idle.append(worker)
        return worker

    def stats(self) -> dict[str, Any]:
        """Workers, busy workers, workers killed so far and the workers' process ids."""
        return {"workers": len(self._all), "busy": len(self._all) - len(self._idle),
                "killed": self.killed,
                "pids": [w.process.pid for w in self._all if w.process.pid is not None]}

    async def _take(self, seconds: float, key: str | None) -> _Worker:
        if self._freed is None:
            self._freed = asyncio.Condition()
        async with self._freed:
            if not self._all:
                self.start()
            if not self._idle and len(self._all) < self._max:
                self._add()
            if not self._idle and self._waiting >= self._max_waiting:
                raise Busy("queue")
            self._waiting += 1
            try:
                await asyncio.wait_for(self._freed.wait_for(lambda: bool(self._idle)), seconds)
            except TimeoutError:
                raise Busy("wait") from None
            finally:
                self._waiting -= 1
            # The worker that last served the same robot has it built (and cached).
            same = [w for w in self._idle if key is not None and w.key == key]
            worker = same[0] if same else self._idle[-1]
            self._idle.remove(worker)
            worker.key = key
            return worker

    async def _give_back(self, worker: _Worker, dead: bool) -> None:
        assert self._freed is not None
        async with self._freed:
            if dead:
                self._all.remove(worker)
                worker.kill()
                if len(self._all) < self._size:
                    self._add()
            else:
                self._idle.append(worker)
            self._freed.notify()

    async def run(self, fn: Job, args: tuple[Any, ...], seconds: float,
                  gone: Callable[[], Awaitable[bool]] | None = None,
                  key: str | None = None, wait: float | None = None) -> str:
        """Run ``fn(config, *args)`` in a worker; its answer as JSON text
        (:meth:`run_timed` without the timing)."""
        text, _ = await self.run_timed(fn, args, seconds, gone, key, wait)
        return text

    async def run_timed(self, fn: Job, args: tuple[Any, ...], seconds: float,
                        gone: Callable[[], Awaitable[bool]] | None = None,
                        key: str | None = None, wait: float | None = None
                        ) -> tuple[str, Timing]:
        """Run ``fn(config, *args)`` in a worker; its answer as JSON text, and where
        the time went.

        Args:
            fn: The job function (module level).
            args: Its arguments after the config (picklable).
            seconds: Time limit of the computation.
            gone: Polled while the job runs: True when the client went away (the job is
                then stopped).
            key: What the job is about (e.g. its robot): an idle worker that last ran a job
                of the same key is preferred, since it holds that robot built.
            wait: Longest wait for a worker (default ``seconds``).

        Raises:
            Busy: No worker came free within ``wait``, or too many jobs wait already.
            TimedOut: Past ``seconds`` (the worker was killed), or the client went away.
            Failure: The job failed (status and error data).
        """
        loop = asyncio.get_running_loop()
        asked = loop.time()
        worker = await self._take(seconds if wait is None else wait, key)
        taken = loop.time()
        assert self._threads is not None
        reply = loop.run_in_executor(self._threads, worker.exchange, (fn, args))
        deadline = loop.time() + seconds
        dead = True
        try:
            while True:
                left = deadline - loop.time()
                if left <= 0:
                    raise TimedOut("limit")
                done, _ = await asyncio.wait({reply}, timeout=min(left, 0.25))
                if done:
                    break
                if gone is not None and await gone():
                    raise TimedOut("gone")
            try:
                status, data, job = reply.result()
            except (EOFError, OSError):
                raise Failure(503, {"type": "WorkerLost", "message":
                                    "the computation stopped unexpectedly (the server may be "
                                    "out of memory); try again or a smaller robot"}) from None
            dead = False
        finally:
            if dead:
                self.killed += 1
                # the killed worker's pipe ends in EOF: that answer is nobody's
                reply.add_done_callback(lambda f: f.cancelled() or f.exception())
            await self._give_back(worker, dead)
        if status != "ok":
            raise Failure(int(status), data)
        text: str = data
        back = loop.time()
        return text, Timing(wait=taken - asked, job=job, hop=max(0.0, back - taken - job))

    def close(self) -> None:
        """Stop every worker."""
        for worker in self._all:
            worker.kill()
        self._all.clear()
        self._idle.clear()
        self._freed = None  # bound to the event loop that is ending
        if self._threads is not None:
            self._threads.shutdown(wait=False, cancel_futures=True)
            self._threads = None
