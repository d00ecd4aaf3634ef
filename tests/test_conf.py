"""Every config in conf/ composes, and every _target_ in it builds through the one instantiate helper."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from lfd.cli import conf_dir
from lfd.pipeline import TargetNotAllowed, instantiate
from lfd.pipeline.instantiate import targets

CONF = conf_dir()
STAGE_GROUPS = ["dataset", "resample", "align", "metrics", "pipeline", "experiment"]
PLUGIN_OF_LAUNCHER = {"slurm": "hydra_plugins.hydra_submitit_launcher"}


def _options(group: str) -> list[str]:
    return sorted(path.stem for path in (CONF / group).glob("*.yaml"))


def _compose(overrides: list[str]):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose("config", overrides=overrides, return_hydra_config=True)


def _stage_nodes(config) -> list:
    nodes = []
    for key in ("dataset", "resample", "align"):
        node = config.get(key)
        if node is not None:
            if "repo_id" in node.keys() and OmegaConf.is_missing(node, "repo_id"):
                node = OmegaConf.merge(node, {"repo_id": "lfd/test"})
            nodes.append(node)
    return [*nodes, *(config.get("metrics") or {}).values()]


def _build_stages(config) -> list[object]:
    return [instantiate(node) for node in _stage_nodes(config)]


@pytest.mark.parametrize(
    "override", [f"{group}={option}" for group in STAGE_GROUPS for option in _options(group)]
)
def test_every_config_composes_and_builds(override):
    config = _compose([override])
    stages = _build_stages(config)
    assert stages, f"{override}: nothing was built"
    for stage in stages:
        assert type(stage).__module__.startswith("lfd."), f"{override}: built {type(stage)}"


@pytest.mark.parametrize("launcher", _options("hydra/launcher"))
def test_launcher_configs_compose(launcher):
    plugin = PLUGIN_OF_LAUNCHER.get(launcher)
    assert plugin is None or importlib.util.find_spec(plugin) is not None, f"pip install -e '.[dev]' installs {plugin}"
    config = _compose([f"hydra/launcher={launcher}"])
    assert config.hydra.launcher._target_.startswith("hydra_plugins.")


def test_experiment_sweeps_name_existing_choices():
    built = set()  # each distinct stage config (resolved) is built once: the same config builds the same stage
    for experiment in _options("experiment"):
        config = _compose([f"experiment={experiment}"])
        assert config.experiment_id == experiment
        params = config.hydra.sweeper.params or {}
        choices = {key: str(values).split(",") for key, values in params.items()}
        jobs = dict.fromkeys(  # a job of the sweep for each value, the other keys at their first value (once)
            tuple(f"{other}={value if other == key else options[0]}" for other, options in choices.items())
            for key, values in choices.items() for value in values)
        for job in jobs:
            for node in _stage_nodes(_compose([f"experiment={experiment}", *job])):
                text = OmegaConf.to_yaml(node, resolve=True)
                if text not in built:
                    built.add(text)
                    instantiate(node)


def test_instantiate_refuses_targets_outside_the_allow_list():
    with pytest.raises(TargetNotAllowed, match="os.system"):
        instantiate({"_target_": "os.system", "command": "true"})
    nested = {"_target_": "lfd.pipeline.Pipeline", "load": {"_target_": "collections.OrderedDict"}}
    assert targets(nested) == ["lfd.pipeline.Pipeline", "collections.OrderedDict"]
    with pytest.raises(TargetNotAllowed, match="collections.OrderedDict"):
        instantiate(nested)
    assert instantiate({"_target_": "collections.OrderedDict"}, prefixes=["collections."]) == {}


def test_cli_finds_conf_from_another_directory(tmp_path):
    env = {key: value for key, value in os.environ.items() if key not in ("LFD_CONF_DIR", "LFD_AUTOLAB_ROOT")}
    done = subprocess.run(
        [sys.executable, "-c", "from lfd.cli import main; main()", "--cfg", "job", "experiment=t3"],
        cwd=tmp_path, capture_output=True, text=True, env=env, timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert "experiment_id: t3" in done.stdout
    assert not any(tmp_path.iterdir()), "printing the config must not write anything"


def test_lfd_help_opens_with_what_lfd_does_not_with_hydra():
    done = subprocess.run([sys.executable, "-c", "from lfd.cli import main; main()", "--help"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("lfd: learning from demonstration"), done.stdout[:200]
    assert "powered by Hydra" not in done.stdout and "Exit codes: 0 all groups succeeded" in done.stdout
