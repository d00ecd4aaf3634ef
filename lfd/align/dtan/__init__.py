"""DTAN in pure PyTorch: CPAB warps (:mod:`.cpab`), the network (:mod:`.net`), its training (:mod:`.train`), the
authors' Bernstein preparation (:mod:`.bernstein`) and the :class:`DTAN` aligner (:mod:`.aligner`)."""

from lfd._lazy import lazy_exports

# PyTorch loads with the first name used
__getattr__, __dir__, __all__ = lazy_exports(__name__, {
    "lfd.align.dtan.aligner": ["DTAN"],
    "lfd.align.dtan.bernstein": ["bernstein_basis", "bernstein_resample"],
    "lfd.align.dtan.cpab": ["CPA1D", "resample", "velocity_basis"],
    "lfd.align.dtan.net": ["DTANNet", "LocalizationNet", "receptive_field"],
    "lfd.align.dtan.train": ["LOSSES", "DTANTraining", "resolve_device", "train_dtan"],
})
