"""SSIM (Wang, Bovik, Sheikh, Simoncelli 2004) on one channel: 11x11 Gaussian window with
sigma 1.5, K1 = 0.01, K2 = 0.03, population (not sample) covariances, as in the paper.

Pixels outside `weights` (the valid mask) never enter a window: local statistics are weighted
averages over the window's valid pixels. Only window centres whose whole window lies inside
the image are scored (the paper's 'valid' region), so on an unmasked image this is exactly the
reference formulation."""

import numpy as np

WINDOW = 11
SIGMA = 1.5
K1 = 0.01
K2 = 0.03


def gaussian_taps(size=WINDOW, sigma=SIGMA):
    radius = (size - 1) / 2.0
    x = np.arange(size, dtype=np.float64) - radius
    taps = np.exp(-(x * x) / (2.0 * sigma * sigma))
    return taps / taps.sum()


def _filter_valid(image, taps):
    """Separable correlation with no padding: output (H-10)x(W-10), one value per window."""
    n = len(taps)
    rows = sum(t * image[i:image.shape[0] - n + 1 + i, :] for i, t in enumerate(taps))
    return sum(t * rows[:, i:rows.shape[1] - n + 1 + i] for i, t in enumerate(taps))


def ssim_map(x, y, data_range, weights=None):
    """SSIM per window centre, shape (H-10)x(W-10); NaN where the centre has no valid pixel
    in its window. Returns None when the image is smaller than the window."""
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    if x.shape[0] < WINDOW or x.shape[1] < WINDOW:
        return None
    taps = gaussian_taps()
    w = np.ones_like(x) if weights is None else np.asarray(weights, dtype=np.float64)
    norm = _filter_valid(w, taps)

    def mean(a):
        return _filter_valid(w * a, taps) / norm

    with np.errstate(invalid="ignore", divide="ignore"):
        mu_x, mu_y = mean(x), mean(y)
        var_x = mean(x * x) - mu_x * mu_x
        var_y = mean(y * y) - mu_y * mu_y
        cov = mean(x * y) - mu_x * mu_y
    c1 = (K1 * data_range) ** 2
    c2 = (K2 * data_range) ** 2
    result = ((2 * mu_x * mu_y + c1) * (2 * cov + c2)) / (
        (mu_x * mu_x + mu_y * mu_y + c1) * (var_x + var_y + c2))
    result[norm <= 0] = np.nan
    return result


def centre_mask(mask):
    """The part of a full-size HxW mask that lines up with ssim_map's window centres."""
    r = WINDOW // 2
    return np.asarray(mask)[r:mask.shape[0] - r, r:mask.shape[1] - r]


def ssim(x, y, data_range, weights=None, region=None):
    """Mean SSIM over window centres that lie in `region` (HxW bool; default all) and in
    `weights`; None when no window centre qualifies."""
    return mean_over(ssim_map(x, y, data_range, weights), weights, region)


def mean_over(s, weights=None, region=None):
    """The mean of an ssim_map over the window centres in `region` and `weights`."""
    if s is None:
        return None
    keep = np.isfinite(s)
    if weights is not None:
        keep &= centre_mask(np.asarray(weights) > 0)
    if region is not None:
        keep &= centre_mask(region)
    if not keep.any():
        return None
    return float(np.mean(s[keep]))
