"""Checks of a constructor's arguments: each stage and aligner refuses, when built, a value no call could run with.

The message names the argument and its value, ``delta=-1: must be > 0``; the error carries the argument
(:attr:`ArgumentError.argument`), so the command line prefixes its config key (``lfd: resample.delta=-1: must be
> 0``, :func:`lfd.pipeline.instantiate`) and Python and the command line refuse the same values in the same words.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping, Sequence
from numbers import Integral, Real
from typing import Any

__all__ = ["ArgumentError", "count", "finite", "non_negative", "one_of", "positive"]


class ArgumentError(ValueError):
    """An argument no call could run with; the message is ``<argument>=<value>: <what it must be>``.

    Parameters
    ----------
    argument : str
        The parameter's name, as the constructor (and the config node) spells it.
    value : object
        The value given.
    must : str
        What the value must be, e.g. ``"must be > 0"``.
    """

    def __init__(self, argument: str, value: Any, must: str) -> None:
        self.argument = argument
        shown = "(empty)" if isinstance(value, str) and value == "" else value
        super().__init__(f"{argument}={shown}: {must}")


def _kind(value: Any) -> str:
    """The value's type as a config spells it (an OmegaConf ListConfig is a list)."""
    if isinstance(value, Mapping):
        return "dict"
    if isinstance(value, Sequence) and not isinstance(value, str):
        return "list"
    return type(value).__name__


def _is_number(value: Any) -> bool:
    return isinstance(value, Real) and not isinstance(value, bool)


def finite(argument: str, value: Any) -> float:
    """``value`` as a float, refused unless a finite number.

    Raises
    ------
    ArgumentError
        ``<argument>=<value>: must be a number, not <type>`` or ``... must be a finite number``.
    """
    if not _is_number(value):
        raise ArgumentError(argument, value, f"must be a number, not {_kind(value)}")
    if not math.isfinite(value):
        raise ArgumentError(argument, value, "must be a finite number")
    return float(value)


def positive(argument: str, value: Any) -> float:
    """``value`` as a float, refused unless a finite number > 0 (a step, a tolerance, a distance).

    Raises
    ------
    ArgumentError
        ``<argument>=<value>: must be > 0`` (or ``must be a number > 0, not <type>``, ``must be a finite number``).
    """
    if not _is_number(value):
        raise ArgumentError(argument, value, f"must be a number > 0, not {_kind(value)}")
    if not finite(argument, value) > 0.0:
        raise ArgumentError(argument, value, "must be > 0")
    return float(value)


def non_negative(argument: str, value: Any) -> float:
    """``value`` as a float, refused unless a finite number >= 0 (a factor, a length scale that may be zero).

    Raises
    ------
    ArgumentError
        ``<argument>=<value>: must be >= 0`` (or ``must be a number, not <type>``, ``must be a finite number``).
    """
    if not finite(argument, value) >= 0.0:
        raise ArgumentError(argument, value, "must be >= 0")
    return float(value)


def count(argument: str, value: Any, least: int, words: Collection[str] = ()) -> Any:
    """``value`` as an int, refused unless a whole number >= ``least``, or one of ``words`` (kept as given).

    Raises
    ------
    ArgumentError
        ``<argument>=<value>: must be an integer >= <least>`` (``or '<word>'`` for each word), or ``must be a
        finite number``.
    """
    if isinstance(value, str) and value in words:
        return value
    if _is_number(value) and not math.isfinite(value):
        raise ArgumentError(argument, value, "must be a finite number")
    whole = isinstance(value, Integral) or (_is_number(value) and float(value).is_integer())
    if isinstance(value, bool) or not whole or value < least:
        raise ArgumentError(argument, value, f"must be an integer >= {least}" + "".join(f" or '{word}'"
                                                                                          for word in words))
    return int(value)


def one_of(argument: str, value: Any, choices: Sequence[Any]) -> Any:
    """``value`` as given, refused unless one of ``choices`` (a method, a loss, a phase).

    Raises
    ------
    ArgumentError
        ``<argument>=<value>: must be one of (<choices>)``.
    """
    if value not in tuple(choices):
        raise ArgumentError(argument, value, f"must be one of {tuple(choices)}")
    return value
