"""Image reading (EXR beauty, EXR masks, PNG previews) through the OpenImageIO wheel, and the
atomic writes every output goes through, so an interrupted run never leaves half a file."""

import os
import tempfile

import numpy as np
import OpenImageIO as oiio

from .errors import ReportError


def _read(path, fmt):
    inp = oiio.ImageInput.open(path)
    if inp is None:
        message = oiio.geterror() or "cannot open"
        raise ReportError(f"{path}: {message}")
    try:
        spec = inp.spec()
        pixels = inp.read_image(format=fmt)
        if pixels is None:
            raise ReportError(f"{path}: {oiio.geterror() or 'cannot read pixels'}")
        names = list(spec.channelnames)
    finally:
        inp.close()
    pixels = np.asarray(pixels)
    if pixels.ndim == 2:
        pixels = pixels[:, :, np.newaxis]
    return pixels, names


def _check_size(path, pixels, size):
    if size is None:
        return
    width, height = size
    if pixels.shape[1] != width or pixels.shape[0] != height:
        raise ReportError(
            f"{path}: size {pixels.shape[1]}x{pixels.shape[0]} does not match the manifest's "
            f"resolution {width}x{height}")


def _check_finite(path, pixels):
    bad = int(np.count_nonzero(~np.isfinite(pixels)))
    if bad:
        raise ReportError(f"{path}: {bad} pixel values are NaN or infinite")


def read_beauty(path, size=None):
    """A linear beauty EXR as float64 HxWx3: R,G,B by name, or a single channel Y (raw noise
    values of the plane) repeated as grey."""
    pixels, names = _read(path, "float")
    if all(c in names for c in ("R", "G", "B")):
        pixels = pixels[:, :, [names.index(c) for c in ("R", "G", "B")]]
    elif "Y" in names:
        pixels = np.repeat(pixels[:, :, [names.index("Y")]], 3, axis=2)
    elif len(names) == 1:
        pixels = np.repeat(pixels, 3, axis=2)
    else:
        raise ReportError(f"{path}: expected channels R,G,B or Y, found {','.join(names)}")
    _check_size(path, pixels, size)
    _check_finite(path, pixels)
    return pixels.astype(np.float64)


def read_mask(path, size=None):
    """A mask EXR as a bool HxW array: a pixel counts when its value is above 0.5. The channel
    is Y (or the only one); a multi-channel file without Y uses its first channel."""
    pixels, names = _read(path, "float")
    channel = names.index("Y") if "Y" in names else 0
    values = pixels[:, :, channel]
    _check_size(path, values[:, :, np.newaxis], size)
    _check_finite(path, values)
    return values > 0.5


def read_display(path, size=None):
    """A display preview (sRGB PNG) as float64 HxWx3 in [0, 1]; grey is repeated, alpha dropped."""
    pixels, names = _read(path, "float")
    channels = pixels.shape[2]
    if channels in (1, 2):
        pixels = np.repeat(pixels[:, :, :1], 3, axis=2)
    elif channels >= 3:
        pixels = pixels[:, :, :3]
    _check_size(path, pixels, size)
    _check_finite(path, pixels)
    return np.clip(pixels.astype(np.float64), 0.0, 1.0)


def write_exr(path, pixels, channels=None):
    """Writes float32 EXR (used by the tests to build manifests; the product only reads)."""
    pixels = np.ascontiguousarray(pixels, dtype=np.float32)
    if pixels.ndim == 2:
        pixels = pixels[:, :, np.newaxis]
    height, width, count = pixels.shape
    spec = oiio.ImageSpec(width, height, count, "float")
    if channels is not None:
        spec.channelnames = tuple(channels)
    _write_with_oiio(path, pixels, spec)


def write_png(path, pixels):
    """Writes an 8-bit PNG from values in [0, 1] (already display-encoded)."""
    pixels = np.clip(np.asarray(pixels, dtype=np.float64), 0.0, 1.0)
    if pixels.ndim == 2:
        pixels = pixels[:, :, np.newaxis]
    data = np.ascontiguousarray(np.round(pixels * 255.0).astype(np.uint8))
    height, width, count = data.shape
    _write_with_oiio(path, data, oiio.ImageSpec(width, height, count, "uint8"))


def _write_with_oiio(path, pixels, spec):
    def write(tmp):
        out = oiio.ImageOutput.create(path)
        if out is None or not out.open(tmp, spec):
            raise ReportError(f"{path}: {oiio.geterror() or 'cannot write'}")
        ok = out.write_image(pixels)
        out.close()
        if not ok:
            raise ReportError(f"{path}: {oiio.geterror() or 'cannot write pixels'}")

    atomic_write(path, write)


def atomic_write(path, writer):
    """Calls writer(tmp_path) for a temporary file beside path, then renames it into place;
    on failure the temporary file is removed and path is untouched."""
    directory = os.path.dirname(os.path.abspath(path))
    base, ext = os.path.splitext(os.path.basename(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{base}.", suffix=f".tmp{ext}", dir=directory)
    os.close(fd)
    try:
        writer(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def atomic_write_text(path, text):
    def write(tmp):
        with open(tmp, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)

    atomic_write(path, write)
