"""Reads and checks DIR/manifest.json (schema gabortrace-compare/1, docs/compare-manifest.md).
Every problem is one ReportError naming the field, so the C++ side can see what it got wrong."""

import json
import os
import re
from dataclasses import dataclass, field

from .errors import ReportError

SCHEMA = "gabortrace-compare/1"
MODES = ("unfiltered", "filtered")
# Image and mask names become file names of heat maps and HTML ids.
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


@dataclass
class Image:
    name: str
    mode: str  # "ground_truth", "unfiltered" or "filtered"
    spp: int
    exr: str  # path as written in the manifest (relative to DIR)
    png: str
    time_s: float


@dataclass
class Mask:
    name: str
    exr: str


@dataclass
class Crop:
    name: str
    x: int
    y: int
    w: int
    h: int


@dataclass
class Manifest:
    directory: str
    raw: dict
    kind: str
    resolution: tuple
    ground_truth: Image
    images: list
    masks: list = field(default_factory=list)
    valid_mask: str = None
    crops: list = field(default_factory=list)
    cxx_metrics: dict = field(default_factory=dict)
    machine: dict = field(default_factory=dict)

    def path(self, relative):
        return os.path.join(self.directory, relative)


def _fail(where, message):
    raise ReportError(f"manifest.json: {where}: {message}")


def _get(obj, key, where, kinds, required=True):
    if key not in obj:
        if required:
            _fail(f"{where}{key}", "missing")
        return None
    value = obj[key]
    # bool is an int in Python; no field of the schema is a bool.
    if isinstance(value, bool) or not isinstance(value, kinds):
        names = "/".join(k.__name__ for k in (kinds if isinstance(kinds, tuple) else (kinds,)))
        _fail(f"{where}{key}", f"must be {names}, got {json.dumps(value)[:60]}")
    return value


def _name(obj, where):
    name = _get(obj, "name", where, str)
    if not _NAME.match(name):
        _fail(f"{where}name", f"'{name}' must be letters, digits, '_', '-' or '.'")
    return name


def _file(directory, obj, key, where, required=True):
    rel = _get(obj, key, where, str, required)
    if rel is None:
        return None
    if not rel:
        _fail(f"{where}{key}", "empty path")
    full = os.path.join(directory, rel)
    if not os.path.isfile(full):
        _fail(f"{where}{key}", f"file not found: {full}")
    return rel


def _image(directory, obj, where, mode=None):
    if not isinstance(obj, dict):
        _fail(where.rstrip("."), "must be an object")
    name = _name(obj, where)
    if mode is None:
        mode = _get(obj, "mode", where, str)
        if mode not in MODES:
            _fail(f"{where}mode", f"'{mode}' must be one of {', '.join(MODES)}")
    spp = _get(obj, "spp", where, int)
    if spp <= 0:
        _fail(f"{where}spp", "must be positive")
    time_s = float(_get(obj, "time_s", where, (int, float)))
    if not time_s >= 0.0:
        _fail(f"{where}time_s", "must be >= 0")
    return Image(name, mode, spp, _file(directory, obj, "exr", where),
                 _file(directory, obj, "png", where), time_s)


def load(directory):
    """Parses and checks DIR/manifest.json: schema, types, names, that every named file
    exists, crops inside the image. Image sizes are checked when the images are read."""
    path = os.path.join(directory, "manifest.json")
    if not os.path.isfile(path):
        raise ReportError(f"{path}: not found (the folder must hold a manifest.json)")
    try:
        with open(path, encoding="utf-8") as f:
            raw = json.load(f)
    except json.JSONDecodeError as e:
        raise ReportError(f"{path}: invalid JSON at line {e.lineno} column {e.colno}: {e.msg}")
    except (OSError, UnicodeDecodeError) as e:
        raise ReportError(f"{path}: {e}")
    if not isinstance(raw, dict):
        raise ReportError(f"{path}: must hold a JSON object")

    schema = _get(raw, "schema", "", str)
    if schema != SCHEMA:
        _fail("schema", f"'{schema}' is not {SCHEMA}")
    kind = _get(raw, "kind", "", str)
    if kind not in ("scene", "plane"):
        _fail("kind", f"'{kind}' must be scene or plane")
    _get(raw, "scene", "", str)
    _get(raw, "camera", "", (str, int))
    _get(raw, "seed", "", int)
    _get(raw, "pixel_filter_sigma", "", (int, float))
    _get(raw, "command_line", "", str)
    _get(raw, "software", "", str)

    resolution = _get(raw, "resolution", "", list)
    if (len(resolution) != 2 or any(isinstance(v, bool) or not isinstance(v, int) or v <= 0
                                    for v in resolution)):
        _fail("resolution", f"must be [W, H] with positive integers, got {resolution}")

    machine = _get(raw, "machine", "", dict)
    _get(machine, "cpu", "machine.", str)
    _get(machine, "cores", "machine.", int)
    _get(machine, "threads", "machine.", int)

    gt_obj = _get(raw, "ground_truth", "", dict)
    ground_truth = _image(directory, gt_obj, "ground_truth.", mode="ground_truth")

    images_raw = _get(raw, "images", "", list)
    if not images_raw:
        _fail("images", "must list at least one image")
    images = [_image(directory, obj, f"images[{i}].") for i, obj in enumerate(images_raw)]
    names = [ground_truth.name] + [im.name for im in images]
    for i, im in enumerate(images):
        if im.name in names[:i + 1]:
            _fail(f"images[{i}].name", f"'{im.name}' is already the name of another image")
    for i, im in enumerate(images):
        if any(o.mode == im.mode and o.spp == im.spp for o in images[:i]):
            _fail(f"images[{i}]", f"a second {im.mode} image at {im.spp} spp")

    masks = []
    masks_raw = _get(raw, "masks", "", list, required=False) or []
    for i, obj in enumerate(masks_raw):
        where = f"masks[{i}]."
        if not isinstance(obj, dict):
            _fail(f"masks[{i}]", "must be an object")
        name = _name(obj, where)
        if name == "all" or any(m.name == name for m in masks):
            _fail(f"{where}name", f"'{name}' is reserved or used twice")
        masks.append(Mask(name, _file(directory, obj, "exr", where)))

    valid_mask = _file(directory, raw, "valid_mask", "", required=False)

    width, height = resolution
    crops = []
    for i, obj in enumerate(_get(raw, "crops", "", list, required=False) or []):
        where = f"crops[{i}]."
        if not isinstance(obj, dict):
            _fail(f"crops[{i}]", "must be an object")
        name = _get(obj, "name", where, str)
        x, y, w, h = (_get(obj, k, where, int) for k in ("x", "y", "w", "h"))
        if w <= 0 or h <= 0 or x < 0 or y < 0 or x + w > width or y + h > height:
            _fail(f"crops[{i}]", f"{w}x{h} at ({x}, {y}) is not inside the {width}x{height} image")
        crops.append(Crop(name, x, y, w, h))

    cxx = _get(raw, "cxx_metrics", "", dict, required=False) or {}
    for name, figures in cxx.items():
        if name not in names:
            _fail(f"cxx_metrics.{name}", "no image of that name")
        if not isinstance(figures, dict):
            _fail(f"cxx_metrics.{name}", "must be an object")
        for key, value in figures.items():
            if value is not None and (isinstance(value, bool)
                                      or not isinstance(value, (int, float))):
                _fail(f"cxx_metrics.{name}.{key}", "must be a number")

    return Manifest(directory=directory, raw=raw, kind=kind, resolution=(width, height),
                    ground_truth=ground_truth, images=images, masks=masks,
                    valid_mask=valid_mask, crops=crops, cxx_metrics=cxx, machine=machine)
