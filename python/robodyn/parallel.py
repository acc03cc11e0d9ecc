"""Threads of batch evaluations.

Every batch call, a Robot method given (T, N) inputs or any ``robodyn._core.*_batch``
function, splits its T samples into contiguous chunks, one C++ thread and one workspace per
chunk, with the GIL released; the results are those of one thread, bit for bit, and an error in
any sample raises the ValueError of the first failing sample, as with one thread. How many
threads a batch uses:

- ``threads=n`` of the Robot method, for that call;
- else the setting of ``with robodyn.threads(n):`` in the calling Python thread;
- else the default of ``robodyn.set_num_threads(n)`` (1 until set).

Single samples ((N,) inputs) always run in the calling thread. A thread is started per chunk
and call (some tens of microseconds), so threads pay off from a few hundred samples on.
"""

from __future__ import annotations

from contextlib import contextmanager
from typing import Any, Callable, Iterator, Optional

from . import _core

__all__ = ["get_num_threads", "set_num_threads", "threads"]


def set_num_threads(n: int) -> None:
    """Sets the default number of threads of batch calls (n >= 1; ValueError otherwise)."""
    _core.set_num_threads(n)


def get_num_threads() -> int:
    """The default number of threads of batch calls (1 until set_num_threads changes it)."""
    return _core.get_num_threads()


@contextmanager
def threads(n: Optional[int]) -> Iterator[None]:
    """Within the block, the batches this Python thread starts use n threads (n >= 1); None
    leaves the setting as it is. Other Python threads keep theirs."""
    if n is None:
        yield
        return
    previous = _core.set_batch_threads(n)
    try:
        yield
    finally:
        _core.set_batch_threads(previous)


def run_batch(batch: Callable[..., Any], n: Optional[int], *args: Any) -> Any:
    """batch(*args) in n threads (None: the setting above), skipping the context manager for
    None (its entry and exit cost about a microsecond)."""
    if n is None:
        return batch(*args)
    with threads(n):
        return batch(*args)
