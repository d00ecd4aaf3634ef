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

from lfd._lazy import lazy_exports

# each aligner loads with its module (tslearn, scikit-learn, PyTorch) on first use
__getattr__, __dir__, __all__ = lazy_exports(__name__, {
    "lfd.align.base": ["Aligner", "Alignment"],
    "lfd.align.dba": ["DBA"],
    "lfd.align.dtan": ["DTAN"],
    "lfd.align.dtwgi": ["DTWGI", "RigidMatch", "dtw_gi"],
    "lfd.align.euclidean": ["Euclidean"],
    "lfd.align.gmr": ["GMR"],
    "lfd.align.softdtw": ["SoftDTW"],
})
