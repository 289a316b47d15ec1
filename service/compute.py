"""The per-request compute bound: batches and sweeps run in a small thread pool of their own,
and a request whose evaluation has not finished within ``request_timeout_s`` is answered 503.

A Python thread cannot be interrupted. An evaluation over the bound is abandoned, not stopped:
its thread finishes the work (numpy, no I/O) and the result is dropped. What bounds the damage
is the pool: ``max_concurrent_evaluations`` threads per worker process, so at most that many
evaluations run at once, abandoned ones included, and the CPU they can take is bounded however
many requests time out. An evaluation still waiting for a thread when its request times out is
taken off the queue and never starts. On shutdown the process waits for the evaluations that are
still running (each at most one batch's work). The single-aircraft route is not bounded: it is
constant-time work, done on the event loop without a thread hop.
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any, TypeVar

import anyio
from starlette.requests import Request

from service.budget import ResponseBudget, busy_problem, reserve_answer
from service.errors import ProblemException, problem
from service.metrics import observe_timeout

__all__ = ["ComputeGate", "evaluate_bounded", "timeout_problem"]

T = TypeVar("T")


def timeout_problem(seconds: float) -> dict[str, Any]:
    """The 503 problem for an evaluation over the compute bound."""
    detail = (
        f"The evaluation did not finish within {seconds:g} s, the limit for one request; "
        "a smaller batch or sweep answers sooner."
    )
    return problem(503, "timeout", "Service Unavailable", detail)


class ComputeGate:
    """``max_concurrent_evaluations`` threads and the time limit of each request's evaluation."""

    def __init__(self, timeout_s: float, slots: int) -> None:
        self.timeout_s = timeout_s
        self.slots = slots
        self._pool: ThreadPoolExecutor | None = None

    def _executor(self) -> ThreadPoolExecutor:
        if self._pool is None:  # threads start on first use, one at a time, up to ``slots``
            self._pool = ThreadPoolExecutor(self.slots, thread_name_prefix="drcore-eval")
        return self._pool

    async def run(self, func: Callable[..., T], *args: Any) -> T:
        """``func(*args)`` in the pool; a :class:`ProblemException` (503) past the time limit."""
        future = asyncio.wrap_future(self._executor().submit(func, *args))
        with anyio.move_on_after(self.timeout_s) as scope:
            # Cancelling the wrapped future cancels the pool's, which drops the job if it has
            # not started; a running job cannot be cancelled and runs to its end.
            return await future
        assert scope.cancelled_caught
        observe_timeout()
        raise ProblemException(timeout_problem(self.timeout_s))

    def close(self) -> None:
        """Drop the queued evaluations; the running ones finish in their threads."""
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None


async def evaluate_bounded(
    request: Request, func: Callable[..., T], body: bytes, *args: Any, inline: bool = False
) -> T:
    """Run ``func(body, *args)`` under the compute bound of ``request``'s application, once the
    expected answer to ``body`` fits in the worker's response budget (a 503 with
    ``Retry-After`` if it does not within ``response_wait_s``). ``inline``: work as short as a
    single evaluation's, run here on the event loop rather than in the pool (whose thread hop
    would cost it more)."""
    budget: ResponseBudget | None = getattr(request.app.state, "response_budget", None)
    if budget is not None and not await reserve_answer(budget, request.scope["state"], len(body)):
        raise ProblemException(busy_problem(), {"Retry-After": budget.retry_after()})
    if inline:
        return func(body, *args)
    gate: ComputeGate = request.app.state.compute
    return await gate.run(func, body, *args)
