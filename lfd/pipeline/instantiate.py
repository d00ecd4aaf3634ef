"""The one place where configuration turns into objects.

Every ``_target_`` in ``conf/`` is built here, through :func:`hydra.utils.instantiate`, after a check that the target
lives under an allowed prefix (Hydra 1.4 will ask for such an allow-list). ``lfd.`` is always allowed; a user's own
stage is allowed by adding its package to ``allowed_targets`` in the config (or the ``prefixes`` argument).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

__all__ = ["ALLOWED_PREFIXES", "TargetNotAllowed", "instantiate", "targets"]

#: Prefixes that may always be built: the library itself and the standard library's plain containers.
ALLOWED_PREFIXES: tuple[str, ...] = ("lfd.",)


class TargetNotAllowed(ValueError):
    """A ``_target_`` outside the allow-list."""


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


def instantiate(config: Any, prefixes: Iterable[str] = (), **kwargs: Any) -> Any:
    """Build the object a config node describes, after checking its targets against the allow-list.

    Parameters
    ----------
    config : DictConfig or dict
        A node with ``_target_`` (nested nodes are built too, as Hydra does).
    prefixes : iterable of str
        Extra allowed prefixes, e.g. ``["my_lab.stages."]``; ``lfd.`` is always allowed.
    **kwargs
        Passed to :func:`hydra.utils.instantiate` (overrides of the node's parameters).

    Raises
    ------
    TargetNotAllowed
        When a ``_target_`` is not under an allowed prefix; the message names the target and the allow-list.
    """
    from hydra.utils import instantiate as hydra_instantiate

    allowed = ALLOWED_PREFIXES + tuple(prefixes)
    for target in targets(config):
        if not target.startswith(allowed):
            raise TargetNotAllowed(
                f"_target_ '{target}' is not allowed; allowed prefixes: {list(allowed)} "
                f"(add yours to 'allowed_targets' in the config)"
            )
    return hydra_instantiate(config, **kwargs)
