"""DTAN: training aligns demos made by warping one signal, reproducibility, the aligner, and bad input."""

import numpy as np
import pytest
import torch

from lfd import DemoError, DemoSet, sample_set
from lfd.align.dtan import DTAN, DTANNet, bernstein_basis, bernstein_resample, receptive_field, train_dtan
from lfd.align.dtan.cpab import resample
from lfd.datasets import load_lasa
from lfd.metrics.geometry import dtw_score

N_POINTS = 150
GRID = np.linspace(0.0, 1.0, N_POINTS)


def source(u):
    """A two-channel signal with features to align: a wave with a sharp bump, and a broad bump."""
    return np.stack([np.sin(2 * np.pi * u) + np.exp(-(((u - 0.3) / 0.05) ** 2)), np.exp(-(((u - 0.7) / 0.08) ** 2))], 1)


def warped_demos(n_demos=7, seed=0):
    """The source read through known random diffeomorphisms of [0, 1] (two sine modes, zero-mean amplitudes)."""
    rng = np.random.default_rng(seed)
    first = rng.uniform(-0.6, 0.6, n_demos)
    second = rng.uniform(-0.3, 0.3, n_demos)
    first, second = first - first.mean(), second - second.mean()
    warps = [GRID + a * np.sin(np.pi * GRID) / np.pi + b * np.sin(2 * np.pi * GRID) / (2 * np.pi) for a, b in
             zip(first, second, strict=True)]
    assert all((np.diff(w) > 0).all() and w[0] == 0 and abs(w[-1] - 1) < 1e-12 for w in warps)
    return np.stack([source(w) for w in warps])


def within_class_variance(series):
    return float(series.var(axis=0).mean())


@pytest.fixture(scope="module")
def warped_fit():
    demos = warped_demos()
    return demos, DTAN().fit(DemoSet.from_arrays(demos, name="warped"))


def test_training_cuts_within_class_variance_by_90_percent(warped_fit):
    demos, alignment = warped_fit
    assert within_class_variance(alignment.aligned) <= 0.1 * within_class_variance(demos)
    losses = alignment.learned["loss_history"]
    assert losses.shape == (500,) and losses[-1] < losses[0]


def test_barycenter_is_closer_to_the_source_than_the_plain_mean(warped_fit):
    demos, alignment = warped_fit
    truth = source(GRID)
    plain = demos.mean(axis=0)
    assert np.linalg.norm(alignment.barycenter - truth, axis=1).sum() < np.linalg.norm(plain - truth, axis=1).sum()
    assert dtw_score(alignment.barycenter, truth) < dtw_score(plain, truth)


def test_alignment_shapes_and_warps_keep_end_points(warped_fit):
    _, alignment = warped_fit
    assert alignment.method == "dtan"
    assert alignment.barycenter.shape == (N_POINTS, 2) and alignment.aligned.shape == (7, N_POINTS, 2)
    np.testing.assert_allclose(alignment.barycenter, alignment.aligned.mean(axis=0))
    warps = alignment.learned["warps"]
    assert warps.shape == (7, N_POINTS) and (np.diff(warps, axis=1) > 0).all()
    np.testing.assert_allclose(warps[:, [0, -1]], np.tile([0.0, 1.0], (7, 1)), atol=1e-6)
    assert alignment.learned["thetas"].shape == (7, 1, 15)


def test_same_seed_gives_the_same_barycenter_on_cpu():
    demos = DemoSet.from_arrays(warped_demos(seed=1), name="warped")
    first = DTAN(epochs=40, seed=3).fit(demos)
    second = DTAN(epochs=40, seed=3).fit(demos)
    assert np.array_equal(first.barycenter, second.barycenter)
    assert np.array_equal(first.learned["warps"], second.learned["warps"])
    other = DTAN(epochs=40, seed=4).fit(demos)
    assert not np.array_equal(first.learned["warps"], other.learned["warps"])


def test_script_loss_keeps_warps_closer_to_identity_than_the_variance_loss():
    demos = warped_demos(seed=2)
    script = train_dtan(demos, epochs=150, loss="mse_input")
    variance = train_dtan(demos, epochs=150, loss="variance")
    assert np.abs(script.positions - GRID).max() < np.abs(variance.positions - GRID).max()
    assert within_class_variance(variance.aligned) < within_class_variance(script.aligned)


def test_recurrent_warps_compose_exactly():
    torch.manual_seed(0)
    net = DTANNet(2, N_POINTS, n_cells=6, n_recurrences=2).double()
    with torch.no_grad():
        net.localization.head[2].weight.mul_(300.0)  # move away from the identity
        signals = torch.as_tensor(warped_demos(3).transpose(0, 2, 1).copy())
        aligned, positions, thetas = net(signals)
        grid = net.cpa.grid(N_POINTS)
        first = resample(signals, net.cpa.integrate(thetas[:, 0], grid))
        assert torch.allclose(thetas[:, 1], net.localization(first))
        composed = net.cpa.integrate(thetas[:, 0], net.cpa.integrate(thetas[:, 1], grid))
    assert (positions - grid).abs().max() > 1e-3
    torch.testing.assert_close(positions, composed)
    torch.testing.assert_close(aligned, resample(signals, composed))


def test_bernstein_fit_reproduces_a_polynomial_curve():
    u = np.sort(np.random.default_rng(0).uniform(0, 1, 90))
    u[[0, -1]] = 0.0, 1.0
    curve = np.stack([u**3 - 2 * u, 0.5 * u**14 + u], axis=1)
    out = bernstein_resample(u, curve, n_points=150)
    v = np.linspace(0, 1, 150)
    np.testing.assert_allclose(out, np.stack([v**3 - 2 * v, 0.5 * v**14 + v], axis=1), atol=1e-8)
    np.testing.assert_allclose(bernstein_basis(v).sum(axis=1), 1.0)  # partition of unity


def test_spatially_sampled_lasa_with_the_authors_preparation():
    demos = sample_set(load_lasa("Angle")[0], delta=0.02)
    alignment = DTAN(epochs=60, bernstein_prep=True).fit(demos)
    assert alignment.learned["prepared"].shape == (7, 150, 2)
    assert alignment.aligned.shape == (7, 150, 2) and np.isfinite(alignment.barycenter).all()
    # the barycenter starts and ends where the prepared demos do on average (zero boundary keeps end points)
    np.testing.assert_allclose(alignment.barycenter[[0, -1]], alignment.learned["prepared"][:, [0, -1]].mean(0),
                               atol=1e-5)


def test_a_30_sample_demo_is_accepted_when_the_net_sees_150_points():
    """The receptive field (53) bounds the grid the net sees (n_points), not the demos: short demos are resampled."""
    rng = np.random.default_rng(0)
    u = np.linspace(0.0, 1.0, 30)
    xs = [source(u), source(u**1.2) + 0.01 * rng.normal(size=(30, 2)), source(np.linspace(0, 1, 90))]
    assert 30 < receptive_field() <= 150
    alignment = DTAN(n_points=150, epochs=3).fit(DemoSet.from_arrays(xs, name="short"))
    assert alignment.learned["prepared"].shape == (3, 150, 2) and alignment.aligned.shape == (3, 150, 2)
    assert np.isfinite(alignment.barycenter).all()
    bernstein = DTAN(n_points=150, epochs=3, bernstein_prep=True).fit(DemoSet.from_arrays(xs, name="short"))
    assert bernstein.aligned.shape == (3, 150, 2) and np.isfinite(bernstein.barycenter).all()


def test_a_grid_shorter_than_the_receptive_field_is_refused():
    with pytest.raises(ValueError, match=r"^n_points=40: must be >= 53, the localization net's receptive field"):
        DTAN(n_points=40)
    with pytest.raises(ValueError, match="receptive field"):
        train_dtan(warped_demos(3)[:, :40])


def test_without_the_prior_the_loss_is_the_data_term_alone():
    """Oracle: the MSE of the warped standardized signals to the input, recomputed here from the trained net."""
    demos = warped_demos(3)
    with_prior = train_dtan(demos, epochs=1, loss="mse_input", smoothness_prior=True)
    without = train_dtan(demos, epochs=1, loss="mse_input", smoothness_prior=False)
    standard = (demos - demos.mean(axis=(0, 1))) / demos.std(axis=(0, 1))
    # epoch 0's loss is taken before any update: the net as seeded (seed 0), its warps the initial ones
    torch.manual_seed(0)
    net = DTANNet(2, N_POINTS, 16)
    with torch.no_grad():
        inputs = torch.as_tensor(standard.transpose(0, 2, 1), dtype=torch.float32)
        aligned, _, _ = net(inputs)
        data = float(torch.mean((aligned - inputs) ** 2))
    assert without.loss_history[0] == pytest.approx(data, rel=1e-5)
    assert with_prior.loss_history[0] > without.loss_history[0]


def test_bad_settings_and_inputs_are_refused_before_training():
    demos = DemoSet.from_arrays(warped_demos(3), name="warped")
    # refused when built (lfd._arguments), in the words the command line prefixes with its key
    with pytest.raises(ValueError, match=r"^n_cells=1: must be an integer >= 2$"):
        DTAN(n_cells=1)
    with pytest.raises(ValueError, match=r"^loss=l1: must be one of \('variance', 'mse_input'\)$"):
        DTAN(loss="l1")
    with pytest.raises(ValueError, match=r"^parameter=space: must be one of"):
        DTAN(parameter="space")
    with pytest.raises(ValueError, match=r"^lr=0: must be > 0$"):
        DTAN(lr=0)
    with pytest.raises(DemoError, match="at least 2"):
        DTAN().fit(demos[:1])
    signals = warped_demos(3)
    signals[2, 40, 1] = np.nan
    with pytest.raises(ValueError, match="signal 2 has NaN"):
        train_dtan(signals)


@pytest.mark.skipif(torch.cuda.is_available(), reason="checks the message given where CUDA is missing")
def test_cuda_without_cuda_is_refused():
    with pytest.raises(ValueError, match="CUDA is not available"):
        DTAN(device="cuda").fit(DemoSet.from_arrays(warped_demos(3), name="warped"))
    alignment = DTAN(device="auto", epochs=2).fit(DemoSet.from_arrays(warped_demos(3), name="warped"))
    assert np.isfinite(alignment.barycenter).all()


def test_the_training_optimizer_is_torchs_fused_adam_bit_for_bit():
    """Oracle: ``torch.optim.Adam(lr, fused=True)`` stepping a copy of the same net on the same losses."""
    from lfd.align.dtan.train import _FusedAdam

    torch.manual_seed(3)
    ours = DTANNet(2, 64, 8, True, 1)
    theirs = DTANNet(2, 64, 8, True, 1)
    theirs.load_state_dict(ours.state_dict())
    inputs = torch.randn(4, 2, 64, generator=torch.Generator().manual_seed(4))
    optimizers = [_FusedAdam(list(ours.parameters()), lr=1e-3), torch.optim.Adam(theirs.parameters(), lr=1e-3, fused=True)]
    for _ in range(5):
        for net, optimizer in zip((ours, theirs), optimizers, strict=True):
            optimizer.zero_grad()
            aligned, _, thetas = net(inputs)
            (aligned.var(dim=0).mean() + (thetas**2).mean()).backward()
            optimizer.step()
    for mine, reference in zip(ours.parameters(), theirs.parameters(), strict=True):
        assert torch.equal(mine, reference)


def test_training_restores_the_callers_determinism_setting():
    """The switch set for training is the caller's again afterwards, warn-only mode included (torch's own getters)."""
    signals = warped_demos(3)
    before = (torch.are_deterministic_algorithms_enabled(), torch.is_deterministic_algorithms_warn_only_enabled())
    torch.use_deterministic_algorithms(True, warn_only=True)
    try:
        train_dtan(signals, epochs=1, device="cpu")
        assert torch.are_deterministic_algorithms_enabled() and torch.is_deterministic_algorithms_warn_only_enabled()
    finally:
        torch.use_deterministic_algorithms(before[0], warn_only=before[1])
