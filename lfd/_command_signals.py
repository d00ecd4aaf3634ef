"""Signal handlers for the ``lfd`` command while it loads.

``lfd/__init__.py`` installs them first thing when the process is the ``lfd`` command, before numba and the data
model load (0.4 s on a quiet host, seconds on a loaded one). A SIGINT or SIGTERM in that time then gives the
command's line and code (130 / 143) instead of a traceback from an import (SIGINT) or a silent exit (SIGTERM).
:func:`lfd.cli.run` replaces them with its own as soon as it starts. A library import (a notebook, a script)
never installs them.
"""

from __future__ import annotations

import os
import signal
import sys


def _on_signal(number: int, frame) -> None:
    print("lfd: interrupted before the run started", file=sys.stderr, flush=True)
    os._exit(128 + number)


signal.signal(signal.SIGINT, _on_signal)
signal.signal(signal.SIGTERM, _on_signal)
