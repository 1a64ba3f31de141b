"""Metric implementations against values known in closed form, and SSIM against a reference
implementation's value stored below."""

import math

import numpy as np
import pytest

from gabortrace_experiments import flip_metric, metrics, ssim


def smooth_image(width=40, height=30, channels=3):
    y, x = np.mgrid[0:height, 0:width].astype(np.float64)
    base = 0.5 + 0.3 * np.sin(x / 7.0) * np.cos(y / 5.0)
    return np.stack([base * (1.0 - 0.1 * c) for c in range(channels)], axis=2)


def test_identical_images_give_zero_error_capped_psnr_unit_ssim_zero_flip():
    gt = smooth_image()
    test = gt.copy()
    assert metrics.rmse(test, gt) == 0.0
    assert metrics.rel_mse(test, gt) == 0.0
    assert metrics.psnr(test, gt, peak=gt.max()) == metrics.PSNR_CAP_DB == 100.0
    y = metrics.luminance(gt)
    assert ssim.ssim(metrics.luminance(test), y, data_range=float(np.ptp(y))) == \
        pytest.approx(1.0, abs=1e-12)
    hdr, _ = flip_metric.flip_map(gt, test, "HDR")
    ldr, _ = flip_metric.flip_map(gt, test, "LDR")
    assert hdr.shape == gt.shape[:2] and ldr.shape == gt.shape[:2]
    assert float(hdr.max()) == 0.0 and float(ldr.max()) == 0.0


def test_constant_offset_gives_exact_rmse_rel_mse_and_psnr():
    gt = smooth_image()
    test = gt + 0.1
    peak = float(gt.max())
    assert metrics.rmse(test, gt) == pytest.approx(0.1, rel=1e-12)
    assert metrics.rel_mse(test, gt) == pytest.approx(
        float(np.mean(0.01 / (gt * gt + 0.01))), rel=1e-12)
    assert metrics.psnr(test, gt, peak) == pytest.approx(20.0 * math.log10(peak / 0.1), rel=1e-12)


def test_checkerboard_perturbation_gives_exact_rmse_and_psnr():
    gt = np.full((16, 16, 3), 0.5)
    sign = np.where((np.add.outer(np.arange(16), np.arange(16)) % 2) == 0, 1.0, -1.0)
    test = gt + 0.05 * sign[:, :, np.newaxis]
    assert metrics.rmse(test, gt) == pytest.approx(0.05, rel=1e-12)
    # peak 0.5, MSE 0.0025: 10 log10(0.25 / 0.0025) = 20 dB
    assert metrics.psnr(test, gt, 0.5) == pytest.approx(20.0, rel=1e-12)
    assert metrics.psnr(test, gt, 1.0) == pytest.approx(26.020599913279625, rel=1e-12)


def test_psnr_cap_applies_to_tiny_errors_and_not_to_ordinary_ones():
    gt = smooth_image()
    assert metrics.psnr(gt + 1e-9, gt, 1.0) == 100.0
    assert metrics.psnr(gt + 1e-3, gt, 1.0) == pytest.approx(60.0, rel=1e-9)


def test_linear_peak_is_max_over_valid_pixels_and_range_when_not_positive():
    gt = smooth_image()
    valid = np.ones(gt.shape[:2], dtype=bool)
    gt[0, 0, :] = 7.0
    valid[0, 0] = False
    assert metrics.linear_peak(gt, valid) == pytest.approx(float(gt[valid].max()))
    assert metrics.linear_peak(gt, None) == 7.0
    negative = gt - 10.0
    assert metrics.linear_peak(negative, None) == pytest.approx(float(np.ptp(negative)))


# Reference values computed once (not at test time) with scikit-image 0.26.0 (numpy 2.4.6,
# scipy 1.17.1): skimage.metrics.structural_similarity(x, y, gaussian_weights=True,
# sigma=1.5, use_sample_covariance=False, data_range=D) on the pair of ssim_pair(), which is
# Wang et al.'s formulation with an 11x11 window (truncate 3.5 * sigma 1.5 -> radius 5).
SKIMAGE_SSIM = {1.0: 0.8146638787315449, 0.5: 0.7993130012446551}


def ssim_pair():
    i, j = np.mgrid[0:24, 0:32].astype(np.float64)
    x = 0.5 + 0.3 * np.sin(0.37 * i + 0.21 * j) * np.cos(0.13 * j - 0.05 * i)
    h = ((i.astype(np.int64) * 7919 + j.astype(np.int64) * 104729) % 97) / 97.0
    return x, 0.8 * x + 0.15 * h + 0.02


@pytest.mark.parametrize("data_range", sorted(SKIMAGE_SSIM))
def test_ssim_matches_scikit_image_reference(data_range):
    x, y = ssim_pair()
    assert ssim.ssim(x, y, data_range) == pytest.approx(SKIMAGE_SSIM[data_range], abs=1e-4)
    # An all-ones weight mask is the unweighted case.
    assert ssim.ssim(x, y, data_range, weights=np.ones_like(x)) == \
        pytest.approx(SKIMAGE_SSIM[data_range], abs=1e-4)


def test_ssim_of_constant_images_has_the_closed_form_of_its_luminance_term():
    a, c = 0.4, 0.1
    x = np.full((20, 20), a + c)
    y = np.full((20, 20), a)
    c1 = (0.01 * 1.0) ** 2
    expected = (2 * a * (a + c) + c1) / (a * a + (a + c) ** 2 + c1)
    assert ssim.ssim(x, y, 1.0) == pytest.approx(expected, rel=1e-12)


def test_ssim_window_is_gaussian_11_taps_sigma_1_5():
    taps = ssim.gaussian_taps()
    assert len(taps) == 11 and taps.sum() == pytest.approx(1.0)
    assert taps[5] / taps[6] == pytest.approx(math.exp(1.0 / (2 * 1.5 ** 2)))


def test_ssim_is_none_for_images_smaller_than_the_window():
    assert ssim.ssim(np.zeros((8, 30)), np.zeros((8, 30)), 1.0) is None


def _figures(gt, test, valid, region):
    ref = metrics.Reference(gt, np.clip(gt, 0, 1), valid)
    hdr, _ = flip_metric.flip_map(gt, test, "HDR")
    ldr, _ = flip_metric.flip_map(np.clip(gt, 0, 1), np.clip(test, 0, 1), "LDR")
    display = np.clip(test, 0, 1)
    maps = metrics.Maps(ref, test, display, hdr, ldr)
    return metrics.region_figures(ref, test, display, maps, region)


def test_a_perturbation_outside_a_mask_leaves_the_masked_figures_unchanged():
    gt = smooth_image(48, 40)
    base = gt + 0.03 * np.sin(np.arange(48) * 2.1)[np.newaxis, :, np.newaxis]
    region = np.zeros(gt.shape[:2], dtype=bool)
    region[26:, :] = True  # the bottom rows; the perturbation sits 16+ rows above them
    outside = base.copy()
    outside[:10, :, :] += 0.4
    inside = base.copy()
    inside[30:34, 10:20, :] += 0.4
    reference = _figures(gt, base, None, region)
    moved_outside = _figures(gt, outside, None, region)
    moved_inside = _figures(gt, inside, None, region)
    for key in metrics.FIGURES:
        assert moved_outside[key] == pytest.approx(reference[key], rel=1e-9, abs=1e-12), key
    for key in ("rmse", "rel_mse", "psnr", "ssim", "flip_hdr", "display_rmse", "flip_ldr"):
        assert moved_inside[key] != pytest.approx(reference[key], rel=1e-6), key
    assert reference["pixels"] == 14 * 48


def test_pixels_outside_the_valid_mask_never_enter_any_figure_even_ssim_windows():
    gt = smooth_image(48, 40)
    base = gt + 0.02 * np.cos(np.arange(40) * 1.7)[:, np.newaxis, np.newaxis]
    valid = np.ones(gt.shape[:2], dtype=bool)
    valid[:8, :] = False
    sky = base.copy()
    sky[:8, :, :] += 3.0  # right next to valid pixels: inside their SSIM windows
    a = _figures(gt, base, valid, valid)
    b = _figures(gt, sky, valid, valid)
    for key in ("pixels", "rmse", "rel_mse", "psnr", "ssim", "display_rmse", "display_psnr",
                "display_ssim"):
        assert b[key] == pytest.approx(a[key], rel=1e-12, abs=1e-15), key


def test_empty_region_gives_no_figures():
    gt = smooth_image()
    figures = _figures(gt, gt + 0.1, None, np.zeros(gt.shape[:2], dtype=bool))
    assert figures["pixels"] == 0
    assert all(figures[k] is None for k in metrics.FIGURES if k != "pixels")


def test_hdr_offset_makes_signed_images_non_negative_with_one_shift():
    a = np.array([[-0.5, 0.2]])
    b = np.array([[0.1, -1.5]])
    assert flip_metric.hdr_offset([a, b]) == 1.5
    assert flip_metric.hdr_offset([a + 2, b + 2]) == 0.0


def test_flip_grows_with_the_error():
    gt = smooth_image()
    small, _ = flip_metric.flip_map(gt, gt + 0.02, "HDR")
    large, _ = flip_metric.flip_map(gt, gt + 0.2, "HDR")
    assert 0.0 < small.mean() < large.mean() <= 1.0
