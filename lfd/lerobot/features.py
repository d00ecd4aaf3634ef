"""The features an lfd export writes, and lerobot's feature dictionary for them.

Keys, what the action and the environment state may hold, the names of a pose state's orientation, and
:func:`feature_dictionary`: the ``features`` argument of lerobot's ``LeRobotDataset.create``, from the data, the sets'
metadata (names, unit, modes, as :func:`lfd.lerobot.load_lerobot` reads them) and the caller's ``names``. The layout
of each feature is described in :mod:`lfd.lerobot.export`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from lfd.demos import Demo, DemoError, DemoSet

__all__ = ["ACTION", "ACTIONS", "ARC_LENGTH", "ENVIRONMENT", "ENVIRONMENT_STATES", "QUATERNION_NAMES", "STATE",
           "feature_dictionary", "shared"]

#: What the ``action`` feature holds.
ACTIONS = ("position", "velocity")
#: What ``observation.environment_state`` holds: the phase by arc length or by time, and the distance to the goal.
ENVIRONMENT_STATES = ("arc_length", "time")
#: Names of the orientation part of a pose state, after the positions' names: a unit quaternion, scalar last.
QUATERNION_NAMES = ("qx", "qy", "qz", "qw")
STATE, ACTION, ARC_LENGTH, ENVIRONMENT = (
    "observation.state", "action", "observation.arc_length", "observation.environment_state")


def shared(sets: Sequence[DemoSet], key: str):
    """``meta[key]`` when every set that has it agrees (None if none has it); a disagreement is None too."""
    values = [demos.meta.get(key) for demos in sets if demos.meta.get(key) is not None]
    return values[0] if values and all(value == values[0] for value in values) else None


def _unit(sets: Sequence[DemoSet]) -> str | None:
    """The positions' unit, from the sets' ``meta["unit"]``; sets in different units are refused."""
    units = {demos.name: demos.meta.get("unit") for demos in sets if demos.meta.get("unit") is not None}
    if len(set(units.values())) > 1:
        raise DemoError(f"export_lerobot: the sets have different units {units}; one dataset needs one unit")
    return next(iter(units.values()), None)


def _check_names(key: str, names, size: int) -> list[str]:
    if isinstance(names, str) or not isinstance(names, Sequence) or not all(isinstance(n, str) for n in names):
        raise TypeError(f"export_lerobot: names of {key!r} must be a list of strings, got {names!r}")
    if len(names) != size:
        raise ValueError(f"export_lerobot: names of {key!r}: {len(names)} given, but the feature has {size} "
                         "dimension(s)")
    return list(names)


def feature_dictionary(sets: Sequence[DemoSet], episodes: Sequence[tuple[str, str, Demo]], action: str,
                       environment_state: str | None, names: Mapping[str, Sequence[str]]) -> dict:
    """lerobot's feature dictionary, from the data, the sets' metadata (names, unit) and the caller's ``names``.

    Parameters
    ----------
    sets : sequence of DemoSet
        The sets written (one dimension d, all with orientations or none).
    episodes : sequence of (str, str, Demo)
        ``(where, task, demo)`` of every episode (:func:`lfd.lerobot.episodes.episodes_of`).
    action : {"position", "velocity"}
    environment_state : {"arc_length", "time"} or None
    names : mapping of str to list of str
        Per feature key, the names of its dimensions.

    Returns
    -------
    dict
        Feature key -> ``{"dtype", "shape", "names"}``, with ``info`` holding the unit and the mode.
    """
    pose = _pose(sets)
    n_dims = sets[0].n_dims + 4 * pose
    with_arc_length = all(demo.s is not None for _, _, demo in episodes)
    if environment_state == "arc_length" and not with_arc_length:
        where = next(where for where, _, demo in episodes if demo.s is None)
        raise DemoError(
            f"export_lerobot: environment_state='arc_length' needs every episode's arc length, and {where} has none "
            "(time-parametrized data): spatially sample it first (lfd.sample_set), or use environment_state='time'"
        )
    carried = {key: value for key, value in (shared(sets, "names") or {}).items()  # as a dataset read gave them
               if isinstance(value, list) and len(value) == n_dims and all(isinstance(n, str) for n in value)}
    state_names = names.get(STATE) or carried.get(STATE)
    if state_names is None:
        size = sets[0].n_dims
        state_names = (["x", "y", "z"][:size] if size <= 3 else [f"x{i}" for i in range(size)]) + list(
            QUATERNION_NAMES) * pose
    state_names = _check_names(STATE, state_names, n_dims)
    # the action's names as read only where they still mean what is written: the same mode, stored by lfd (a foreign
    # action, e.g. a commanded target, is replaced by lfd's and renamed, so that it never merges with the original)
    same_action = (shared(sets, "modes") or {}).get(ACTION) == action
    action_names = names.get(ACTION) or (carried.get(ACTION) if STATE not in names and same_action else None)
    features = {
        STATE: {"dtype": "float32", "shape": (n_dims,), "names": state_names},
        ACTION: {"dtype": "float32", "shape": (n_dims,),
                 "names": action_names or [f"{action}.{name}" for name in state_names]},
    }
    if with_arc_length:
        features[ARC_LENGTH] = {"dtype": "float32", "shape": (1,), "names": ["s"]}
    if environment_state is not None:
        phase = "arc_length_phase" if environment_state == "arc_length" else "time_phase"
        features[ENVIRONMENT] = {"dtype": "float32", "shape": (2,), "names": [phase, "distance_to_goal"]}
    unknown = sorted(set(names) - set(features))
    if unknown:
        raise ValueError(f"export_lerobot: names given for {unknown}, which are not among the features written "
                         f"{sorted(features)}")
    for key, given in names.items():
        features[key]["names"] = _check_names(key, given, features[key]["shape"][0])
    unit = _unit(sets)
    if unit is not None:
        units = {STATE: unit, ACTION: unit if action == "position" else f"{unit}/s", ARC_LENGTH: unit}
        for key, value in units.items():
            if key in features:
                features[key]["info"] = {"unit": value}
    # what the action and the environment state hold, for a re-export (load_lerobot reads it back as meta["modes"])
    features[ACTION].setdefault("info", {})["mode"] = action
    if environment_state is not None:
        features[ENVIRONMENT]["info"] = {"mode": environment_state}
    return features


def _pose(sets: Sequence[DemoSet]) -> bool:
    """Whether the sets hold pose demos (all of them, or none: one dataset needs one state shape)."""
    kinds = {demos.name: demos.has_orientation for demos in sets}
    if len(set(kinds.values())) > 1:
        raise DemoError(f"export_lerobot: some sets carry orientations and some do not {kinds}; one dataset needs one "
                        "state shape")
    return next(iter(kinds.values()))
