#!/usr/bin/env python3
"""Writes the seed corpus of one fuzz target (tests/fuzz) from the project's own files.

usage: make_seeds.py TARGET OUTDIR SOURCE_DIR SHARED_DIR

gltf: the shipped scenes (scenes/, tests/scenes/, tests/data/gltf/) and, when present, the
  sample assets of SHARED_DIR/assets, with external buffers and images inlined as data URIs
  (the fuzzer writes one file and nothing beside it); files over 80 KB are left out (a
  mutation of a large file is slow to load, and the structure is what the fuzzer explores).
overlay: experiments/overlays/*.json and one overlay per noise definition of those scenes.
noise_definition: every noise definition of those scenes and overlays, one per file.
noise_command: `gabortrace noise` flags for each definition's parameters, and a few runs that
  use the output flags.
part_file: the part EXRs of tests/fuzz/seeds/part_file (4 x 4 renders of the default scene by
  `gabortrace render --part`: whole, half-float, and one sample range of two).
"""
import base64
import json
import os
import pathlib
import sys

MAX_BYTES = 80 * 1024


def scene_files(source, shared):
    roots = [source / "scenes", source / "tests" / "scenes", source / "tests" / "data" / "gltf"]
    assets = shared / "assets"
    if assets.is_dir():
        roots += [assets / "gltf", assets / "gltf-extended"]
    else:
        print(f"make_seeds: {assets} is absent; seeding from the project's scenes only")
    for root in roots:
        for path in sorted(root.rglob("*")):
            if path.suffix.lower() in (".gltf", ".glb") and path.is_file():
                yield path


def inline(path):
    """The file's bytes, external resources inlined; None when too big."""
    raw = path.read_bytes()
    if path.suffix.lower() == ".glb":
        return raw if len(raw) <= MAX_BYTES else None
    try:
        doc = json.loads(raw)
    except (ValueError, UnicodeDecodeError):
        return raw if len(raw) <= MAX_BYTES else None
    for key in ("buffers", "images"):
        for entry in doc.get(key, []) if isinstance(doc, dict) else []:
            uri = entry.get("uri") if isinstance(entry, dict) else None
            if not isinstance(uri, str) or uri.startswith("data:"):
                continue
            target = path.parent / uri
            if not target.is_file() or target.stat().st_size > MAX_BYTES:
                return None
            mime = "application/octet-stream" if key == "buffers" else (
                "image/png" if target.suffix.lower() == ".png" else "image/jpeg")
            data = base64.b64encode(target.read_bytes()).decode()
            entry["uri"] = f"data:{mime};base64,{data}"
    out = json.dumps(doc, separators=(",", ":")).encode()
    return out if len(out) <= MAX_BYTES else None


def definitions(source, shared):
    for path in scene_files(source, shared):
        if path.suffix.lower() != ".gltf":
            continue
        try:
            doc = json.loads(path.read_bytes())
            yield from doc["extensions"]["GABORTRACE_gabor_noise"]["noises"]
        except (ValueError, KeyError, TypeError, UnicodeDecodeError):
            pass
    for path in sorted((source / "experiments" / "overlays").glob("*.json")):
        yield from json.loads(path.read_text()).get("noises", [])


def flags(d):
    words = []
    for key, flag in (("type", "--type"), ("K", "--K"), ("a", "--a"), ("F0", "--F0"),
                      ("w0", "--w0"), ("impulses", "--impulses"), ("seed", "--seed"),
                      ("seeding", "--seeding"), ("window", "--window")):
        if key in d:
            words += [flag, str(d[key])]
    for key, flag in (("F0Range", "--F0-range"), ("w0Range", "--w0-range")):
        if key in d:
            words += [flag] + [str(v) for v in d[key]]
    return " ".join(words)


def main():
    target, outdir, source, shared = sys.argv[1], *map(pathlib.Path, sys.argv[2:5])
    outdir.mkdir(parents=True, exist_ok=True)
    seeds = []
    if target == "gltf":
        for path in scene_files(source, shared):
            data = inline(path)
            if data is not None:
                seeds.append((path.name, data))
    elif target == "overlay":
        for path in sorted((source / "experiments" / "overlays").glob("*.json")):
            seeds.append((path.name, path.read_bytes()))
        for i, d in enumerate(definitions(source, shared)):
            overlay = {"noises": [d], "materials": [
                {"material": ["ground", "gold", "red plastic", "blue metal"][i % 4],
                 "baseColorTexture": {"noise": 0}, "roughnessFactor": 0.5}]}
            seeds.append((f"overlay{i}.json", json.dumps(overlay).encode()))
    elif target == "noise_definition":
        for i, d in enumerate(definitions(source, shared)):
            seeds.append((f"definition{i}.json", json.dumps(d).encode()))
    elif target == "noise_command":
        for i, d in enumerate(definitions(source, shared)):
            seeds.append((f"flags{i}.txt", flags(d).encode()))
        for i, line in enumerate([
                "-o noise.png",
                "--type anisotropic --w0 0.5 -o noise.exr --colormap ember",
                "--F0-range 0.05 0.1 --w0-range 0 1 --spectrum spectrum.png --spectrum-zoom 2",
                "--a 0.1 --scale 0.5 --height --ramp 0:#000000,1:#ffffff -o h.png",
                "--impulses 1 --seeding paper --seed 4294967295 -o n.exr --no-preview",
                "--window smooth --type bandlimited --F0-range 0.02 0.2 -o w.exr"]):
            seeds.append((f"run{i}.txt", line.encode()))
    elif target == "part_file":
        for path in sorted((source / "tests" / "fuzz" / "seeds" / "part_file").glob("*.exr")):
            seeds.append((path.name, path.read_bytes()))
    else:
        sys.exit(f"make_seeds: unknown target '{target}'")
    for name, data in seeds:
        (outdir / f"{len(data):07d}-{name}").write_bytes(data)
    print(f"make_seeds: {len(seeds)} seeds for {target} in {outdir}")


if __name__ == "__main__":
    main()
