"""The BLAS thread pool around jointnet's many small dense problems.

jointnet's reduction, nested release states and decay prediction solve thousands of
small dense eigenproblems and products (tens to a few hundred rows each). A threaded
BLAS starts, wakes and synchronises its threads on every one of them, which costs far
more than the arithmetic: measured side by side on a 2-core machine, the antenna's
``jointnet run`` took several times longer with OpenBLAS's default pool than with one
thread (``benchmarks/bench_threads.py``, docs/performance.md).

So the public entry points that are dominated by such problems run with the BLAS pool
limited to **one thread**, through :mod:`threadpoolctl` (the limit is restored on
return; nothing else in the process changes). An explicit choice always wins:

- ``JOINTNET_BLAS_THREADS=n`` in the environment: ``n`` threads (``0`` or ``default``:
  leave the pool as it is);
- a BLAS thread variable set by the user (``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS``,
  ``MKL_NUM_THREADS``, ``BLIS_NUM_THREADS``): the pool is left as that made it;
- ``with jointnet.blas_threads(n): ...`` around a call: ``n`` threads (``None``: the
  rules above); the entry points called inside keep it.
"""

from __future__ import annotations

import functools
import os
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any, TypeVar

from jointnet.errors import InputError

__all__ = ["ENV_VAR", "DEFAULT_THREADS", "blas_thread_limit", "blas_threads", "limits_blas"]

#: Environment variable with the user's BLAS thread count for jointnet's dense stages.
ENV_VAR = "JOINTNET_BLAS_THREADS"
#: jointnet's own choice when nothing else is set: the small problems run fastest on one.
DEFAULT_THREADS = 1
#: Variables by which a user sets the BLAS pool of the whole process; jointnet respects them.
BLAS_ENV_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS")

_F = TypeVar("_F", bound=Callable[..., Any])
_state = threading.local()  # depth and limit of jointnet's own blocks in this thread


def blas_thread_limit(n: int | None = None) -> int | None:
    """The BLAS thread count jointnet applies, or None to leave the pool as it is.

    Parameters
    ----------
    n : int, optional
        An explicit count (>= 1), or 0 to leave the pool alone. Without it: the
        environment variable :data:`ENV_VAR`, then a user's ``*_NUM_THREADS`` variable
        (None), then :data:`DEFAULT_THREADS`.

    Raises
    ------
    InputError
        On a negative ``n`` or an :data:`ENV_VAR` that is not a count (the message names
        the variable and the value).

    Examples
    --------
    >>> blas_thread_limit(2)
    2
    >>> blas_thread_limit(0) is None
    True
    """
    if n is not None:
        if isinstance(n, bool) or not isinstance(n, int) or n < 0:
            raise InputError(f"must be an integer >= 0, got {n!r}", item="blas_threads.n")
        return n or None
    raw = os.environ.get(ENV_VAR, "").strip()
    if raw:
        if raw.lower() in ("0", "default", "auto"):
            return None
        try:
            value = int(raw)
        except ValueError:
            value = -1
        if value < 1:
            raise InputError(
                "must be a thread count >= 1, or 0 / 'default' to leave the BLAS pool "
                f"as it is, got {raw!r}",
                item=f"environment variable {ENV_VAR}",
            )
        return value
    if any(os.environ.get(v, "").strip() for v in BLAS_ENV_VARS):
        return None
    return DEFAULT_THREADS


def _controller() -> Any:
    # a fresh one per limited block (~1-7 ms: it inspects the loaded libraries), so that
    # a BLAS loaded after the first call (scipy's own OpenBLAS after numpy's) is limited too
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


@contextmanager
def blas_threads(n: int | None = None) -> Iterator[int | None]:
    """Limit the BLAS thread pool for a block (or, as a decorator, a function).

    The limit follows :func:`blas_thread_limit`; it is restored on exit. Inside another
    ``blas_threads`` block (the caller's, or an outer entry point's) the outer limit is
    kept unless ``n`` is given explicitly.

    Parameters
    ----------
    n : int, optional
        BLAS threads for the block (0: leave the pool alone). Default: the rules of
        :func:`blas_thread_limit`.

    Yields
    ------
    int or None
        The limit in force (None: the pool as it was).

    Examples
    --------
    >>> with blas_threads(1) as n:
    ...     n
    1
    """
    depth = getattr(_state, "depth", 0)
    outer = getattr(_state, "limit", None)
    if n is not None:
        limit = blas_thread_limit(n)
    elif depth:
        # inside another block: its limit, applied again so that a BLAS library loaded
        # since (scipy's OpenBLAS, when the CLI's command imports scipy) is limited too
        limit = outer
    else:
        limit = blas_thread_limit()
    limiter = None
    if limit is not None:
        limiter = _controller().limit(limits=limit, user_api="blas")
    _state.depth, _state.limit = depth + 1, limit
    try:
        yield limit
    finally:
        _state.depth, _state.limit = depth, outer
        if limiter is not None:
            limiter.restore_original_limits()


def limits_blas(func: _F) -> _F:
    """Decorator: run ``func`` inside :func:`blas_threads` (jointnet's default policy)."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        with blas_threads():
            return func(*args, **kwargs)

    return wrapper  # type: ignore[return-value]
