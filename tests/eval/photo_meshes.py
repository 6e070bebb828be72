#!/usr/bin/env python3
"""photo_meshes.py HEIGHT.npy OUTDIR N [ZGAIN]: meshes for the ICP tests.

Reads a height grid skinrough wrote (float32 .npy, read here without
numpy), takes its top-left N x N vertices (times ZGAIN, default 1) as the
contract's grid mesh (vertex (x, y) at (x, y, z), each cell split
(x,y)-(x+1,y)-(x+1,y+1) and (x,y)-(x+1,y+1)-(x,y+1)) and writes
OUTDIR/truth.ply, and for every motion below OUTDIR/NAME.ply, that mesh
moved by x -> s R x + t; OUTDIR/motions.json lists them with the inverse
motion ICP should find (s' = 1/s, R' = R^T, t' = -R^T t / s)."""
import array, ast, json, math, struct, sys

def read_npy(path):
    with open(path, 'rb') as f:
        data = f.read()
    assert data[:6] == b'\x93NUMPY', 'not a .npy file'
    major = data[6]
    if major == 1:
        hl = struct.unpack('<H', data[8:10])[0]; off = 10
    else:
        hl = struct.unpack('<I', data[8:12])[0]; off = 12
    hdr = ast.literal_eval(data[off:off + hl].decode('latin1'))
    assert hdr['descr'] == '<f4' and not hdr['fortran_order']
    a = array.array('f')
    a.frombytes(data[off + hl:])
    if sys.byteorder != 'little':
        a.byteswap()
    return a, hdr['shape']

def rot(axis, deg):
    l = math.sqrt(sum(c * c for c in axis))
    k = [c / l for c in axis]
    th = math.radians(deg); c, s, v = math.cos(th), math.sin(th), 1 - math.cos(th)
    return [[c + k[0]*k[0]*v, k[0]*k[1]*v - k[2]*s, k[0]*k[2]*v + k[1]*s],
            [k[1]*k[0]*v + k[2]*s, c + k[1]*k[1]*v, k[1]*k[2]*v - k[0]*s],
            [k[2]*k[0]*v - k[1]*s, k[2]*k[1]*v + k[0]*s, c + k[2]*k[2]*v]]

# name: (axis, degrees, translation, scale)
MOTIONS = {
    'rot2z': ([0, 0, 1], 2.0, [0.6, -0.4, 0.05], 1.0),
    'rot3': ([1, 2, 3], 3.0, [0.7, -0.4, 0.25], 1.0),
    'tilt': ([1, -1, 0], 1.5, [-0.3, 0.5, -0.2], 1.0),
    'scaled': ([1, 2, 3], 2.0, [0.5, 0.3, -0.1], 1.05),
    'shrunk': ([0, 0, 1], 1.0, [-0.4, 0.2, 0.1], 0.95),
}

def main():
    hpath, out, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
    gain = float(sys.argv[4]) if len(sys.argv) > 4 else 1.0
    z, shape = read_npy(hpath)
    h, w = shape
    assert n <= w and n <= h
    pts = [(x, y, gain * z[y * w + x]) for y in range(n) for x in range(n)]
    assert all(math.isfinite(p[2]) for p in pts), 'NaN height in the crop'
    tris = []
    for y in range(n - 1):
        for x in range(n - 1):
            a = y * n + x
            tris += [(a, a + 1, a + n + 1), (a, a + n + 1, a + n)]

    def write(path, P):
        with open(path, 'wb') as f:
            f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
                    b"property float x\nproperty float y\nproperty float z\n"
                    b"element face %d\nproperty list uchar int vertex_indices\n"
                    b"end_header\n" % (len(P), len(tris)))
            f.write(b''.join(struct.pack('<3f', *p) for p in P))
            f.write(b''.join(struct.pack('<B3i', 3, *t) for t in tris))

    write(out + '/truth.ply', pts)
    info = {'n': n, 'gain': gain,
            'z_range': max(p[2] for p in pts) - min(p[2] for p in pts),
            'motions': {}}
    for name, (axis, deg, t, s) in MOTIONS.items():
        R = rot(axis, deg)
        moved = [tuple(s * sum(R[i][k] * p[k] for k in range(3)) + t[i]
                       for i in range(3)) for p in pts]
        write(out + '/' + name + '.ply', moved)
        Ri = [[R[k][i] for k in range(3)] for i in range(3)]
        ti = [-sum(Ri[i][k] * t[k] for k in range(3)) / s for i in range(3)]
        info['motions'][name] = {'R': Ri, 't': ti, 's': 1 / s,
                                 'degrees': deg}
    with open(out + '/motions.json', 'w') as f:
        json.dump(info, f, indent=1)

main()
