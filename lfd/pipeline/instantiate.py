"""The one place where configuration turns into objects.

Every ``_target_`` in ``conf/`` is built here, through :func:`hydra.utils.instantiate`, after a check that the target
lives under an allowed prefix (Hydra 1.4 will ask for such an allow-list). ``lfd.`` is always allowed; a user's own
stage is allowed by adding its package to ``allowed_targets`` in the config (or the ``prefixes`` argument).

Before a node is built, its parameters are checked (:func:`check_parameters`): a value that would make every group
fail (a NaN or infinite number, ``delta <= 0``, ``n_components < 1``, an empty list of shapes) is refused with the
command-line key that holds it, before any work starts.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from typing import Any

__all__ = [
    "ALLOWED_PREFIXES",
    "ConfigError",
    "TargetNotAllowed",
    "check_parameters",
    "check_runner",
    "instantiate",
    "targets",
]

#: Prefixes that may always be built: the library itself and the standard library's plain containers.
ALLOWED_PREFIXES: tuple[str, ...] = ("lfd.",)


class TargetNotAllowed(ValueError):
    """A ``_target_`` outside the allow-list."""


class ConfigError(ValueError):
    """A parameter no group could run with, or a stage that cannot be built; the message names the key."""


def _positive(value: Any) -> bool:
    return value > 0


def _count(least: int) -> Callable[[Any], bool]:
    return lambda value: float(value).is_integer() and value >= least


#: Parameter name -> (test, what the value must be); applies to the parameter in any stage that has it.
#: The value must be a number (or null), or one of :data:`PARAMETER_WORDS`.
PARAMETER_RULES: dict[str, tuple[Callable[[Any], bool], str]] = {
    "delta": (_positive, "> 0"),
    "delta_start": (_positive, "> 0"),
    "max_hausdorff": (_positive, "> 0"),
    "tolerance": (_positive, "> 0"),
    "speed": (_positive, "> 0"),
    "n_components": (_count(1), "an integer >= 1"),
    "n_points": (_count(2), "an integer >= 2"),
    "n_samples": (_count(2), "an integer >= 2"),
    "n_demos": (_count(1), "an integer >= 1"),
    "n_sets": (_count(1), "an integer >= 1"),
    "max_iter": (_count(1), "an integer >= 1"),
    "epochs": (_count(1), "an integer >= 1"),
}


#: Words a numeric parameter may hold instead of a number (``align.n_components=auto``: chosen by BIC).
PARAMETER_WORDS: dict[str, tuple[str, ...]] = {"n_components": ("auto",)}


def check_parameters(config: Any, key: str) -> None:
    """Refuse the parameters of a node that would make every group fail.

    Every number must be finite; the parameters of :data:`PARAMETER_RULES` must be numbers (not a string, a list or
    a boolean) that meet their rule; a list (shapes, symbols) must not be empty (``null`` means all).

    Parameters
    ----------
    config : DictConfig or dict
        A stage node.
    key : str
        Its key in the config (``"resample"``), for the message: ``resample.delta=-1.0: must be > 0``.

    Raises
    ------
    ConfigError
        Naming the first offending key and its value.
    """
    from omegaconf import DictConfig, ListConfig, OmegaConf

    if isinstance(config, DictConfig | ListConfig):
        config = OmegaConf.to_container(config, resolve=True)
    if not isinstance(config, Mapping):
        return
    for name, value in config.items():
        if str(name).startswith("_") or value is None:
            continue
        where = f"{key}.{name}"
        rule = PARAMETER_RULES.get(str(name))
        if (rule is not None and (isinstance(value, bool) or not isinstance(value, int | float))
                and value not in PARAMETER_WORDS.get(str(name), ())):
            words = "".join(f" or '{word}'" for word in PARAMETER_WORDS.get(str(name), ()))
            shown = "(empty)" if value == "" else value
            raise ConfigError(f"{where}={shown}: must be a number {rule[1]}{words}, not {type(value).__name__}")
        if isinstance(value, Mapping):
            check_parameters(value, where)
            continue
        if isinstance(value, list | tuple):
            if not value:
                raise ConfigError(f"{where}=[]: empty; name at least one, or set it to null for all")
            continue
        if isinstance(value, bool) or not isinstance(value, int | float):
            continue
        if not math.isfinite(value):
            raise ConfigError(f"{where}={value}: must be a finite number")
        if rule is not None and not rule[0](value):
            raise ConfigError(f"{where}={value}: must be {rule[1]}")


def check_runner(config: Any, key: str = "runner") -> None:
    """Refuse a ``runner`` node whose values no run could use (before any file is written).

    ``n_jobs`` must be an integer >= 1, ``threads`` null or an integer >= 1, ``progress`` true or false.

    Raises
    ------
    ConfigError
        Naming the key and its value, e.g. ``runner.n_jobs=0: must be an integer >= 1``.
    """
    from omegaconf import DictConfig, OmegaConf

    if isinstance(config, DictConfig):
        config = OmegaConf.to_container(config, resolve=True)
    config = dict(config or {})
    for name, nullable in (("n_jobs", False), ("threads", True)):
        value = config.get(name)
        if value is None and nullable:
            continue
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            shown = "(empty)" if value == "" else value
            raise ConfigError(f"{key}.{name}={shown}: must be an integer >= 1" + (" or null" if nullable else ""))
    if not isinstance(config.get("progress", True), bool):
        raise ConfigError(f"{key}.progress={config['progress']}: must be true or false")


def targets(config: Any) -> list[str]:
    """Every ``_target_`` string in a (nested) config, depth first."""
    from omegaconf import DictConfig, ListConfig, OmegaConf

    if isinstance(config, DictConfig | ListConfig):
        config = OmegaConf.to_container(config, resolve=False)
    found: list[str] = []
    if isinstance(config, Mapping):
        if "_target_" in config:
            found.append(str(config["_target_"]))
        for value in config.values():
            found.extend(targets(value))
    elif isinstance(config, list | tuple):
        for value in config:
            found.extend(targets(value))
    return found


def instantiate(config: Any, prefixes: Iterable[str] = (), key: str | None = None, **kwargs: Any) -> Any:
    """Build the object a config node describes, after checking its targets against the allow-list.

    Parameters
    ----------
    config : DictConfig or dict
        A node with ``_target_`` (nested nodes are built too, as Hydra does).
    prefixes : iterable of str
        Extra allowed prefixes, e.g. ``["my_lab.stages."]``; ``lfd.`` is always allowed.
    key : str, optional
        The node's key in the config (``"resample"``): its parameters are checked first (:func:`check_parameters`)
        and a constructor's error is raised as a :class:`ConfigError` that names it.
    **kwargs
        Passed to :func:`hydra.utils.instantiate` (overrides of the node's parameters).

    Raises
    ------
    TargetNotAllowed
        When a ``_target_`` is not under an allowed prefix; the message names the target and the allow-list.
    ConfigError
        With ``key``: a parameter that no group could run with, or a constructor that refused its parameters.
    """
    from hydra.errors import InstantiationException
    from hydra.utils import instantiate as hydra_instantiate

    allowed = ALLOWED_PREFIXES + tuple(prefixes)
    for target in targets(config):
        if not target.startswith(allowed):
            raise TargetNotAllowed(
                f"_target_ '{target}' is not allowed; allowed prefixes: {list(allowed)} "
                f"(add yours to 'allowed_targets' in the config)"
            )
    if key is None:
        return hydra_instantiate(config, **kwargs)
    check_parameters(config, key)
    try:
        return hydra_instantiate(config, **kwargs)
    except InstantiationException as error:
        cause = error.__cause__ if error.__cause__ is not None else error
        named = str(cause).split("=", 1)[0] in config  # "n_components=0: ..." names one of the node's keys
        raise ConfigError(f"{key}{'.' if named else ': '}{cause}") from cause
