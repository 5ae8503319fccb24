"""Flushing denormal floats to zero around CPU training.

With Adam and the critics' L2 weight decay (1e-2, Appendix B), weights that get little gradient
decay into the denormal range, where x86 arithmetic is very slow: a long run slows down by up to
~10x (measured, see ``docs/mpqdpg.md``). ``torch.set_flush_denormal`` is process-wide, so it is
switched on only while training runs and put back as it was afterwards.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

import torch as th


def flush_denormals_enabled() -> bool:
    """Whether denormal float32 values are currently flushed to zero (probed, torch has no getter)."""
    return th.tensor([1e-40], dtype=th.float32).mul(1.0).item() == 0.0


@contextlib.contextmanager
def flush_denormals(enabled: bool = True) -> Iterator[None]:
    """Within the block, flush denormals to zero if ``enabled``; restore the previous setting after.

    Where the CPU does not support it (``set_flush_denormal`` returns False) nothing changes.
    """
    if not enabled:
        yield
        return
    previous = flush_denormals_enabled()
    th.set_flush_denormal(True)
    try:
        yield
    finally:
        th.set_flush_denormal(previous)
