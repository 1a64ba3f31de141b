#!/usr/bin/env python3
"""First look at relief (docs/relief.md): per distance band of scenes/relief.gltf at 160 x 90,
the mean and RMSE of 4 and 64 spp unfiltered, 4 spp filtered with and without the roughness
transfer, against 2048 spp unfiltered (seed 7). Not the issue's experiment (gabortrace compare,
experiments/relief/relief_bands.py); its figures in docs/relief.md are those of the renderer
before relief bumps became a microsurface, which they led to;
reads the EXRs that these commands write into /tmp/relief:

  gabortrace render scenes/relief.gltf --res 160 90 --spp 4 -o /tmp/relief/q_a4.exr
  gabortrace render scenes/relief.gltf --res 160 90 --spp 4 --no-roughness-transfer -o /tmp/relief/q_f4.exr
  gabortrace render scenes/relief.gltf --res 160 90 --spp 64 --texture-filter none -o /tmp/relief/q_n64.exr
  gabortrace render scenes/relief.gltf --res 160 90 --spp 4 --texture-filter none -o /tmp/relief/q_n4.exr
  gabortrace render scenes/relief.gltf --res 160 90 --spp 2048 --texture-filter none --seed 7 -o /tmp/relief/q_gt.exr

Needs numpy and the OpenImageIO Python module (the experiments' venv).
"""
import numpy as np
import OpenImageIO as oiio


def load(p):
    i = oiio.ImageInput.open(p)
    a = i.read_image("float")
    i.close()
    return a[..., :3]


def main():
    gt = load('/tmp/relief/q_gt.exr')
    bands = {'far (rows 30-36)': (30, 36), 'middle (36-50)': (36, 50), 'near (50-90)': (50, 90)}
    for k in ['n4', 'n64', 'a4', 'f4']:
        img = load('/tmp/relief/q_%s.exr' % k)
        parts = []
        for name, (r0, r1) in bands.items():
            a, g = img[r0:r1, :], gt[r0:r1, :]
            parts.append("%s mean %.3f vs %.3f (%+.1f%%) rmse %.3f" % (
                name, a.mean(), g.mean(), 100 * (a.mean() / g.mean() - 1),
                np.sqrt(((a - g) ** 2).mean())))
        print(k, " | ".join(parts))


if __name__ == "__main__":
    main()
