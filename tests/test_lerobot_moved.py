"""The LeRobot format moved from ``lfd.datasets`` and ``lfd.online.environment`` to ``lfd.lerobot`` (issue 24): the
old paths still import, give the very objects of the new ones, and warn (``DeprecationWarning``) for one release.
Oracle: the new paths themselves (``lfd.lerobot``)."""

from __future__ import annotations

import importlib
import subprocess
import sys

import pytest

import lfd.lerobot
import lfd.lerobot.command

#: Old module -> its public names that moved, each with where it lives now.
MODULES = {
    "lfd.datasets.lerobot_export": {
        "export_lerobot": lfd.lerobot.export_lerobot, "barycenter_demo": lfd.lerobot.barycenter_demo,
        "ACTIONS": lfd.lerobot.ACTIONS, "ENVIRONMENT_STATES": lfd.lerobot.ENVIRONMENT_STATES,
        "export_main": lfd.lerobot.command.export_main, "LOADERS": lfd.lerobot.command.LOADERS,
        "SOURCES": lfd.lerobot.command.SOURCES, "DEFAULT_BARYCENTER": lfd.lerobot.command.DEFAULT_BARYCENTER,
    },
    "lfd.datasets.lerobot_import": {
        "load_lerobot": lfd.lerobot.load_lerobot, "split_pose": lfd.lerobot.split_pose,
        "QUATERNION_NAMES": lfd.lerobot.QUATERNION_NAMES,
    },
}
#: Old attribute of a module that stays -> the object it now names.
ATTRIBUTES = {
    ("lfd.datasets", "export_lerobot"): lfd.lerobot.export_lerobot,
    ("lfd.datasets", "barycenter_demo"): lfd.lerobot.barycenter_demo,
    ("lfd.datasets", "load_lerobot"): lfd.lerobot.load_lerobot,
    ("lfd.online.environment", "RuntimeEnvironmentState"): lfd.lerobot.RuntimeEnvironmentState,
    ("lfd.online.environment", "environment_state"): lfd.lerobot.environment_state,
    ("lfd.online.environment", "ENVIRONMENT_KINDS"): lfd.lerobot.ENVIRONMENT_STATES,
}


@pytest.mark.parametrize("module", sorted(MODULES))
def test_an_old_module_imports_the_new_objects_and_warns(module, monkeypatch):
    monkeypatch.delitem(sys.modules, module, raising=False)  # imported afresh, so that its warning is raised here
    with pytest.warns(DeprecationWarning, match=rf"{module} moved to lfd\.lerobot"):
        old = importlib.import_module(module)
    assert sorted(old.__all__) == sorted(MODULES[module])
    for name, new in MODULES[module].items():
        assert getattr(old, name) is new, name


@pytest.mark.parametrize("module, name", sorted(ATTRIBUTES))
def test_an_old_name_gives_the_new_object_and_warns(module, name):
    with pytest.warns(DeprecationWarning, match=rf"{module}\.{name} moved to lfd\.lerobot\."):
        value = getattr(importlib.import_module(module), name)
    assert value is ATTRIBUTES[module, name]


def test_the_new_paths_import_without_a_warning_and_without_lerobot():
    """What lfd itself uses warns of nothing (a fresh interpreter where every DeprecationWarning is an error), and
    every module of lfd.lerobot imports without loading lerobot (issue 19: it loads when a dataset is written or
    read)."""
    code = ("import sys\n"
            "import lfd.lerobot, lfd.lerobot.command, lfd.lerobot.frames, lfd.lerobot.stats, lfd.lerobot.safe_write\n"
            "import lfd.datasets, lfd.online.environment, lfd.pipeline.load, lfd.pipeline.policy\n"
            "from lfd.lerobot import export_lerobot, load_lerobot, barycenter_demo, RuntimeEnvironmentState\n"
            "from lfd.datasets import load_lasa, make_comanipulation\n"
            "from lfd.online.environment import PhasePolicy\n"
            "print('lerobot' in sys.modules)\n")
    done = subprocess.run([sys.executable, "-W", "error::DeprecationWarning", "-c", code], capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.split() == ["False"]


def test_the_moved_names_are_not_listed_among_the_loaders():
    import lfd.datasets

    moved = {"export_lerobot", "barycenter_demo", "load_lerobot"}
    assert not moved & (set(lfd.datasets.__all__) | set(dir(lfd.datasets)))
    assert "load_lasa" in lfd.datasets.__all__
