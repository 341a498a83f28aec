#!/usr/bin/env python3
"""Writes the broken-file corpus of tests/broken_files.rs into this folder.

Each file is broken in one way (see README.md); the expected errors are in tests/broken_files.rs.
The files are kept in git: run this only to remake them after changing it.
"""
import json
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def put(name, data):
    path = os.path.join(HERE, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(path, "wb") as f:
        f.write(data)


GARBAGE = bytes((i * 2654435761 >> 13) & 0xFF for i in range(512))
TRIANGLE = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)]

# ---- 3DS ----


def chunk(cid, *parts):
    body = b"".join(parts)
    return struct.pack("<HI", cid, len(body) + 6) + body


def vertices(points):
    return chunk(0x4110, struct.pack("<H", len(points)), *(struct.pack("<3f", *p) for p in points))


def faces(triangles):
    return chunk(0x4120, struct.pack("<H", len(triangles)), *(struct.pack("<4H", *t, 7) for t in triangles))


def tds(mesh_chunks, name=b"A"):
    obj = chunk(0x4000, name + b"\0", chunk(0x4100, *mesh_chunks))
    return chunk(0x4D4D, chunk(0x0002, struct.pack("<I", 3)), chunk(0x3D3D, obj))


good_3ds = tds([vertices(TRIANGLE), faces([(0, 1, 2)])])
put("3ds/truncated.3ds", good_3ds[:70])
overrun = bytearray(good_3ds)
overrun[36 + 2:36 + 6] = struct.pack("<I", 400)  # the vertex chunk claims more than its tri-mesh holds
put("3ds/chunk-overruns-parent.3ds", bytes(overrun))
many = bytearray(tds([vertices(TRIANGLE), faces([(0, 1, 2)])]))
many[80 + 6:80 + 8] = struct.pack("<H", 65535)  # the face chunk claims 65535 faces
put("3ds/face-count-overruns-chunk.3ds", bytes(many))
put("3ds/face-index-out-of-range.3ds", tds([vertices(TRIANGLE), faces([(0, 1, 3)])]))
put("3ds/nan-vertex.3ds", tds([vertices([(0, 0, 0), (1, float("nan"), 0), (0, 1, 0)]), faces([(0, 1, 2)])]))
put("3ds/infinite-vertex.3ds", tds([vertices([(0, 0, 0), (1, 0, 0), (0, float("-inf"), 0)]), faces([(0, 1, 2)])]))
put("3ds/zero-area.3ds", tds([vertices([(0, 0, 0), (1, 1, 1), (2, 2, 2)]), faces([(0, 1, 2)])]))
put("3ds/garbage.3ds", GARBAGE)
put("3ds/empty.3ds", b"")

# ---- OBJ ----

SQUARE = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
put("obj/negative-index.obj", SQUARE + "f -1 -2 -3\nf -1 -2 -9\n")
put("obj/index-out-of-range.obj", SQUARE + "f 1 2 3\nf 1 3 5\n")
put("obj/index-zero.obj", SQUARE + "f 0 1 2\n")
put("obj/nan-vertex.obj", "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n")
put("obj/infinite-vertex.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n")
put("obj/zero-area.obj", "v 0 0 0\nv 1 1 1\nv 2 2 2\nv 0 0 0\nf 1 2 3\nf 1 4 2\n")
# One good triangle and two degenerate ones: the good one is kept and the others counted.
put("obj/some-degenerate.obj", SQUARE + "v 2 2 0\nf 1 2 3\nf 1 3 5\nf 1 1 2\n")
# Three triangles on one edge (a fin) and a face given twice: not a manifold, read as it is.
put("obj/non-manifold.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\nf 1 2 3\n")
put("obj/truncated.obj", SQUARE + "f 1 2")
put("obj/garbage.obj", GARBAGE)
put("obj/empty.obj", b"")

# ---- STL ----


def stl_binary(facets, count=None):
    out = b"binary".ljust(80, b" ") + struct.pack("<I", len(facets) if count is None else count)
    for f in facets:
        out += struct.pack("<3f", 0, 0, 1) + b"".join(struct.pack("<3f", *p) for p in f) + b"\0\0"
    return out


put("stl/truncated-binary.stl", stl_binary([TRIANGLE, TRIANGLE])[:150])
put("stl/four-billion-facets.stl", stl_binary([TRIANGLE], count=4_000_000_000))
put("stl/nan-binary.stl", stl_binary([TRIANGLE, [(0, 0, 0), (1, 0, 0), (0, 0, float("nan"))]]))
put("stl/infinite-ascii.stl",
    "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 inf 0\nendloop\nendfacet\nendsolid s\n")
put("stl/truncated-ascii.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n")
put("stl/zero-area.stl", stl_binary([[(0, 0, 0), (1, 0, 0), (2, 0, 0)]]))
put("stl/garbage.stl", GARBAGE)
put("stl/empty.stl", b"")

# ---- PLY ----

PLY_ASCII = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 1\nproperty list uchar int vertex_indices\nend_header\n")
put("ply/negative-index.ply", PLY_ASCII + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n")
put("ply/nan-vertex.ply", PLY_ASCII + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n")
put("ply/truncated.ply", PLY_ASCII + "0 0 0\n1 0 0\n0 1")


def ply_binary(faces_header, body_faces, index_type="int", fmt="<3i"):
    header = ("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
              f"property float z\nelement face {faces_header}\nproperty list uchar {index_type} vertex_indices\n"
              "end_header\n").encode()
    body = b"".join(struct.pack("<3f", *p) for p in TRIANGLE)
    for f in body_faces:
        body += struct.pack("<B", 3) + struct.pack(fmt, *f)
    return header + body


put("ply/four-billion-faces.ply", ply_binary(4_000_000_000, [(0, 1, 2)]))
put("ply/index-out-of-range.ply", ply_binary(1, [(0, 1, 7)]))
put("ply/nan-float-index.ply", ply_binary(1, [(0.0, float("nan"), 2.0)], index_type="float", fmt="<3f"))
put("ply/garbage.ply", GARBAGE)
put("ply/empty.ply", b"")

# ---- glTF ----


def gltf(nodes, scenes=None, data=None, accessors=None, extra=None):
    import base64
    data = data if data is not None else b"".join(struct.pack("<3f", *p) for p in TRIANGLE)
    doc = {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(data), "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
        "bufferViews": [{"buffer": 0, "byteLength": len(data)}],
        "accessors": accessors or [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "nodes": nodes,
        "scenes": scenes if scenes is not None else [{"nodes": [0]}],
        "scene": 0,
    }
    doc.update(extra or {})
    return json.dumps(doc, indent=1)


put("gltf/node-cycle.gltf", gltf([{"children": [1]}, {"children": [2], "mesh": 0}, {"children": [1]}]))
put("gltf/nodes-nest-too-deep.gltf", gltf([{"children": [i + 1]} for i in range(299)] + [{"mesh": 0}]))
put("gltf/nan-position.gltf",
    gltf([{"mesh": 0}], data=b"".join(struct.pack("<3f", *p) for p in [(0, 0, 0), (1, 0, 0), (0, float("nan"), 0)])))
# Ten nested scales of 3e38 (each fine in f32) overflow f64 at the mesh of the last node.
put("gltf/node-scale-overflows.gltf",
    gltf([{"scale": [3e38, 3e38, 3e38], "children": [i + 1]} for i in range(9)] + [{"mesh": 0, "scale": [3e38, 3e38, 3e38]}]))
put("gltf/index-out-of-range.gltf", json.dumps(dict(json.loads(gltf([{"mesh": 0}], data=b"".join(struct.pack("<3f", *p) for p in TRIANGLE) + struct.pack("<3H", 0, 1, 9) + b"\0\0",
    accessors=[{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
               {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}])),
    bufferViews=[{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
    meshes=[{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}]), indent=1))
put("gltf/negative-index.gltf", gltf([{"mesh": -1}]))
put("gltf/accessor-count-overruns-view.gltf",
    gltf([{"mesh": 0}], accessors=[{"bufferView": 0, "componentType": 5126, "count": 4000000000, "type": "VEC3"}]))
# A node graph that instances 100 times one mesh of 2^20 vertices, all zero but three given sparsely:
# a file of 4 kB asking for 2.4 GB of vertices.
bomb = json.loads(gltf([{"children": list(range(1, 101))}] + [{"mesh": 0}] * 100,
    data=b"".join(struct.pack("<3f", *p) for p in TRIANGLE) + struct.pack("<3H", 0, 1, 2) + b"\0\0",
    accessors=[{"componentType": 5126, "count": 1 << 20, "type": "VEC3",
                "sparse": {"count": 3, "indices": {"bufferView": 1, "componentType": 5123}, "values": {"bufferView": 0}}}]))
bomb["bufferViews"] = [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}]
put("gltf/instancing-bomb.gltf", json.dumps(bomb, indent=1))
glb_json = json.dumps({"asset": {"version": "2.0"}}).encode().ljust(32, b" ")
glb = b"glTF" + struct.pack("<II", 2, 12 + 8 + len(glb_json)) + struct.pack("<I", len(glb_json)) + b"JSON" + glb_json
put("gltf/truncated.glb", glb[:30])
put("gltf/garbage.glb", GARBAGE)
put("gltf/empty.gltf", b"")

# ---- IES ----

IES = ("IES:LM-63-2019\n[TEST] T\n[TESTLAB] L\n[ISSUEDATE] 1-JAN-2020\n[MANUFAC] M\nTILT=NONE\n"
       "1 -1 1 3 1 1 2 0 0 0\n1 1 0\n0 45 90\n0\n10 20 30\n")
put("ies/truncated.ies", IES[:-7])
put("ies/negative-candela.ies", IES.replace("10 20 30", "10 -20 30"))
put("ies/nan-candela.ies", IES.replace("10 20 30", "10 nan 30"))
put("ies/two-billion-angles.ies", IES.replace("1 -1 1 3 1 1", "1 -1 1 2000000000 1 1"))
put("ies/angles-out-of-order.ies", IES.replace("0 45 90\n", "0 90 45\n"))
put("ies/garbage.ies", GARBAGE)
put("ies/empty.ies", b"")

# ---- EULUMDAT ----


def ldt(sets="1", isym="1", values=("100", "50", "0")):
    lines = ["Test", "3", isym, "1", "0", "3", "45", "R1", "Name", "N1", "f.ldt", "today",
             "100", "100", "50", "90", "90", "0", "0", "0", "0", "50", "80", "1", "0", sets,
             "1", "LED", "1000", "830", "80", "10"] + ["0.5"] * 10 + ["0", "0", "45", "90"] + list(values)
    return "\n".join(lines) + "\n"


put("eulumdat/truncated.ldt", ldt()[:120])
put("eulumdat/four-billion-lamp-sets.ldt", ldt(sets="4000000000"))
put("eulumdat/negative-intensity.ldt", ldt(values=("100", "-50", "0")))
put("eulumdat/infinite-intensity.ldt", ldt(values=("100", "inf", "0")))
put("eulumdat/garbage.ldt", GARBAGE)
put("eulumdat/empty.ldt", b"")

# ---- Scene files ----

LAMP = '[[surface]]\nname = "lamp"\ngenerator = { kind = "globe", diameter_mm = 60, base = false }\nemit = { flux_lm = 800 }\n'
put("scene/misspelt-key.toml", LAMP.replace("emit =", "emmit ="))
put("scene/negative-flux.toml", LAMP.replace("800", "-800"))
put("scene/nan-flux.toml", LAMP.replace("800", "nan"))
put("scene/broken-toml.toml", LAMP + "[[receiver]\nname = \"floor\"\n")
put("scene/huge-grid.toml", LAMP + '\n[[receiver]]\nname = "floor"\nkind = "grid"\nsize_m = [2, 2]\ncells = [100000, 100000]\n')
put("scene/missing-mesh.toml", '[[surface]]\nname = "lamp"\nmesh = "no-such-lamp.obj"\nemit = { flux_lm = 800 }\n')
put("scene/broken-mesh.toml", '[[surface]]\nname = "lamp"\nmesh = "../obj/nan-vertex.obj"\nemit = { flux_lm = 800 }\n')
put("scene/garbage.toml", GARBAGE)
put("scene/empty.toml", b"")
# Each grid, each generator within its own limit; together past the scene's.
put("scene/too-many-points.toml", LAMP + "".join(
    f'\n[[receiver]]\nname = "floor-{k}"\nkind = "grid"\nsize_m = [2, 2]\ncells = [3000, 3000]\n' for k in range(3)))
put("scene/too-many-cells.toml", LAMP + "".join(
    f'\n[[surface]]\nname = "wall-{k}"\ngenerator = {{ kind = "rectangle", width_m = 2, height_m = 2, nx = 3000, ny = 3000 }}\n'
    for k in range(3)))
