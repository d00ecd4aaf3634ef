"""Alignment and barycenter methods, one module each, all under the :class:`~lfd.align.base.Aligner` contract.

=============  ==========================  =========================================================
class          ``name``                    method
=============  ==========================  =========================================================
``Euclidean``  ``"euclidean"``             pointwise mean on a common grid (tslearn)
``DBA``        ``"dba"``                   DTW barycenter averaging (tslearn)
``SoftDTW``    ``"softdtw"``               soft-DTW barycenter (tslearn)
``DTWGI``      ``"dtwgi"``                 DTW under a global rigid map, DBA-style barycenter
``GMR``        ``"gmr"``                   GMM on [phase, x] + regression (time, arc length or DTW)
``DTAN``       ``"dtan"``                  diffeomorphic temporal alignment net (PyTorch, :mod:`.dtan`)
=============  ==========================  =========================================================
"""

from lfd.align.base import Aligner, Alignment
from lfd.align.dba import DBA
from lfd.align.dtan import DTAN
from lfd.align.dtwgi import DTWGI, RigidMatch, dtw_gi
from lfd.align.euclidean import Euclidean
from lfd.align.gmr import GMR
from lfd.align.softdtw import SoftDTW

__all__ = ["DBA", "DTAN", "DTWGI", "GMR", "Aligner", "Alignment", "Euclidean", "RigidMatch", "SoftDTW", "dtw_gi"]
