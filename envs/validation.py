"""What the env package's arguments are checked against: numbers that are not bools, positive integers.

Python counts ``True`` as the int 1, so a bare ``isinstance(value, (int, float))`` lets ``cost_scale=True``
through as 1.0; every check of a numeric argument in ``envs`` goes through these instead.
"""

from __future__ import annotations

import math

import numpy as np


def is_number(value) -> bool:
    """An int or float, numpy's included, and not a bool."""
    return isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, bool)


def is_finite_number(value) -> bool:
    """A finite :func:`is_number`."""
    return is_number(value) and math.isfinite(value)


def is_positive_finite(value) -> bool:
    """A finite :func:`is_number` above 0."""
    return is_finite_number(value) and value > 0


def is_positive_int(value) -> bool:
    """An int, numpy's included, not a bool, >= 1."""
    return isinstance(value, (int, np.integer)) and not isinstance(value, bool) and value >= 1
