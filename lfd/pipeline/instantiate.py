"""The one place where configuration turns into objects.

Every ``_target_`` in ``conf/`` is built here, through :func:`hydra.utils.instantiate`, after a check that the target
lives under an allowed prefix (Hydra 1.4 will ask for such an allow-list). ``lfd.`` is always allowed; a user's own
stage is allowed by adding its package to ``allowed_targets`` in the config (or the ``prefixes`` argument).

Before a node is built, its values are checked (:func:`check_parameters`: no NaN or infinite number, no empty list
of shapes); then its class checks its own arguments when built (``delta <= 0``, ``n_components < 1``: each rule is in
its constructor, :mod:`lfd._arguments`), and a refusal names the command-line key that holds the value,
``resample.delta=-1: must be > 0``, before any work starts.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from lfd._arguments import ArgumentError, finite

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
    """A value no group could run with, or a stage that refused its arguments; the message names the key."""


def check_parameters(config: Any, key: str) -> None:
    """Refuse the values of a node that no stage could use, whatever its parameters are named.

    Every number must be finite and a list (shapes, symbols) must not be empty (``null`` means all). What each
    parameter must be (``delta > 0``, ``n_components >= 1``) is its class's own rule, checked by its constructor
    (:mod:`lfd._arguments`); :func:`instantiate` names the key of a refused argument.

    Parameters
    ----------
    config : DictConfig or dict
        A stage node.
    key : str
        Its key in the config (``"resample"``), for the message: ``resample.delta=nan: must be a finite number``.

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
        if isinstance(value, Mapping):
            check_parameters(value, where)
        elif isinstance(value, list | tuple):
            if not value:
                raise ConfigError(f"{where}=[]: empty; name at least one, or set it to null for all")
        elif isinstance(value, int | float) and not isinstance(value, bool):
            try:
                finite(str(name), value)
            except ArgumentError as error:
                raise ConfigError(f"{key}.{error}") from error


def check_runner(config: Any, key: str = "runner") -> None:
    """Refuse a ``runner`` node whose values no run could use (before any file is written).

    ``n_jobs`` must be an integer >= 1, ``threads`` null or an integer >= 1, ``progress`` and ``figures`` true or
    false.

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
    for name in ("progress", "figures"):
        if not isinstance(config.get(name, True), bool):
            raise ConfigError(f"{key}.{name}={config[name]}: must be true or false")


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
        The node's key in the config (``"resample"``): its values are checked first (:func:`check_parameters`)
        and a constructor's error is raised as a :class:`ConfigError` that names it (a refused argument as
        ``<key>.<argument>=<value>: ...``).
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
        named = isinstance(cause, ArgumentError)  # "delta=-1: must be > 0": the argument is the node's key
        raise ConfigError(f"{key}{'.' if named else ': '}{cause}") from cause
