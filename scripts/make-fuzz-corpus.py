#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Seeds the fuzz corpora (one folder per target under OUT, default build-fuzz/corpus)
with small slices of the real data in tests/data: a few points per scan keep the seeds
to a few kilobytes, so libFuzzer mutates structure rather than megabytes of floats.
The input layouts are those the fuzz/*.cpp files describe."""
import pathlib
import struct
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data"
OUT = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "build-fuzz" / "corpus"
POINTS = 24  # per seed scan


def write(target, name, data):
    folder = OUT / target
    folder.mkdir(parents=True, exist_ok=True)
    (folder / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def ouster_points(scan, count=POINTS):
    """The first `count` non-zero x y z of a KITTI .bin (float32 x y z w records)."""
    raw = (DATA / "ouster-os1-128" / f"{scan:06d}.bin").read_bytes()
    points = []
    for x, y, z, _ in struct.iter_unpack("<4f", raw):
        if (x, y, z) != (0.0, 0.0, 0.0):
            points.append((x, y, z))
        if len(points) == count:
            break
    return points


def graph_seeds():
    """Two- and one-node graphs cut from scans.graph, the poses kept, points thinned."""
    raw = (DATA / "ouster-os1-128" / "scans.graph").read_bytes()
    (node_count,) = struct.unpack_from("<I", raw, 0)
    offset, nodes = 4, []
    for _ in range(min(node_count, 2)):
        (points,) = struct.unpack_from("<I", raw, offset)
        kept = raw[offset + 4: offset + 4 + 28 * min(points, POINTS)]
        tail_at = offset + 4 + 28 * points
        tail = raw[tail_at: tail_at + 28 + 36 + 4]  # translation, rotation, id
        nodes.append(struct.pack("<I", min(points, POINTS)) + kept + tail)
        offset = tail_at + len(tail)
    write("fuzz_graph", "two_nodes.graph", struct.pack("<I", 2) + b"".join(nodes) + struct.pack("<I", 0))
    write("fuzz_graph", "one_node.graph", struct.pack("<I", 1) + nodes[0])


def kitti_seeds():
    poses = (DATA / "ouster-os1-128" / "poses.txt").read_bytes()
    for scan in range(3):
        records = b"".join(struct.pack("<4f", *p, 1.0) for p in ouster_points(scan))
        records += struct.pack("<4f", 0, 0, 0, 0)  # a no-return beam
        write("fuzz_kitti", f"scan{scan}.bin", bytes([scan]) + poses + b"\0" + records)


def ply_seeds():
    points = ouster_points(1)
    header = "ply\nformat {}\ncomment octoray fuzz seed\nelement vertex {}\n{}end_header\n"
    floats = "property float x\nproperty float y\nproperty float z\nproperty float intensity\n"
    doubles = "property uchar tag\nproperty double x\nproperty double y\nproperty double z\n"
    body = b"".join(struct.pack("<4f", *p, 7.0) for p in points)
    write("fuzz_ply", "binary_float.ply", header.format("binary_little_endian 1.0", len(points), floats).encode() + body)
    body = b"".join(struct.pack("<B3d", 1, *p) for p in points)
    write("fuzz_ply", "binary_double.ply", header.format("binary_little_endian 1.0", len(points), doubles).encode() + body)
    rows = "".join(f"{x!r} {y!r} {z!r} 7\n" for x, y, z in points)
    face = "element face 1\nproperty list uchar int vertex_indices\n"
    write("fuzz_ply", "ascii.ply", header.format("ascii 1.0", len(points), floats + face) + rows + "3 0 1 2\n")
    # The real file's header, cut to a few of its vertices.
    raw = (DATA / "small-gicp" / "source.ply").read_bytes()
    end = raw.index(b"end_header\n") + len(b"end_header\n")
    head = raw[:end].replace(b"element vertex 69792", f"element vertex {POINTS}".encode())
    write("fuzz_ply", "small_gicp.ply", head + raw[end: end + 16 * POINTS])


def xyz_seeds():
    rows = "# x y z\n" + "".join(f"{x} {y} {z}\n" for x, y, z in ouster_points(2))
    write("fuzz_xyz", "plain.xyz", rows)
    pose = (DATA / "small-gicp" / "T_target_source.txt").read_bytes()
    write("fuzz_xyz", "posed.xyz", pose + b"\0" + rows.encode())


def tree_of(points, resolution_m, depth_limit):
    """Nested dicts child index -> subtree of the voxels hit by `points`, cut at depth_limit."""
    root = {}
    for p in points:
        key = [int(c // resolution_m) + 32768 for c in p]
        node = root
        for depth in range(depth_limit):
            bit = 15 - depth
            child = ((key[0] >> bit) & 1) | (((key[1] >> bit) & 1) << 1) | (((key[2] >> bit) & 1) << 2)
            node = node.setdefault(child, {})
    return root


HIT, MISS, CLAMP_MAX, CLAMP_MIN = 0.847298, -0.405465, 3.5110307, -2.0000279


def ot_nodes(node, leaf_value):
    """Pre-order (log-odds, child mask) records; inner nodes hold the max of their children."""
    if not node:
        return leaf_value, struct.pack("<fB", leaf_value, 0)
    children = [ot_nodes(node[i], HIT if i % 2 else MISS) for i in sorted(node)]
    value = max(v for v, _ in children)
    mask = sum(1 << i for i in node)
    return value, struct.pack("<fB", value, mask) + b"".join(b for _, b in children)


def bt_nodes(node):
    """2 bytes an inner node: per child 01 free leaf, 10 occupied leaf, 11 inner."""
    bits = 0
    for i, child in node.items():
        bits |= (3 if child else (2 if i % 2 else 1)) << (2 * i)
    return struct.pack("<H", bits) + b"".join(bt_nodes(node[i]) for i in sorted(node) if node[i])


def count(node):
    return 1 + sum(count(c) for c in node.values())


def tree_seeds():
    points = ouster_points(0, 6)
    for name, resolution_m, depth in (("fine", 0.2, 16), ("pruned", 0.2, 12)):
        root = tree_of(points, resolution_m, depth)
        header = "# Octomap OcTree{}file\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
        header += f"id OcTree\nsize {count(root)}\nres {resolution_m}\ndata\n"
        write("fuzz_ot", f"{name}.ot", header.format(" ").encode() + ot_nodes(root, HIT)[1])
        write("fuzz_bt", f"{name}.bt", header.format(" binary ").encode() + bt_nodes(root))
    empty = "# Octomap OcTree file\nid OcTree\nsize 0\nres 0.1\ndata\n"
    write("fuzz_ot", "empty.ot", empty)
    write("fuzz_bt", "empty.bt", empty.replace("OcTree file", "OcTree binary file"))


def mls_seeds():
    """.mls maps of a few Ouster points, one horizontal patch a cell plus a vertical one
    above it in the first cell; without the CRC-32 the harness appends."""
    resolution_m = 0.5
    cells = {}
    for x, y, z in ouster_points(0, 12):
        cells.setdefault((int(x // resolution_m), int(y // resolution_m)), []).append((z, 0.01, 0.0))
    first = next(iter(cells))
    top = max(m for m, _, _ in cells[first])
    cells[first].append((top + 2.0, 0.02, 0.5))
    config = (resolution_m, 1.0, 0.10, 3.0, -1.0, 1.0, 0.01, 1e-4)
    data = b"OCTOMLS\n" + struct.pack("<I8dQ", 1, *config, len(cells))
    for (cx, cy), patches in cells.items():
        patches = sorted(patches)
        kept = [patches[0]] + [p for p in patches[1:] if p[0] - p[2] > patches[0][0] + 0.2]
        data += struct.pack("<iiI", cx, cy, len(kept)) + b"".join(struct.pack("<3f", *p) for p in kept)
    write("fuzz_mls", "ouster.mls", data)
    write("fuzz_mls", "empty.mls", b"OCTOMLS\n" + struct.pack("<I8dQ", 1, *config, 0))


for seeds in (graph_seeds, kitti_seeds, ply_seeds, xyz_seeds, tree_seeds, mls_seeds):
    seeds()
print(f"fuzz corpus seeded in {OUT}")
