# DTAN (Shapira Weber et al. 2019): CPA warps predicted by a small conv net
_target_: lfd.align.DTAN
