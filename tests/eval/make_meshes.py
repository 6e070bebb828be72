#!/usr/bin/env python3
"""make_meshes.py OUTDIR [N]: writes test meshes for skincompare figures and
the MeshLab cross-check (docs/evaluation-tools.md).

  truth.ply   N x N bumpy height grid (binary PLY, quality = 0.25)
  noisy.ply   the same surface sampled at spacing 2, offset by half a
              pixel, over three quarters of its rows, with deterministic
              height noise (+-0.05): the two meshes differ in shape and
              extent (quality = 0.75)
  moved.ply   truth moved by 4 degrees about z and (0.5, -0.3, 0.2)
  hausdorff.mlx  MeshLab script: Hausdorff Distance, vertex sampling, both
              directions, MaxDist = 100% of the bounding-box diagonal
"""
import math
import random
import struct
import sys

out = sys.argv[1]
n = int(sys.argv[2]) if len(sys.argv) > 2 else 200


def z(x, y):
    return (2 * math.sin(0.35 * x) * math.cos(0.3 * y) + 0.003 * x * x
            + 0.4 * math.sin(0.8 * x + 0.5 * y))


def grid_tris(w, h):
    t = []
    for y in range(h - 1):
        for x in range(w - 1):
            a = y * w + x
            t += [(a, a + 1, a + w + 1), (a, a + w + 1, a + w)]
    return t


def write(path, pts, tris, q):
    with open(path, 'wb') as f:
        f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
                b"property float x\nproperty float y\nproperty float z\n"
                b"property float quality\nelement face %d\n"
                b"property list uchar int vertex_indices\nend_header\n"
                % (len(pts), len(tris)))
        f.write(b"".join(struct.pack('<4f', p[0], p[1], p[2], q) for p in pts))
        f.write(b"".join(struct.pack('<B3i', 3, *t) for t in tris))


pts = [(x, y, z(x, y)) for y in range(n) for x in range(n)]
tris = grid_tris(n, n)
write(out + '/truth.ply', pts, tris, 0.25)
c, s = math.cos(math.radians(4)), math.sin(math.radians(4))
write(out + '/moved.ply',
      [(c * x - s * y + 0.5, s * x + c * y - 0.3, zz + 0.2) for x, y, zz in pts],
      tris, 0.25)
r = random.Random(3)
h2 = n * 3 // 4            # fewer rows: the meshes differ in extent too
m = n // 2
noisy = [(2 * x + 0.5, 2 * y + 0.5, z(2 * x + 0.5, 2 * y + 0.5) + r.uniform(-0.05, 0.05))
         for y in range(h2 // 2) for x in range(m)]
write(out + '/noisy.ply', noisy, grid_tris(m, h2 // 2), 0.75)
with open(out + '/hausdorff.mlx', 'w') as f:
    f.write('<!DOCTYPE FilterScript>\n<FilterScript>\n')
    for sampled, target in ((0, 1), (1, 0)):
        f.write(' <filter name="Hausdorff Distance">\n'
                '  <Param type="RichMesh" value="%d" name="SampledMesh"/>\n'
                '  <Param type="RichMesh" value="%d" name="TargetMesh"/>\n'
                '  <Param type="RichBool" value="false" name="SaveSample"/>\n'
                '  <Param type="RichBool" value="true" name="SampleVert"/>\n'
                '  <Param type="RichBool" value="false" name="SampleEdge"/>\n'
                '  <Param type="RichBool" value="false" name="SampleFauxEdge"/>\n'
                '  <Param type="RichBool" value="false" name="SampleFace"/>\n'
                '  <Param type="RichInt" value="100000000" name="SampleNum"/>\n'
                '  <Param type="RichAbsPerc" value="1000000" min="0" max="1000000" name="MaxDist"/>\n'
                ' </filter>\n' % (sampled, target))
    f.write('</FilterScript>\n')
