"""Spatial sampling of :class:`lfd.Demo` and :class:`lfd.DemoSet`: position SS or pose SS, chosen by ``lam``.

Position SS is :mod:`lfd.sampling.spatial` (Algorithm 1), pose SS :mod:`lfd.sampling.pose` (the distance
``sqrt(|dp|^2 + (lam * theta)^2)``). Demos with orientations ``q`` (every :func:`lfd.datasets.load_rosbag` result by
default) are sampled by position unless ``lam`` is given, and carry their orientations along.
"""

from __future__ import annotations

from lfd.demos import Demo, DemoSet
from lfd.sampling.pose import pose_spatial_sampling_batch
from lfd.sampling.resample import slerp_at
from lfd.sampling.spatial import spatial_sampling_batch

__all__ = ["sample_demo", "sample_set"]


def sample_demo(
    demo: Demo, delta: float, tolerance: float | None = None, include_end: bool = False, lam: float | None = None
) -> Demo:
    """Spatial sampling of one :class:`Demo`; the result carries ``.s`` and the SS times as ``.t``.

    As :func:`sample_set` on a set of this demo alone: a demo with orientations ``q`` is sampled by position and
    keeps its orientations, slerped at the output times, unless ``lam`` (m/rad) is given, which samples it under the
    pose distance (:func:`lfd.pose_spatial_sampling`).
    """
    return sample_set(DemoSet((demo,), name=demo.label), delta, tolerance, include_end, lam)[0]


def sample_set(
    demos: DemoSet, delta: float, tolerance: float | None = None, include_end: bool = False, lam: float | None = None
) -> DemoSet:
    """Spatial sampling of every demonstration of a set, in one parallel call; errors name the demo.

    Parameters
    ----------
    demos : DemoSet
        Demos with positions ``x`` (n_samples, n_dims), and orientations ``q`` (n_samples, 4), ``(x, y, z, w)``, or
        none.
    delta : float
        Spatial step: in the unit of ``x`` for position SS, in the pose distance's (m) with ``lam``.
    tolerance : float, optional
        Match tolerance in ``delta``'s unit, ``0 <= tolerance < delta``; default ``delta * 1e-3``.
    include_end : bool
        Append each demo's last sample after its trailing partial step.
    lam : float, optional
        Length scale (m/rad) of pose SS, for demos with orientations only. Without it, demos with orientations are
        sampled by position (:func:`lfd.spatial_sampling_batch`, the same outputs as without ``q``) and carry their
        orientations along: each output's ``q`` is the recording's slerp at the output's time (scipy's ``Slerp``
        between the samples, :func:`lfd.sampling.resample.slerp_at`), signs continuous. With it, they are sampled
        under ``sqrt(|dp|^2 + (lam * theta)^2)`` (:func:`lfd.pose_spatial_sampling_batch`; 0 also samples by
        position, with the pose kernel).

    Returns
    -------
    DemoSet
        Each demo at its SS outputs: ``t`` (K,) their times on the recording, ``x`` (K, n_dims), ``s`` (K,) with
        ``s_k = k * delta``, ``q`` (K, 4) for demos with orientations. ``meta`` gains ``delta``, and ``lam`` for demos
        with orientations (0.0 when they were sampled by position: ``s`` is then the pose arc length with
        ``lam = 0``, as :func:`lfd.retime.retime_set` reads it).

    Raises
    ------
    DemoError
        A bad demonstration, named (:func:`lfd.spatial_sampling`).
    ValueError
        ``delta`` or ``tolerance`` out of range, or ``lam`` given for demos without orientations.
    """
    labels = [demo.label for demo in demos]
    meta = {**demos.meta, "delta": delta}
    if demos.has_orientation and lam is not None:
        outs = pose_spatial_sampling_batch(
            [demo.t for demo in demos], [demo.x for demo in demos], [demo.q for demo in demos], delta, lam,
            tolerance, include_end, labels=labels,
        )
        meta["lam"] = outs[0].lam
        sampled = [demo.with_data(t=out.t, x=out.x, s=out.s, q=out.q) for demo, out in zip(demos, outs, strict=True)]
        return demos.replace_demos(sampled, meta=meta)
    if lam is not None:
        raise ValueError(f"set '{demos.name}': lam = {lam!r} is given but the demos carry no orientation q")
    outs = spatial_sampling_batch(
        [demo.t for demo in demos], [demo.x for demo in demos], delta, tolerance, include_end, labels=labels
    )
    if demos.has_orientation:
        meta["lam"] = 0.0
        sampled = [
            demo.with_data(t=out.t, x=out.x, s=out.s, q=slerp_at(out.t, demo.t, demo.q))
            for demo, out in zip(demos, outs, strict=True)
        ]
    else:
        sampled = [demo.with_data(t=out.t, x=out.x, s=out.s) for demo, out in zip(demos, outs, strict=True)]
    return demos.replace_demos(sampled, meta=meta)
