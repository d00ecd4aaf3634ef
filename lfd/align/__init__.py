"""Alignment and barycenter methods, one module each, all under the :class:`~lfd.align.base.Aligner` contract."""

from lfd.align.base import Aligner, Alignment

__all__ = ["Aligner", "Alignment"]
