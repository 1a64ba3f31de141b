"""Per-image error figures against the ground truth: RMSE, relative MSE, PSNR, SSIM and
FLIP, on linear EXRs and on display PNGs, over the valid pixels and over each mask."""

import math

import numpy as np

from . import ssim as ssim_module

PSNR_CAP_DB = 100.0  # identical images (MSE 0) and anything better report this
REL_MSE_EPSILON = 1e-2
LUMINANCE = np.array([0.2126, 0.7152, 0.0722])  # Rec. 709 / sRGB primaries


def luminance(rgb):
    return np.asarray(rgb, dtype=np.float64) @ LUMINANCE


def _select(a, region):
    return a if region is None else a[region]


def mse(x, y, region=None):
    """Mean of squared differences over the region's pixels and all channels; None if empty."""
    d = _select(np.asarray(x, np.float64) - np.asarray(y, np.float64), region)
    return float(np.mean(d * d)) if d.size else None


def rmse(x, y, region=None):
    m = mse(x, y, region)
    return None if m is None else math.sqrt(m)


def rel_mse(x, y, region=None):
    """Mean of (x - y)^2 / (y^2 + 1e-2), y the ground truth."""
    x = _select(np.asarray(x, np.float64), region)
    y = _select(np.asarray(y, np.float64), region)
    if not x.size:
        return None
    return float(np.mean((x - y) ** 2 / (y * y + REL_MSE_EPSILON)))


def psnr_from_mse(m, peak):
    if m is None:
        return None
    if m <= 0.0:
        return PSNR_CAP_DB
    return min(PSNR_CAP_DB, 10.0 * math.log10(peak * peak / m))


def psnr(x, y, peak, region=None):
    return psnr_from_mse(mse(x, y, region), peak)


def linear_peak(gt, valid):
    """PSNR peak of linear images: the ground truth's largest value over valid pixels; when
    that is not positive (raw noise can be all negative) its range, and 1.0 if flat."""
    values = _select(gt, valid)
    if values.size == 0:
        return 1.0
    peak = float(values.max())
    if peak <= 0.0:
        peak = float(values.max() - values.min())
    return peak if peak > 0.0 else 1.0


def luminance_range(gt_luminance, valid):
    """SSIM data range of linear images: max - min of the ground truth's luminance."""
    values = _select(gt_luminance, valid)
    if values.size == 0:
        return 1.0
    r = float(values.max() - values.min())
    return r if r > 0.0 else 1.0


class Reference:
    """The ground truth and what every comparison with it shares: the valid mask, the PSNR
    peak and the SSIM data range (linear), and luminances computed once."""

    def __init__(self, linear, display, valid):
        self.linear = linear
        self.display = display
        self.valid = valid  # HxW bool, or None for every pixel
        self.linear_y = luminance(linear)
        self.display_y = luminance(display)
        self.peak = linear_peak(linear, valid)
        self.data_range = luminance_range(self.linear_y, valid)


FIGURES = ("pixels", "rmse", "rel_mse", "psnr", "ssim", "flip_hdr",
           "display_rmse", "display_psnr", "display_ssim", "flip_ldr")


class Maps:
    """The per-pixel maps of one image against the reference, computed once for all regions:
    SSIM of linear and of display luminance, HDR and LDR FLIP."""

    def __init__(self, ref, linear, display, flip_hdr, flip_ldr):
        self.ssim = ssim_module.ssim_map(luminance(linear), ref.linear_y, ref.data_range,
                                         ref.valid)
        self.display_ssim = ssim_module.ssim_map(luminance(display), ref.display_y, 1.0,
                                                 ref.valid)
        self.flip_hdr = flip_hdr
        self.flip_ldr = flip_ldr


def region_figures(ref, linear, display, maps, region):
    """Every figure of one image over one region (HxW bool that already excludes invalid
    pixels). Linear: RMSE, rel. MSE, PSNR (peak ref.peak), SSIM of luminance (range
    ref.data_range), mean HDR FLIP. Display: RMSE, PSNR (peak 1), SSIM (range 1), LDR FLIP."""
    count = int(np.count_nonzero(region))
    if count == 0:
        return {key: (0 if key == "pixels" else None) for key in FIGURES}
    m = mse(linear, ref.linear, region)
    d = mse(display, ref.display, region)
    return {
        "pixels": count,
        "rmse": math.sqrt(m),
        "rel_mse": rel_mse(linear, ref.linear, region),
        "psnr": psnr_from_mse(m, ref.peak),
        "ssim": ssim_module.mean_over(maps.ssim, ref.valid, region),
        "flip_hdr": float(np.mean(maps.flip_hdr[region])),
        "display_rmse": math.sqrt(d),
        "display_psnr": psnr_from_mse(d, 1.0),
        "display_ssim": ssim_module.mean_over(maps.display_ssim, ref.valid, region),
        "flip_ldr": float(np.mean(maps.flip_ldr[region])),
    }
