"""NVIDIA FLIP through the flip-evaluator package: HDR FLIP on linear images, LDR FLIP on
display images. Returns the per-pixel error map so that masks can average over their pixels."""

import numpy as np
import flip_evaluator


def _rgb32(image):
    return np.ascontiguousarray(image, dtype=np.float32)


def flip_map(reference, test, dynamic_range):
    """(error map HxW in [0, 1], parameters FLIP used). dynamic_range is "HDR" (linear,
    non-negative values; FLIP picks its exposure range from the reference) or "LDR" (sRGB
    values in [0, 1])."""
    # A fresh parameters dict on every call: the package's default argument is a shared dict.
    error, _, parameters = flip_evaluator.evaluate(
        _rgb32(reference), _rgb32(test), dynamic_range, inputsRGB=True, applyMagma=False,
        computeMeanError=False, parameters={})
    error = np.asarray(error, dtype=np.float64)
    if error.ndim == 3:
        error = error[:, :, 0]
    # LDR FLIP reports its unused exposure settings as inf / -1; keep what was used.
    used = {}
    for key, value in parameters.items():
        if isinstance(value, (float, np.floating)):
            if np.isfinite(value):
                used[key] = float(value)
        elif not (key == "numExposures" and value < 0):
            used[key] = value
    return error, used


def hdr_offset(images):
    """HDR FLIP needs non-negative linear values; raw noise (the plane's Y) is signed. One
    offset for every image of the run, so that the figures stay comparable: minus the
    smallest value of all of them, or 0 when none is negative."""
    lowest = min(float(np.min(im)) for im in images)
    return -lowest if lowest < 0.0 else 0.0
