"""Readers of harness.io on small hand-written files: each format's conventions, and the
named errors (with file and line) for malformed input."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest
from _surfaces import CUBE_QUADS, CUBE_TRIS, CUBE_V, off_text, square_ring

import harness.io as hio
from harness.errors import InputError, ParseError, UnsupportedFormatError


def write(tmp: Path, name: str, text: str) -> Path:
    p = tmp / name
    p.write_text(text)
    return p


# ----------------------------------------------------------------------------- TetGen / Triangle

POLY_3D = """# a box whose top facet has a square hole, 1-based
12 3 0 1
1 0 0 0 5
2 4 0 0 5
3 4 4 0 5
4 0 4 0 5
5 0 0 1 5
6 4 0 1 5
7 4 4 1 5
8 0 4 1 5
9 1 1 1 6
10 3 1 1 6
11 3 3 1 6
12 1 3 1 6
6 1
1 0 10
4 1 2 3 4
2 1 20   # top: outer square + inner square + hole point in the inner square
4 5 6 7 8
4 9 10 11 12
1 2 2 1
1 0 30
4 1 2 6 5
1 0 30
4 2 3 7 6
1 0 30
4 3 4 8 7
1 0 30
4 4 1 5 8
1
1 2 2 -5
2
1 2 2 0.5 7 0.25
2 1 1 0.5 8 -1
"""


def test_tetgen_poly_facets_holes_regions(tmp_path: Path) -> None:
    plc = hio.read(write(tmp_path, "box.poly", POLY_3D))
    assert plc.dim == 3 and plc.n_vertices == 12
    assert plc.info["index_base"] == 1
    assert np.array_equal(plc.vertex_markers, [5] * 8 + [6] * 4)
    top = plc.facets[1]
    assert [p.tolist() for p in top.polygons] == [[4, 5, 6, 7], [8, 9, 10, 11]]
    assert top.holes.tolist() == [[2.0, 2.0, 1.0]] and top.marker == 20
    assert [f.marker for f in plc.facets] == [10, 20, 30, 30, 30, 30]
    assert plc.holes.tolist() == [[2.0, 2.0, -5.0]]
    assert [(r.attribute, r.max_size) for r in plc.regions] == [(7.0, 0.25), (8.0, None)]


def test_tetgen_poly_out_of_range_index_names_line(tmp_path: Path) -> None:
    bad = POLY_3D.replace("4 1 2 6 5", "4 1 2 6 13")
    with pytest.raises(ParseError, match=r"box\.poly:23: facet 2 polygon 0: vertex index 13 out "
                                         r"of range \[1,12\]"):
        hio.read(write(tmp_path, "box.poly", bad))


def test_tetgen_poly_vertex_list_continues_on_following_lines(tmp_path: Path) -> None:
    # TetGen reads a polygon's vertex list across lines until it has the declared count
    split = POLY_3D.replace("4 9 10 11 12", "4 9 10\n  # a comment between\n11\n12")
    plc = hio.read(write(tmp_path, "box.poly", split))
    ref = hio.read(write(tmp_path, "ref.poly", POLY_3D))
    assert plc.same_model(ref), plc.differences(ref)
    assert plc.facets[1].polygons[1].tolist() == [8, 9, 10, 11]


def test_tetgen_poly_short_polygon_takes_the_next_line_as_tetgen_does(tmp_path: Path) -> None:
    # the short list "4 9 10 11" continues with the next line's first value, the facet hole
    # line "1 2 2 1", whose "1" becomes the fourth corner (vertex 0): then the hole point is
    # missing and the next facet line is read as the hole: TetGen's reading, and ours
    bad = POLY_3D.replace("4 9 10 11 12", "4 9 10 11")
    with pytest.raises(ParseError, match=r"box\.poly:\d+: "):
        hio.read(write(tmp_path, "box.poly", bad))
    # a list that runs off the end of the file names the polygon
    cut = POLY_3D[: POLY_3D.index("4 9 10 11 12")] + "4 9 10\n"
    with pytest.raises(ParseError, match=r"facet 1 polygon 1: expected 4 corners, found 2"):
        hio.read(write(tmp_path, "cut.poly", cut))


def test_smesh_vertex_list_continues_and_the_marker_follows_the_last_vertex(
        tmp_path: Path) -> None:
    write(tmp_path, "t.node", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n")
    smesh = "0 3 0 0\n4 1\n3 0 1\n2 7\n3 0\n1 3 7\n3\n0 2 3\n3 1 2 3 8\n0\n0\n"
    plc = hio.read(write(tmp_path, "t.smesh", smesh))
    assert [f.polygons[0].tolist() for f in plc.facets] == [[0, 1, 2], [0, 1, 3], [0, 2, 3],
                                                           [1, 2, 3]]
    assert [f.marker for f in plc.facets] == [7, 7, 0, 8]  # the third's marker is absent: 0


def test_tetgen_nonconsecutive_nodes(tmp_path: Path) -> None:
    bad = POLY_3D.replace("3 4 4 0 5", "4 4 4 0 5")
    with pytest.raises(ParseError, match="consecutive"):
        hio.read(write(tmp_path, "box.poly", bad))


def test_smesh_takes_nodes_from_sibling_node_file(tmp_path: Path) -> None:
    write(tmp_path, "t.node", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n")
    smesh = "0 3 0 0\n4 1\n3 0 1 2 7\n3 0 1 3 7\n3 0 2 3 7\n3 1 2 3 8\n0\n0\n"
    plc = hio.read(write(tmp_path, "t.smesh", smesh))
    assert plc.n_vertices == 4 and [f.marker for f in plc.facets] == [7, 7, 7, 8]
    assert plc.facets[3].polygons[0].tolist() == [1, 2, 3]


def test_smesh_missing_sibling_node_file(tmp_path: Path) -> None:
    with pytest.raises(ParseError, match=r"u\.node does not exist"):
        hio.read(write(tmp_path, "u.smesh", "0 3 0 0\n0 0\n"))


TRI_POLY = """# Triangle conventions: attributes, markers, holes, regional attributes
5 2 1 1
1 0 0 0.5 1
2 4 0 1.5 1
3 4 4 2.5 2
4 0 4 3.5 2
5 2 2 9 0
4 1
1 1 2 3
2 2 3 3
3 3 4 4
4 4 1 4
1
1 2 3
2
1 1 1 10 0.5
2 3 1 20 -1
"""


def test_triangle_poly_2d(tmp_path: Path) -> None:
    plc = hio.read(write(tmp_path, "sq.poly", TRI_POLY))
    assert plc.dim == 2 and plc.vertices.shape == (5, 2)
    assert plc.vertex_attributes.tolist() == [[0.5], [1.5], [2.5], [3.5], [9.0]]
    assert plc.vertex_markers.tolist() == [1, 1, 2, 2, 0]
    assert plc.segments.tolist() == [[0, 1], [1, 2], [2, 3], [3, 0]]
    assert plc.segment_markers.tolist() == [3, 3, 4, 4]
    assert plc.holes.tolist() == [[2.0, 3.0]]
    assert [(r.attribute, r.max_size) for r in plc.regions] == [(10.0, 0.5), (20.0, None)]


def test_triangle_poly_truncated(tmp_path: Path) -> None:
    with pytest.raises(ParseError, match="unexpected end of file while reading segment 2"):
        hio.read(write(tmp_path, "sq.poly", "\n".join(TRI_POLY.splitlines()[:10])))


def test_node_file_alone(tmp_path: Path) -> None:
    plc = hio.read(write(tmp_path, "p.node", "3 2 0 0\n0 0 0\n1 1 0\n2 0 1\n"))
    assert plc.dim == 2 and plc.n_vertices == 3 and len(plc.segments) == 0


# ----------------------------------------------------------------------------- OFF


def test_off_polygons_comments_and_header_counts(tmp_path: Path) -> None:
    text = "OFF 8 6 12\n# cube\n" + "".join(f"{x} {y} {z}\n" for x, y, z in CUBE_V)
    text += "".join(f"4 {a} {b} {c} {d} 255 0 0\n" for a, b, c, d in CUBE_QUADS)
    plc = hio.read(write(tmp_path, "c.off", text))
    assert plc.n_vertices == 8 and len(plc.facets) == 6
    assert plc.facets[0].polygons[0].tolist() == list(CUBE_QUADS[0])


def test_noff_ignores_normals(tmp_path: Path) -> None:
    text = "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n"
    plc = hio.read(write(tmp_path, "t.off", text))
    assert plc.vertices.tolist() == [[0, 0, 0], [1, 0, 0], [0, 1, 0]]


def test_off_bad_index_names_face_and_line(tmp_path: Path) -> None:
    text = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"
    with pytest.raises(ParseError, match=r"t\.off:6: face 0: vertex index 3 out of range"):
        hio.read(write(tmp_path, "t.off", text))


def test_off_binary_unsupported(tmp_path: Path) -> None:
    with pytest.raises(UnsupportedFormatError):
        hio.read(write(tmp_path, "b.off", "OFF BINARY\n"))


def test_off_bad_magic(tmp_path: Path) -> None:
    with pytest.raises(ParseError, match="not an OFF file"):
        hio.read(write(tmp_path, "b.off", "PLY\n3 1 0\n"))


# ----------------------------------------------------------------------------- STL


def binary_stl(tris: list[tuple], header: bytes = b"binary") -> bytes:
    out = header.ljust(80, b" ")[:80] + struct.pack("<I", len(tris))
    for t in tris:
        out += struct.pack("<12fH", 0, 0, 0, *[c for p in t for c in p], 0)
    return out


def test_binary_stl_with_solid_header_decided_by_size(tmp_path: Path) -> None:
    tris = [tuple(CUBE_V[i] for i in t) for t in CUBE_TRIS]
    p = tmp_path / "c.stl"
    p.write_bytes(binary_stl(tris, header=b"solid cube exported by a CAD tool"))
    plc = hio.read(p)
    assert plc.info["format"] == "stl-binary"
    assert plc.n_vertices == 8 and len(plc.facets) == 12  # welded by exact coordinates
    assert sorted(map(tuple, plc.vertices.tolist())) == sorted(map(tuple, map(list, CUBE_V)))


def test_ascii_stl_multi_solid_markers(tmp_path: Path) -> None:
    def solid(name: str, tris: list, shift: float) -> str:
        s = f"solid {name}\n"
        for t in tris:
            s += " facet normal 0 0 0\n  outer loop\n"
            s += "".join(f"   vertex {CUBE_V[i][0] + shift} {CUBE_V[i][1]} {CUBE_V[i][2]}\n"
                         for i in t)
            s += "  endloop\n endfacet\n"
        return s + f"endsolid {name}\n"

    p = write(tmp_path, "two.stl", solid("a", CUBE_TRIS, 0) + solid("b", CUBE_TRIS, 5))
    plc = hio.read(p)
    assert plc.info["format"] == "stl-ascii"
    assert plc.n_vertices == 16 and [f.marker for f in plc.facets] == [0] * 12 + [1] * 12


def test_ascii_stl_garbage_names_line(tmp_path: Path) -> None:
    text = "solid x\n facet normal 0 0 0\n  outer loop\n   vertex 0 0 zero\n"
    with pytest.raises(ParseError, match=r"x\.stl:4: 'zero' is not a number"):
        hio.read(write(tmp_path, "x.stl", text))


def test_stl_neither_binary_nor_ascii(tmp_path: Path) -> None:
    p = tmp_path / "x.stl"
    p.write_bytes(b"\x00\xff" * 60)
    with pytest.raises(ParseError, match="neither a binary STL"):
        hio.read(p)


# ----------------------------------------------------------------------------- OBJ


def test_obj_continuation_negative_indices_and_slashes(tmp_path: Path) -> None:
    text = ("# comment\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n"
            "g first\nf 1//1 2//1 \\\n 3//1 4//1\ng second\nf -4/1/1 -3/1/1 -1/1/1\n"
            "l 1 3\n")
    plc = hio.read(write(tmp_path, "q.obj", text))
    assert [f.polygons[0].tolist() for f in plc.facets] == [[0, 1, 2, 3], [0, 1, 3]]
    assert [f.marker for f in plc.facets] == [0, 1]
    assert plc.segments.tolist() == [[0, 2]]


def test_obj_index_out_of_range_names_line(tmp_path: Path) -> None:
    with pytest.raises(ParseError, match=r"q\.obj:3: f corner 2: vertex index 7 out of range"):
        hio.read(write(tmp_path, "q.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n"))


# ----------------------------------------------------------------------------- PLY, Medit


def ply_bytes(fmt: str, verts: list, faces: list) -> bytes:
    head = (f"ply\nformat {fmt} 1.0\nelement vertex {len(verts)}\nproperty double x\n"
            f"property double y\nproperty double z\nelement face {len(faces)}\n"
            "property list uchar int vertex_indices\nend_header\n").encode()
    if fmt == "ascii":
        body = "".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in verts)
        body += "".join(f"{len(f)} " + " ".join(map(str, f)) + "\n" for f in faces)
        return head + body.encode()
    e = "<" if fmt == "binary_little_endian" else ">"
    body = b"".join(struct.pack(e + "3d", *map(float, p)) for p in verts)
    body += b"".join(struct.pack(e + "B" + "i" * len(f), len(f), *f) for f in faces)
    return head + body


@pytest.mark.parametrize("fmt", ["ascii", "binary_little_endian", "binary_big_endian"])
def test_ply_all_encodings(tmp_path: Path, fmt: str) -> None:
    verts = [(x + 0.1, y * 3.0, z - 1e-300) for x, y, z in CUBE_V]
    p = tmp_path / "c.ply"
    p.write_bytes(ply_bytes(fmt, verts, CUBE_TRIS))
    plc = hio.read(p)
    assert plc.vertices.tolist() == [list(v) for v in verts]  # bit-exact
    assert [f.polygons[0].tolist() for f in plc.facets] == [list(t) for t in CUBE_TRIS]


def test_ply_garbage_is_parse_error(tmp_path: Path) -> None:
    p = tmp_path / "g.ply"
    p.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n")
    with pytest.raises(ParseError, match=r"g\.ply: PLY header declares 3 element lines"):
        hio.read(p)


def test_medit_triangles_and_quads_with_refs(tmp_path: Path) -> None:
    text = "MeshVersionFormatted 2\nDimension 3\nVertices\n8\n"
    text += "".join(f"{x} {y} {z} 0\n" for x, y, z in CUBE_V)
    text += "Quadrilaterals\n2\n" + "".join(f"{a + 1} {b + 1} {c + 1} {d + 1} 4\n"
                                             for a, b, c, d in CUBE_QUADS[:2])
    text += "Triangles\n8\n" + "".join(f"{a + 1} {b + 1} {c + 1} 9\n" for a, b, c in CUBE_TRIS[4:])
    text += "End\n"
    plc = hio.read(write(tmp_path, "c.mesh", text))
    polys = sorted(tuple(f.polygons[0].tolist()) for f in plc.facets)
    assert polys == sorted([tuple(q) for q in CUBE_QUADS[:2]] + [tuple(t) for t in CUBE_TRIS[4:]])
    assert sorted(f.marker for f in plc.facets) == [4, 4] + [9] * 8


def test_unknown_extension(tmp_path: Path) -> None:
    with pytest.raises(UnsupportedFormatError, match=r"no reader for extension '\.xyz'"):
        hio.read(write(tmp_path, "a.xyz", "1 2 3\n"))


def test_errors_are_input_errors() -> None:
    assert issubclass(ParseError, InputError) and issubclass(InputError, ValueError)


def test_ply_without_end_header_is_rejected_not_hung(tmp_path: Path) -> None:
    """meshio loops forever on a PLY header that never ends; we check the header first."""
    p = tmp_path / "t.ply"
    p.write_bytes(ply_bytes("binary_big_endian", CUBE_V, CUBE_TRIS)[:120])
    with pytest.raises(ParseError, match="no 'end_header'"):
        hio.read(p)


def test_ply_counts_larger_than_body(tmp_path: Path) -> None:
    p = tmp_path / "t.ply"
    p.write_bytes(ply_bytes("binary_little_endian", CUBE_V, CUBE_TRIS).replace(
        b"element vertex 8", b"element vertex 800000"))
    with pytest.raises(ParseError, match="declares at least"):
        hio.read(p)


# ----------------------------------------------------------------------------- welding, merging


def test_merge_duplicates_reports_the_map(tmp_path: Path) -> None:
    v = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.0), (-0.0, 1.0, 0.0),
         (1.0, 1.0, 0.0)]
    p = write(tmp_path, "w.off", off_text(v, [(0, 1, 2), (3, 5, 4)]))
    plc = hio.read(p, merge_duplicates=True)
    assert plc.info["vertex_map"].tolist() == [0, 1, 2, 1, 2, 3]
    assert [f.polygons[0].tolist() for f in plc.facets] == [[0, 1, 2], [1, 3, 2]]
    assert hio.read(p).n_vertices == 6  # without the option nothing is welded


def test_merge_coplanar_cube_gives_six_squares(tmp_path: Path) -> None:
    p = write(tmp_path, "c.off", off_text([tuple(map(float, c)) for c in CUBE_V], CUBE_TRIS))
    plc = hio.read(p, merge_coplanar=True)
    assert len(plc.facets) == 6
    assert all(sorted(f.polygons[0].tolist()) == sorted(q) for f, q in zip(plc.facets, CUBE_QUADS))
    assert plc.info["facet_faces"] == [[0, 1], [2, 3], [4, 5], [6, 7], [8, 9], [10, 11]]


def test_merge_coplanar_square_annulus_gets_a_hole_point(tmp_path: Path) -> None:
    """Figure 8's face: a square ring triangulated in 8 triangles merges into one facet with
    an outer loop, an inner loop, and a hole point strictly inside the inner square."""
    v, tris = square_ring()
    plc = hio.read(write(tmp_path, "ring.off", off_text(v, tris)), merge_coplanar=True)
    assert len(plc.facets) == 1
    f = plc.facets[0]
    assert sorted(f.polygons[0].tolist()) == [0, 1, 2, 3]
    assert sorted(f.polygons[1].tolist()) == [4, 5, 6, 7]
    (hx, hy, hz), = f.holes.tolist()
    assert 1 < hx < 3 and 1 < hy < 3 and hz == 0.0
    from harness.validate import validate

    assert validate(plc, angles=False).ok


def test_merge_coplanar_keeps_folds_and_bends(tmp_path: Path) -> None:
    # (0,1,2) and (0,1,3) are coplanar but on the same side of their edge: a fold, not merged;
    # (0,1,4) is not coplanar with them
    v = [(0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (1.0, 1.0, 0.0), (1.0, 2.0, 0.0), (1.0, -1.0, 0.5)]
    plc = hio.read(write(tmp_path, "f.off", off_text(v, [(0, 1, 2), (0, 1, 3), (0, 1, 4)])),
                   merge_coplanar=True)
    assert len(plc.facets) == 3  # the edge (0, 1) has 3 triangles: never merged across
    v2 = [(0.0, 0.0, 0.0), (2.0, 0.0, 0.0), (1.0, 1.0, 0.0), (1.0, 2.0, 0.0)]
    plc2 = hio.read(write(tmp_path, "g.off", off_text(v2, [(0, 1, 2), (0, 1, 3)])),
                    merge_coplanar=True)
    assert len(plc2.facets) == 2  # same-side fold


def test_merge_coplanar_needs_exact_coplanarity(tmp_path: Path) -> None:
    v = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (1.0, 1.0, 2.0**-50)]
    plc = hio.read(write(tmp_path, "n.off", off_text(v, [(0, 1, 2), (1, 3, 2)])),
                   merge_coplanar=True)
    assert len(plc.facets) == 2
    v[3] = (1.0, 1.0, 0.0)
    plc = hio.read(write(tmp_path, "n.off", off_text(v, [(0, 1, 2), (1, 3, 2)])),
                   merge_coplanar=True)
    assert len(plc.facets) == 1 and sorted(plc.facets[0].polygons[0].tolist()) == [0, 1, 2, 3]
