"""DTAN in pure PyTorch: CPAB warps (:mod:`.cpab`), the network (:mod:`.net`), its training (:mod:`.train`), the
authors' Bernstein preparation (:mod:`.bernstein`) and the :class:`DTAN` aligner (:mod:`.aligner`)."""

from lfd.align.dtan.aligner import DTAN
from lfd.align.dtan.bernstein import bernstein_basis, bernstein_resample
from lfd.align.dtan.cpab import CPA1D, resample, velocity_basis
from lfd.align.dtan.net import DTANNet, LocalizationNet, receptive_field
from lfd.align.dtan.train import LOSSES, DTANTraining, resolve_device, train_dtan

__all__ = [
    "CPA1D",
    "DTAN",
    "LOSSES",
    "DTANNet",
    "DTANTraining",
    "LocalizationNet",
    "bernstein_basis",
    "bernstein_resample",
    "receptive_field",
    "resample",
    "resolve_device",
    "train_dtan",
    "velocity_basis",
]
