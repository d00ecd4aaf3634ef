"""Public names of a package that load with their module, on first use (PEP 562 module ``__getattr__``).

``import lfd`` then costs only the data model and spatial sampling; scikit-learn, PyTorch, tslearn, scipy's
interpolation, rosbags, lerobot and multiSyncPy load when a name that needs them is first used. Every name imports as
before: ``from lfd.align import GMR``, ``lfd.metrics.rho``, ``from lfd.datasets import load_lasa``.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable


def lazy_exports(package: str, modules: dict[str, list[str]], submodules: tuple[str, ...] = ()
                 ) -> tuple[Callable, Callable, list[str]]:
    """``__getattr__``, ``__dir__`` and ``__all__`` of ``package``, whose public names live in ``modules``.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    modules : dict of str to list of str
        Module path -> the names it defines that the package exports.
    submodules : tuple of str
        Submodules the package exports as themselves (``"metrics"`` under ``"lfd"``: ``lfd.metrics``).

    Returns
    -------
    tuple
        ``(__getattr__, __dir__, __all__)`` for the package's namespace. A name is looked up once: the first use
        stores it in the package, so later uses are plain attribute reads.

    Notes
    -----
    A name that is also its module's name (``synchrony`` of ``lfd.metrics.synchrony``) loads now: importing the
    submodule later would bind the module over the name.
    """
    where = {name: module for module, names in modules.items() for name in names}
    where.update({name: f"{package}.{name}" for name in submodules})

    def __getattr__(name: str):
        module = where.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        loaded = importlib.import_module(module)
        value = loaded if name in submodules else getattr(loaded, name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(where))

    for name, module in where.items():
        if name not in submodules and module == f"{package}.{name}":
            __getattr__(name)
    return __getattr__, __dir__, sorted(where)
