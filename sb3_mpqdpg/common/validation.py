"""What the algorithm's arguments are checked against: numbers that are not bools, whole numbers, counts.

Python counts ``True`` as the int 1, so a bare ``isinstance(value, (int, float))`` lets ``n_actors=True`` or
``mirror_probability=True`` through as 1; every numeric check in ``sb3_mpqdpg`` goes through these instead.
(The env package has its own, ``envs.validation``: the algorithm knows nothing of the env.)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def is_number(value: Any) -> bool:
    """An int or float, numpy's included, and not a bool."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)


def is_finite_number(value: Any) -> bool:
    """A finite :func:`is_number`."""
    return is_number(value) and math.isfinite(value)


def is_whole_number(value: Any, minimum: int = 0) -> bool:
    """A finite :func:`is_number` equal to an int (``5e4`` from YAML is a float), of at least ``minimum``."""
    return is_finite_number(value) and value == int(value) and value >= minimum


def is_count(value: Any, minimum: int = 1) -> bool:
    """An int, numpy's included, not a bool (nor a float, even a whole one), of at least ``minimum``."""
    return isinstance(value, (int, np.integer)) and not isinstance(value, bool) and value >= minimum
