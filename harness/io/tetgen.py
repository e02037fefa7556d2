"""TetGen ``.node``/``.poly``/``.smesh`` and Triangle ``.node``/``.poly`` reading and writing.

Reads the PLC formats of TetGen (3D: facets made of several polygons, facet holes, volume holes,
regions with attribute and maximum volume, boundary markers) and Triangle (2D: vertices with
attributes and markers, segments with markers, holes, regional attributes with maximum area).
A ``.poly``/``.smesh`` whose node count is 0 takes its vertices from the ``.node`` file of the
same base name, as both programs do. Indices are 0- or 1-based, decided by the first vertex's
index; vertex indices must be consecutive. Every record is one line (extra trailing values are
ignored, as TetGen does), except a facet polygon's vertex list (``.poly``) or a facet's
(``.smesh``), which may continue on the following lines, as TetGen reads it: the list ends
after its declared number of vertices, and a ``.smesh`` facet's boundary marker is the value
after the last vertex on the same line (0 when absent). A short record, a bad number or an
out-of-range index is a :class:`ParseError` naming the file and line.

Also writes these formats (``write_poly``, ``write_smesh``, ``write_node``) for round trips and
the mesh files ``.node/.ele/.face`` (TetGen) and ``.node/.ele/.poly`` (Triangle), atomically,
and reads TetGen's mesh files back (``read_tetgen_mesh``: ``.node/.ele`` and ``.face``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from harness.errors import ParseError, WriteError
from harness.io._atomic import atomic_writer
from harness.io._text import Lines, read_text
from harness.mesh import Mesh
from harness.plc import PLC, Facet, Region

# ----------------------------------------------------------------------------- reading


class _Nodes:
    def __init__(self, vertices: np.ndarray, attrs: np.ndarray | None, markers: np.ndarray | None,
                 base: int, dim: int) -> None:
        self.vertices, self.attrs, self.markers, self.base, self.dim = (
            vertices, attrs, markers, base, dim)


def _read_nodes(lines: Lines, dims: tuple[int, ...]) -> _Nodes | None:
    """The node section; None if it declares 0 nodes (they are in a separate .node file)."""
    head = lines.next("node header")
    n = lines.count(head[0], "number of nodes")
    dim = lines.int(head[1], "dimension") if len(head) > 1 else 3
    if dim not in dims:
        raise lines.error(f"dimension {dim} not supported here (expected one of {dims})")
    nattr = lines.count(head[2], "number of attributes") if len(head) > 2 else 0
    nmark = lines.count(head[3], "number of boundary markers") if len(head) > 3 else 0
    if nmark > 1:
        raise lines.error(f"number of boundary markers must be 0 or 1, found {nmark}")
    if n == 0:
        return None
    verts = np.empty((n, dim))
    attrs = np.empty((n, nattr)) if nattr else None
    marks = np.zeros(n, dtype=np.int64) if nmark else None
    base = 0
    for i in range(n):
        toks = lines.next(f"node {i}")
        lines.need(toks, 1 + dim + nattr + nmark, f"node {i}")
        idx = lines.int(toks[0], f"node {i} index")
        if i == 0:
            if idx not in (0, 1):
                raise lines.error(f"first node index must be 0 or 1, found {idx}")
            base = idx
        elif idx != base + i:
            raise lines.error(f"node indices must be consecutive: expected {base + i}, found {idx}")
        for k in range(dim):
            verts[i, k] = lines.float(toks[1 + k], f"node {idx} coordinate {k}")
        for k in range(nattr):
            assert attrs is not None
            attrs[i, k] = lines.float(toks[1 + dim + k], f"node {idx} attribute {k}")
        if marks is not None:
            marks[i] = lines.int(toks[1 + dim + nattr], f"node {idx} marker")
    return _Nodes(verts, attrs, marks, base, dim)


def _index(lines: Lines, tok: str, nodes: _Nodes, what: str) -> int:
    v = lines.int(tok, what)
    n = len(nodes.vertices)
    if not nodes.base <= v < nodes.base + n:
        raise lines.error(f"{what}: vertex index {v} out of range "
                          f"[{nodes.base},{nodes.base + n - 1}]")
    return v - nodes.base


def _vertex_list(lines: Lines, toks: list[str], nodes: _Nodes, what: str) -> tuple[np.ndarray, list[str]]:
    """A vertex list ``n v1 ... vn`` starting at ``toks[0]``, continued on as many following
    lines as it needs (TetGen's reading); returns the vertex ids (0-based) and the tokens
    left on the line where the list ended."""
    nc = lines.count(toks[0], f"{what} number of corners")
    if nc == 0:
        raise lines.error(f"{what}: a polygon needs at least 1 corner")
    vals = toks[1:]
    out: list[int] = []
    while True:
        take = vals[: nc - len(out)]
        out += [_index(lines, t, nodes, what) for t in take]
        vals = vals[len(take):]
        if len(out) == nc:
            return np.asarray(out, dtype=np.int64), vals
        if lines.at_end():
            raise lines.error(f"{what}: expected {nc} corners, found {len(out)} before the "
                              "end of the file")
        vals = lines.next(f"{what} (continued vertex list)")


def _point(lines: Lines, toks: list[str], dim: int, what: str) -> list[float]:
    lines.need(toks, 1 + dim, what)
    return [lines.float(toks[1 + k], f"{what} coordinate {k}") for k in range(dim)]


def _read_holes(lines: Lines, dim: int, optional: bool) -> np.ndarray:
    if optional and lines.at_end():
        return np.zeros((0, dim))
    head = lines.next("hole list header")
    n = lines.count(head[0], "number of holes")
    out = np.empty((n, dim))
    for i in range(n):
        out[i] = _point(lines, lines.next(f"hole {i}"), dim, f"hole {i}")
    return out


def _read_regions(lines: Lines, dim: int) -> list[Region]:
    if lines.at_end():
        return []
    head = lines.next("region list header")
    n = lines.count(head[0], "number of regions")
    regions = []
    for i in range(n):
        toks = lines.next(f"region {i}")
        pt = _point(lines, toks, dim, f"region {i}")
        attr = lines.float(toks[1 + dim], f"region {i} attribute") if len(toks) > 1 + dim else 0.0
        mx: float | None = None
        if len(toks) > 2 + dim:
            mx = lines.float(toks[2 + dim], f"region {i} maximum size")
            if mx <= 0:  # TetGen/Triangle: a non-positive bound means "no bound"
                mx = None
        regions.append(Region(point=np.asarray(pt), attribute=attr, max_size=mx))
    return regions


def _sibling_nodes(path: Path, dims: tuple[int, ...], lines: Lines) -> _Nodes:
    node_path = path.with_suffix(".node")
    if not node_path.exists():
        raise lines.error(f"node count is 0 but {node_path.name} does not exist")
    nl = Lines(read_text(node_path), str(node_path))
    nodes = _read_nodes(nl, dims)
    if nodes is None:
        raise ParseError("a .node file must list its nodes (count is 0)", str(node_path), nl.line)
    return nodes


def _finish(nodes: _Nodes, path: Path, fmt: str, **kw: object) -> PLC:
    plc = PLC(dim=nodes.dim, vertices=nodes.vertices, vertex_markers=nodes.markers,
              vertex_attributes=nodes.attrs, name=path.stem, **kw)  # type: ignore[arg-type]
    plc.info.update({"path": str(path), "format": fmt, "index_base": nodes.base})
    return plc


def read_node(path: str | Path) -> PLC:
    """A ``.node`` file alone: a point set (2D or 3D by its header)."""
    path = Path(path)
    lines = Lines(read_text(path), str(path))
    nodes = _read_nodes(lines, (2, 3))
    if nodes is None:
        raise lines.error("a .node file must list its nodes (count is 0)")
    return _finish(nodes, path, "node")


def read_poly(path: str | Path) -> PLC:
    """A TetGen (3D) or Triangle (2D) ``.poly`` file; the node header's dimension decides."""
    path = Path(path)
    lines = Lines(read_text(path), str(path))
    nodes = _read_nodes(lines, (2, 3))
    if nodes is None:
        nodes = _sibling_nodes(path, (2, 3), lines)
    if nodes.dim == 2:
        return _read_triangle_rest(lines, nodes, path)
    head = lines.next("facet list header")
    nf = lines.count(head[0], "number of facets")
    fmark = lines.count(head[1], "facet boundary marker flag") if len(head) > 1 else 0
    facets: list[Facet] = []
    for f in range(nf):
        toks = lines.next(f"facet {f}")
        npoly = lines.count(toks[0], f"facet {f} number of polygons")
        nhole = lines.count(toks[1], f"facet {f} number of holes") if len(toks) > 1 else 0
        marker = lines.int(toks[2], f"facet {f} marker") if (fmark and len(toks) > 2) else 0
        polys = []
        for p in range(npoly):
            pt = lines.next(f"facet {f} polygon {p}")
            polys.append(_vertex_list(lines, pt, nodes, f"facet {f} polygon {p}")[0])
        holes = np.empty((nhole, 3))
        for h in range(nhole):
            holes[h] = _point(lines, lines.next(f"facet {f} hole {h}"), 3, f"facet {f} hole {h}")
        facets.append(Facet(polygons=polys, holes=holes, marker=marker))
    holes = _read_holes(lines, 3, optional=True)
    regions = _read_regions(lines, 3)
    return _finish(nodes, path, "poly", facets=facets, holes=holes, regions=regions)


def read_smesh(path: str | Path) -> PLC:
    """A TetGen ``.smesh`` file: one polygon per facet line, then holes and regions."""
    path = Path(path)
    lines = Lines(read_text(path), str(path))
    nodes = _read_nodes(lines, (3,))
    if nodes is None:
        nodes = _sibling_nodes(path, (3,), lines)
    head = lines.next("facet list header")
    nf = lines.count(head[0], "number of facets")
    fmark = lines.count(head[1], "facet boundary marker flag") if len(head) > 1 else 0
    facets = []
    for f in range(nf):
        toks = lines.next(f"facet {f}")
        poly, rest = _vertex_list(lines, toks, nodes, f"facet {f}")
        marker = lines.int(rest[0], f"facet {f} marker") if (fmark and rest) else 0
        facets.append(Facet(polygons=[poly], marker=marker))
    holes = _read_holes(lines, 3, optional=True)
    regions = _read_regions(lines, 3)
    return _finish(nodes, path, "smesh", facets=facets, holes=holes, regions=regions)


def _read_elements(path: Path, nodes: _Nodes, per: int, what: str,
                   count_cols: int) -> tuple[np.ndarray, np.ndarray | None]:
    """Rows of ``per`` vertex ids (``.ele``: tetrahedra, ``.face``: triangles) and the one
    extra column the header announces (``.ele``: attribute, ``.face``: marker), if any."""
    lines = Lines(read_text(path), str(path))
    head = lines.next(f"{what} header")
    n = lines.count(head[0], f"number of {what}s")
    if count_cols == 2:  # .ele: <n> <nodes per tet> <attributes>
        k = lines.int(head[1], "nodes per tetrahedron") if len(head) > 1 else per
        if k != per:
            raise lines.error(f"only linear tetrahedra ({per} nodes) are read, found {k}")
        nextra = lines.count(head[2], "number of attributes") if len(head) > 2 else 0
    else:  # .face: <n> <boundary marker flag>
        nextra = lines.count(head[1], "boundary marker flag") if len(head) > 1 else 0
    rows = np.empty((n, per), dtype=np.int64)
    extra = np.empty(n) if nextra else None
    for i in range(n):
        toks = lines.next(f"{what} {i}")
        lines.need(toks, 1 + per + nextra, f"{what} {i}")
        for k in range(per):
            rows[i, k] = _index(lines, toks[1 + k], nodes, f"{what} {i}")
        if extra is not None:
            extra[i] = lines.float(toks[1 + per], f"{what} {i} attribute/marker")
    return rows, extra


def _mesh_base(base: str | Path) -> Path:
    """``box.1`` from ``box.1``, ``box.1.node``, ``.ele``, ``.face`` or ``.poly``: a base name
    may hold dots (the iteration numbers of Triangle and TetGen), so only those extensions are
    removed."""
    base = Path(base)
    return base.with_suffix("") if base.suffix in (".node", ".ele", ".face", ".poly") else base


def _sibling(base: Path, suffix: str) -> Path:
    return base.with_name(base.name + suffix)


def read_tetgen_mesh(base: str | Path) -> Mesh:
    """A tetrahedral mesh from TetGen's ``base.node`` and ``base.ele`` (and ``base.face`` if it
    exists: boundary triangles, their markers as ``face_markers``); the ``.ele`` attribute
    column, if any, becomes ``cell_attributes``. Vertex order and cell orientation are kept as
    written. Raises :class:`ParseError` naming the file and line."""
    base = _mesh_base(base)
    node_path = _sibling(base, ".node")
    nl = Lines(read_text(node_path), str(node_path))
    nodes = _read_nodes(nl, (3,))
    if nodes is None:
        raise ParseError("a mesh .node file must list its nodes (count is 0)", str(node_path),
                         nl.line)
    cells, attrs = _read_elements(_sibling(base, ".ele"), nodes, 4, "tetrahedron", 2)
    faces = markers = None
    if _sibling(base, ".face").is_file():
        faces, fm = _read_elements(_sibling(base, ".face"), nodes, 3, "face", 1)
        markers = None if fm is None else fm.astype(np.int64)
    return Mesh(vertices=nodes.vertices, cells=cells, dim=3, faces=faces, face_markers=markers,
                cell_attributes=attrs, engine=f"file:{base}")


def _read_triangle_rest(lines: Lines, nodes: _Nodes, path: Path) -> PLC:
    """Triangle .poly after its vertices: segments, holes, optional regional attributes."""
    head = lines.next("segment list header")
    ns = lines.count(head[0], "number of segments")
    smark = lines.count(head[1], "segment boundary marker flag") if len(head) > 1 else 0
    segs = np.empty((ns, 2), dtype=np.int64)
    marks = np.zeros(ns, dtype=np.int64) if smark else None
    for s in range(ns):
        toks = lines.next(f"segment {s}")
        lines.need(toks, 3, f"segment {s}")
        segs[s, 0] = _index(lines, toks[1], nodes, f"segment {s}")
        segs[s, 1] = _index(lines, toks[2], nodes, f"segment {s}")
        if marks is not None and len(toks) > 3:
            marks[s] = lines.int(toks[3], f"segment {s} marker")
    # Triangle requires the hole section in a .poly; we accept its absence only at end of file.
    holes = _read_holes(lines, 2, optional=True)
    regions = _read_regions(lines, 2)
    return _finish(nodes, path, "poly", segments=segs, segment_markers=marks, holes=holes,
                   regions=regions)


# ----------------------------------------------------------------------------- writing


def _f(x: float) -> str:
    """Shortest decimal that reads back to exactly ``x`` (Python's repr is round-trip exact)."""
    return repr(float(x))


def _node_lines(vertices: np.ndarray, attrs: np.ndarray | None, markers: np.ndarray | None,
                base: int = 0) -> list[str]:
    n, dim = vertices.shape
    na = 0 if attrs is None else attrs.shape[1]
    nm = 1 if markers is not None else 0
    out = [f"{n} {dim} {na} {nm}"]
    for i in range(n):
        row = [str(i + base)] + [_f(x) for x in vertices[i]]
        if attrs is not None:
            row += [_f(x) for x in attrs[i]]
        if markers is not None:
            row.append(str(int(markers[i])))
        out.append(" ".join(row))
    return out


def _tail_lines(plc: PLC, base: int) -> list[str]:
    assert plc.holes is not None
    out = [f"{len(plc.holes)}"]
    out += [" ".join([str(i + base)] + [_f(x) for x in h]) for i, h in enumerate(plc.holes)]
    out.append(f"{len(plc.regions)}")
    for i, r in enumerate(plc.regions):
        mx = -1.0 if r.max_size is None else r.max_size
        out.append(" ".join([str(i + base)] + [_f(x) for x in r.point] + [_f(r.attribute), _f(mx)]))
    return out


def write_node(plc: PLC, path: str | Path) -> None:
    with atomic_writer(path) as fh:
        fh.write("\n".join(_node_lines(plc.vertices, plc.vertex_attributes,
                                       plc.vertex_markers)) + "\n")


def write_poly(plc: PLC, path: str | Path) -> None:
    """TetGen .poly (3D) or Triangle .poly (2D), 0-based, every number round-trip exact."""
    out = [f"# written by harness.io from {plc.name or 'a PLC'}"]
    out += _node_lines(plc.vertices, plc.vertex_attributes, plc.vertex_markers)
    if plc.dim == 2:
        sm = plc.segment_markers
        out.append(f"{len(plc.segments)} {1 if sm is not None else 0}")
        for i, (a, b) in enumerate(plc.segments):
            out.append(f"{i} {a} {b}" + (f" {int(sm[i])}" if sm is not None else ""))
    else:
        out.append(f"{len(plc.facets)} 1")
        for f in plc.facets:
            fh = np.asarray(f.holes).reshape(-1, 3)
            out.append(f"{len(f.polygons)} {len(fh)} {int(f.marker)}")
            for p in f.polygons:
                out.append(" ".join([str(len(p))] + [str(int(v)) for v in p]))
            out += [" ".join([str(i)] + [_f(x) for x in h]) for i, h in enumerate(fh)]
    out += _tail_lines(plc, 0)
    with atomic_writer(path) as fh_:
        fh_.write("\n".join(out) + "\n")


def write_smesh(plc: PLC, path: str | Path) -> None:
    """TetGen .smesh (3D, one polygon per facet, no facet holes)."""
    if plc.dim != 3:
        raise WriteError(f"{path}: .smesh holds 3D PLCs only (this one is {plc.dim}D)")
    out = _node_lines(plc.vertices, plc.vertex_attributes, plc.vertex_markers)
    out.append(f"{len(plc.facets)} 1")
    for i, f in enumerate(plc.facets):
        if len(f.polygons) != 1 or len(np.asarray(f.holes).reshape(-1, 3)):
            raise WriteError(f"{path}: facet {i} has {len(f.polygons)} polygons / holes; "
                             ".smesh holds one polygon per facet (write .poly instead)")
        p = f.polygons[0]
        out.append(" ".join([str(len(p))] + [str(int(v)) for v in p] + [str(int(f.marker))]))
    out += _tail_lines(plc, 0)
    with atomic_writer(path) as fh:
        fh.write("\n".join(out) + "\n")


def write_tetgen_mesh(mesh: Mesh, base: str | Path) -> list[Path]:
    """TetGen mesh files ``base.node``, ``base.ele`` and (if faces are known) ``base.face``.

    The boundary marker of each face is ``Mesh.face_markers`` (the input facet id); cell
    attributes go into ``.ele`` as one attribute column.
    """
    base = _mesh_base(base)
    written = []
    node_path = _sibling(base, ".node")
    with atomic_writer(node_path) as fh:
        fh.write("\n".join(_node_lines(mesh.vertices, None, None)) + "\n")
    written.append(node_path)
    k = mesh.dim + 1
    ca = mesh.cell_attributes
    ele_path = _sibling(base, ".ele")
    rows = [f"{len(mesh.cells)} {k} {1 if ca is not None else 0}"]
    for i, c in enumerate(mesh.cells):
        rows.append(" ".join([str(i)] + [str(int(v)) for v in c]
                             + ([_f(ca[i])] if ca is not None else [])))
    with atomic_writer(ele_path) as fh:
        fh.write("\n".join(rows) + "\n")
    written.append(ele_path)
    if mesh.dim == 3 and mesh.faces is not None:
        fm = mesh.face_markers
        rows = [f"{len(mesh.faces)} 1"]
        for i, t in enumerate(np.asarray(mesh.faces, dtype=np.int64)):
            rows.append(" ".join([str(i)] + [str(int(v)) for v in t]
                                 + [str(int(fm[i]) if fm is not None else 0)]))
        face_path = _sibling(base, ".face")
        with atomic_writer(face_path) as fh:
            fh.write("\n".join(rows) + "\n")
        written.append(face_path)
    if mesh.dim == 2:
        edges = mesh.edges if mesh.edges is not None else np.zeros((0, 2), dtype=np.int64)
        em = mesh.edge_markers
        rows = ["0 2 0 0", f"{len(edges)} 1"]
        for i, e in enumerate(np.asarray(edges, dtype=np.int64)):
            rows.append(f"{i} {int(e[0])} {int(e[1])} {int(em[i]) if em is not None else 0}")
        rows.append("0")
        poly_path = _sibling(base, ".poly")
        with atomic_writer(poly_path) as fh:
            fh.write("\n".join(rows) + "\n")
        written.append(poly_path)
    return written
