"""Excuses verified, not taken: is a cell an engine left above a quality bound justified?

Owns: :func:`verify_exemptions` (used by :func:`harness.checks.check_quality`),
:func:`exemption_claims` (what the engine claims, read from ``mesh.info``) and
:class:`InputFeatures` (the input's features, the exact vertex-on-feature relation and the
feature pairs meeting at a small angle). Everything is decided from the input and the mesh
alone, exactly; the engine's labels (which segment a vertex is on) are never read.

It implements the rule stated in :mod:`harness.checks.quality` (the rule the quality check
enforces); in short: a small-angle excuse needs two cell vertices on two distinct, touching
input features meeting below the threshold, or a protected piece its circumcentre would
reach that is short against it (the terminator); a precision excuse a cell spanning at most
``PRECISION_ULPS`` ulps; a budget excuse ``complete=False``; size bounds have no excuse.

Cells are claimed exempt through ``mesh.info``: ``unrefined`` with ``unrefined_reason``
(reason names ``small_input_angle``, ``precision``, ``budget``), ``small_angle_cells`` (small
input angle), ``unimproved_cells`` / ``exempt_cells`` (no reason given: verified as a small
input angle).
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from fractions import Fraction
from itertools import combinations
from typing import Any

import numpy as np

from . import exact
from ._angles import AngleThreshold
from ._context import CheckContext
from ._filters import BoxIndex

__all__ = [
    "DEFAULT_SMALL_ANGLE",
    "PRECISION_ULPS",
    "Exemption",
    "InputFeatures",
    "exemption_claims",
    "verify_exemptions",
]

DEFAULT_SMALL_ANGLE = 60.0
PRECISION_ULPS = 16
SMALL_ANGLE = "small_input_angle"
PRECISION = "precision"
BUDGET = "budget"
UNSPECIFIED = "unspecified"


@dataclass
class Exemption:
    """The verdict on one claimed exemption."""

    cell: int
    reason: str
    justified: bool
    why: str
    evidence: dict[str, Any] = field(default_factory=dict)

    def to_witness(self) -> dict[str, Any]:
        return {"cell": self.cell, "reason": self.reason, "justified": self.justified,
                "why": self.why, **self.evidence}


def exemption_claims(info: dict[str, Any], m: int) -> dict[int, str]:
    """Cell id -> claimed reason, from ``mesh.info`` (ids outside 0..m-1 are ignored)."""
    claims: dict[int, str] = {}

    def ids(key: str) -> list[int]:
        v = info.get(key)
        if v is None:
            return []
        a = np.asarray(v, dtype=np.int64).ravel()
        return [int(i) for i in a if 0 <= i < m]

    for key in ("unimproved_cells", "exempt_cells"):
        for i in ids(key):
            claims.setdefault(i, UNSPECIFIED)
    for i in ids("small_angle_cells"):
        claims[i] = SMALL_ANGLE
    unref = info.get("unrefined")
    why = info.get("unrefined_reason")
    if unref is not None and why is not None:
        u = np.asarray(unref, dtype=np.int64).ravel()
        w = list(why) if not isinstance(why, str) else [why]
        if len(w) == len(u):
            for i, r in zip(u, w):
                if 0 <= i < m:
                    claims[int(i)] = str(r)
    elif unref is not None:
        for i in np.asarray(unref, dtype=np.int64).ravel():
            if 0 <= i < m:
                claims.setdefault(int(i), UNSPECIFIED)
    return claims


def _ints(row: Any) -> list[int]:
    return [int(x) for x in row]


def _sub(a: list[int], b: list[int]) -> list[int]:
    return [x - y for x, y in zip(a, b)]


def _dot(a: list[int], b: list[int]) -> int:
    return sum(x * y for x, y in zip(a, b))


def _cross(a: list[int], b: list[int]) -> list[int]:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


class InputFeatures:
    """The features of ``ctx.plc`` (edge pieces, facets) and the pairs of them meeting at an
    angle below ``theta``, all exact. Feature ids: 0..E-1 the edge pieces ``pieces[k]``
    (PLC vertex ids, sorted), E + f the facet f."""

    def __init__(self, ctx: CheckContext, theta: float) -> None:
        self.ctx = ctx
        self.theta = AngleThreshold(theta)
        geom = ctx.geom
        self.geom = geom
        self.P = geom.pts.ints  # PLC numerators (frame of the mesh, denominator D)
        pieces = sorted({(min(u, v), max(u, v)) for ch in geom.chains.values()
                         for u, v in zip(ch[:-1], ch[1:])})
        self.pieces = pieces
        self.E = len(pieces)
        self.facets = geom.facets if ctx.dim == 3 else []
        self.undecided = 0
        self.small: dict[frozenset[int], dict[str, Any]] = {}
        self._pieces: tuple[list[tuple[int, ...]], list[list[int]]] | None = None
        self._centres: dict[int, tuple[Fraction, ...] | None] = {}
        self._arrays: dict[str, Any] | None = None
        self._find_small_pairs()

    def name(self, fid: int) -> str:
        if fid < self.E:
            a, b = self.pieces[fid]
            return f"input edge ({a}, {b})"
        return f"facet {fid - self.E}"

    # ----------------------------------------------------------------- small angles

    def _below(self, c: int, D: int) -> bool:
        try:
            return self.theta.below(c, D)
        except ArithmeticError:
            self.undecided += 1
            return False  # an undecided angle justifies nothing

    def _add(self, a: int, b: int, kind: str, angle: float, **where: Any) -> None:
        key = frozenset((a, b))
        if key not in self.small:
            self.small[key] = {"kind": kind, "angle_deg": angle, **where}

    def _find_small_pairs(self) -> None:
        P = self.P
        incident: dict[int, list[int]] = defaultdict(list)
        for k, (a, b) in enumerate(self.pieces):
            incident[a].append(k)
            incident[b].append(k)

        def far(k: int, z: int) -> int:  # the other end of piece k
            a, b = self.pieces[k]
            return b if a == z else a

        # two edges at a shared vertex
        for z, ks in incident.items():
            pz = _ints(P[z])
            for k1, k2 in combinations(ks, 2):
                a = _sub(_ints(P[far(k1, z)]), pz)
                b = _sub(_ints(P[far(k2, z)]), pz)
                c, D = _dot(a, b), _dot(a, a) * _dot(b, b)
                if self._below(c, D):
                    self._add(k1, k2, "edge-edge", _degrees(c, D), vertex=z)
        if not self.facets:
            return
        V = self.geom.approx
        index = BoxIndex(V)
        side_of: dict[tuple[int, int], list[tuple[int, list[list[int]]]]] = defaultdict(list)
        # psi < theta for the edge-plane angle psi <=> the acute angle between the edge and
        # the normal exceeds 90 - theta (exactly: 90 - T is rational too)
        complement = AngleThreshold(90 - self.theta.T)
        for f in self.facets:
            fid = self.E + f.index
            n = list(f.normal)
            nn = _dot(n, n)
            # an edge and the facet at a shared vertex, the edge off the facet's plane
            on = {int(v) for v in f.verts} | {int(v) for v in f.members(P, V, index, V)}
            for z in on:
                pz = _ints(P[z])
                for k in incident.get(z, []):
                    a = _sub(_ints(P[far(k, z)]), pz)
                    s = _dot(n, a)
                    if s == 0:
                        continue  # in the facet's plane
                    # the edge-plane angle psi = 90 - (acute angle between edge and normal)
                    D = nn * _dot(a, a)
                    try:
                        cmp = complement.compare(abs(s), D)
                    except ArithmeticError:
                        self.undecided += 1
                        continue
                    if cmp > 0:
                        self._add(k, fid, "edge-facet", 90.0 - _degrees(abs(s), D), vertex=z)
            # which sides of each of its edges the facet lies on
            reg = f.region
            for ei, (lu, lv) in enumerate(reg.edges.tolist()):
                u, v = int(f.verts[lu]), int(f.verts[lv])
                d = _sub(_ints(P[v]), _ints(P[u]))
                q = [f.sigma * x for x in _cross(n, d)]  # points to the left of u->v
                sides = []
                for h, sgn in ((2 * ei, 1), (2 * ei + 1, -1)):
                    face = int(reg.cycle_face[reg.cycle_of[h]])
                    if face >= 0 and reg.face_in.get(face, False):
                        sides.append([sgn * x for x in q])
                if sides:
                    side_of[(min(u, v), max(u, v))].append((fid, sides))
        # two facets along a shared edge
        for e, lst in side_of.items():
            for (f1, s1), (f2, s2) in combinations(lst, 2):
                best = None
                for a in s1:
                    for b in s2:
                        c, D = _dot(a, b), _dot(a, a) * _dot(b, b)
                        if self._below(c, D):
                            ang = _degrees(c, D)
                            best = ang if best is None else min(best, ang)
                if best is not None:
                    self._add(f1, f2, "facet-facet", best, edge=list(e))

    # ----------------------------------------------------------------- membership

    def features_of(self, verts: np.ndarray) -> dict[int, frozenset[int]]:
        """Mesh vertex -> ids of the features its exact position lies on."""
        ctx = self.ctx
        verts = np.unique(np.asarray(verts, dtype=np.int64))
        out: dict[int, set[int]] = {int(v): set() for v in verts}
        if len(verts) == 0:
            return {}
        M, F = ctx.M.ints, ctx.floats
        V = self.geom.approx
        if self.E:
            pa = np.asarray([p[0] for p in self.pieces])
            pb = np.asarray([p[1] for p in self.pieces])
            lo, hi = np.minimum(V[pa], V[pb]), np.maximum(V[pa], V[pb])
            fv = F[verts]
            # boxes by monotone rounding (_filters, R1), then exact collinearity and order
            inbox = np.all((fv[:, None, :] >= lo[None]) & (fv[:, None, :] <= hi[None]), axis=2)
            for i, k in zip(*np.nonzero(inbox)):
                v = int(verts[i])
                a, b = self.pieces[int(k)]
                A = _ints(self.P[a])
                d = _sub(_ints(self.P[b]), A)
                w = _sub(_ints(M[v]), A)
                dim = len(d)
                if any(d[s] * w[t] != d[t] * w[s] for s in range(dim) for t in range(s + 1, dim)):
                    continue
                t = _dot(w, d)
                if 0 <= t <= _dot(d, d):
                    out[v].add(int(k))
        if self.facets:
            sub_index = BoxIndex(F[verts])
            for f in self.facets:
                for j in f.members(M[verts], F[verts], sub_index, V):
                    out[int(verts[j])].add(self.E + f.index)
        return {v: frozenset(s) for v, s in out.items()}

    # ----------------------------------------------------------------- the terminator

    def _protected(self) -> tuple[list[tuple[int, ...]], list[list[int]]]:
        """The protected pieces of the mesh (module docstring of :mod:`.quality`): rows of
        mesh vertex ids (subsegments, then 3D facet triangles) and, per piece, the mesh cells
        having it as an edge or face. Cached."""
        if self._pieces is not None:
            return self._pieces
        ctx = self.ctx
        small = set().union(*self.small) if self.small else set()
        small_edges = {self.pieces[k] for k in small if k < self.E}
        rows: list[tuple[int, ...]] = []
        if small_edges:
            pm = ctx.plc_to_mesh
            chains = self.geom.chains
            for i, j, mc, why in ctx.segment_covers().values():
                if why or len(mc) < 2:
                    continue  # not covered: the conformity check reports it
                key = (min(i, j), max(i, j))
                ch = list(chains.get(key, list(key)))
                if ch[0] != i:
                    ch.reverse()
                pos = 0
                for u, v in zip(mc[:-1], mc[1:]):
                    piece = (min(ch[pos], ch[pos + 1]), max(ch[pos], ch[pos + 1]))
                    if piece in small_edges:
                        rows.append((min(u, v), max(u, v)))
                    if pos + 2 < len(ch) and v == int(pm[ch[pos + 1]]):
                        pos += 1
        rows = sorted(set(rows))
        topo = ctx.topology
        cells = ctx.cells
        incident: list[list[int]] = []
        if ctx.dim == 2:
            ids = topo.facet_ids(np.asarray(rows, dtype=np.int64).reshape(-1, 2))
            incident = [[int(c) for c in topo.facet_cells[f] if c >= 0] if f >= 0 else []
                        for f in ids]
        elif rows:
            n = ctx.n
            want = {u * n + v: r for r, (u, v) in enumerate(rows)}
            keys = np.asarray(sorted(want), dtype=np.int64)
            incident = [[] for _ in rows]
            for a in range(4):
                for b in range(a + 1, 4):
                    lo = np.minimum(cells[:, a], cells[:, b])
                    hi = np.maximum(cells[:, a], cells[:, b])
                    key = lo * n + hi
                    for c in np.nonzero(np.isin(key, keys))[0]:
                        incident[want[int(key[c])]].append(int(c))
        small_facets = sorted(k - self.E for k in small if k >= self.E)
        if small_facets:
            ft = ctx.facet_triangles()
            for f in small_facets:
                for t in ft[f]["triangles"]:
                    rows.append(tuple(int(x) for x in topo.facets[t]))
                    incident.append([int(c) for c in topo.facet_cells[t] if c >= 0])
        self._pieces = (rows, incident)
        return self._pieces

    def _centre(self, cell: int) -> tuple[Fraction, ...] | None:
        c = self._centres.get(cell)
        if c is None and cell not in self._centres:
            P = [[int(x) for x in self.ctx.M.ints[v]] for v in self.ctx.cells[cell]]
            c = (exact.circumcenter2d(*P) if self.ctx.dim == 2 else exact.circumcenter3d(*P))
            self._centres[cell] = c
        return c

    def _piece_arrays(self) -> dict[str, Any]:
        """The protected pieces as arrays for the float filter (cached)."""
        if self._arrays is not None:
            return self._arrays
        ctx = self.ctx
        rows, incident = self._protected()
        n = len(rows)
        R = np.full((n, 3), -1, dtype=np.int64)
        for r, row in enumerate(rows):
            R[r, :len(row)] = row
        k = np.asarray([len(row) for row in rows], dtype=np.int64)
        M = ctx.M.ints
        D2 = Fraction(ctx.D) ** 2
        # squared length (subsegment) or longest squared edge (triangle), exact then rounded
        l2 = []
        for row in rows:
            P = [[int(x) for x in M[v]] for v in row]
            l2.append(max(exact.dot(exact.sub(u, w), exact.sub(u, w))
                          for u, w in combinations(P, 2)))
        l2f = np.asarray([float(Fraction(x) / D2) for x in l2], dtype=np.float64)
        inc_r = np.asarray([r for r, cs in enumerate(incident) for _ in cs], dtype=np.int64)
        inc_c = np.asarray([c for cs in incident for c in cs], dtype=np.int64)
        out = {"R": R, "k": k, "l2": l2, "l2f": l2f, "inc_r": inc_r, "inc_c": inc_c}
        self._arrays = out
        return out

    def terminator(self, cell: int) -> dict[str, Any] | None:
        """Evidence that the cell is excused by the terminator, or None (exact)."""
        from .delaunay import circumballs

        ctx = self.ctx
        rows, incident = self._protected()
        if not rows:
            return None
        c = self._centre(cell)
        if c is None:
            return None
        M = ctx.M.ints
        vs = [[int(x) for x in M[v]] for v in ctx.cells[cell]]
        s2 = min(exact.dot(exact.sub(a, b), exact.sub(a, b)) for a, b in combinations(vs, 2))
        # Float filter (proven margin, it only skips pieces; every decision below is exact):
        # - short: 9 l^2 < 16 s^2 (subsegment) or R < s, which needs (longest edge)^2 < 4 s^2
        #   (triangle), on the exact squares rounded once, with a relative margin of 2^-30;
        # - reach: circumballs() bounds the error of every float centre and radius by rerr
        #   (so the exact centre c is within 2 rerr of the float one); a point of a short
        #   piece's diametral ball is within 2 R < 2 s of each of its vertices (for a
        #   subsegment 3 l / 4 < s gives l / 2 < s); the float distances err by a few units
        #   of 2^-53 of the magnitudes, covered by the 2^-40 slack.
        A = self._piece_arrays()
        centre, radius, rerr, _ = circumballs(ctx)
        F = ctx.floats
        ck = centre[cell]
        s2f = float(Fraction(s2) / Fraction(ctx.D) ** 2)
        s_f = s2f ** 0.5
        slack = 2.0**-40 * (ctx.maxabs + float(np.abs(ck).max()) + s_f) + 2 * rerr[cell]
        grow = 1 + 2.0**-30
        k = A["k"]
        short = np.where(k == 2, 9 * A["l2f"] < 16 * s2f * grow, A["l2f"] < 4 * s2f * grow)
        Rv = A["R"]
        dist = np.linalg.norm(F[np.maximum(Rv, 0)] - ck, axis=2)
        dist[Rv < 0] = 0.0
        reach = dist.max(axis=1) <= 2.0 * s_f * grow + slack
        ic = A["inc_c"]
        if len(ic):
            near = np.linalg.norm(centre[ic] - ck, axis=1) <= radius[ic] + rerr[ic] + slack
            hit = np.zeros(len(rows), dtype=bool)
            hit[A["inc_r"][near]] = True
            reach |= hit
        for r in np.nonzero(short & reach)[0]:
            row = rows[int(r)]
            P = [[int(x) for x in M[v]] for v in row]
            if len(row) == 2:
                if not 9 * A["l2"][r] < 16 * s2:
                    continue
                inside = exact.dot(exact.sub(c, P[0]), exact.sub(c, P[1])) <= 0
            else:
                x = exact.triangle_circumcenter3d(*P)
                if x is None:
                    continue
                R2 = exact.dot(exact.sub(P[0], x), exact.sub(P[0], x))
                if not R2 < s2:
                    continue
                inside = exact.dot(exact.sub(c, x), exact.sub(c, x)) <= R2
            how = "in its diametral ball"
            if not inside and incident[r]:
                inside = True
                for t in incident[r]:
                    o = self._centre(t)
                    q = [int(x) for x in M[ctx.cells[t][0]]]
                    if o is None or not (exact.dot(exact.sub(c, o), exact.sub(c, o))
                                         < exact.dot(exact.sub(q, o), exact.sub(q, o))):
                        inside = False
                        break
                how = "inside the circumball of every cell around it"
            if inside:
                kind = "subsegment" if len(row) == 2 else "facet triangle"
                return {"terminator": f"the circumcentre reaches the protected {kind} "
                        f"{list(row)} ({how}), short against the cell's shortest edge",
                        "piece": list(row)}
        return None

    def justify(self, cell_vertices: list[int],
                feats: dict[int, frozenset[int]]) -> dict[str, Any] | None:
        """Evidence that the cell meets the small-angle rule, or None."""
        for u, w in combinations(cell_vertices, 2):
            fu, fw = feats[u], feats[w]
            for a in fu - fw:
                for b in fw - fu:
                    hit = self.small.get(frozenset((a, b)))
                    if hit is not None:
                        return {"u": u, "w": w, "feature_u": self.name(a),
                                "feature_w": self.name(b), **hit}
        return None


def _degrees(c: int | Fraction, D: int | Fraction) -> float:
    """The angle with cosine c / sqrt(D), in degrees (a float, for reports only)."""
    c, D = Fraction(c), Fraction(D)
    x = (1.0 if c >= 0 else -1.0) * float(c * c / D) ** 0.5 if D else 1.0
    return float(np.degrees(np.arccos(np.clip(x, -1.0, 1.0))))


def _precision_ok(ctx: CheckContext, cell: np.ndarray) -> tuple[bool, dict[str, Any]]:
    """The precision rule: the cell spans at most PRECISION_ULPS ulps of its largest
    coordinate magnitude in every coordinate (exact, in frame numerators)."""
    P = ctx.M.ints[cell]
    mag = max(abs(int(x)) for x in P.ravel())
    if mag == 0:
        return False, {"span_ulps": None}
    # ulp of mag / D (a normal double): 2^(floor(log2(mag / D)) - 52), in frame units
    e = mag.bit_length() - 1  # 2^e <= mag < 2^(e+1)
    ulp_num = Fraction(2) ** (e - 52)
    spans = [max(int(x) for x in P[:, k]) - min(int(x) for x in P[:, k])
             for k in range(P.shape[1])]
    worst = max(Fraction(s) / ulp_num for s in spans)
    return worst <= PRECISION_ULPS, {"span_ulps": float(worst)}


def verify_exemptions(
    ctx: CheckContext, claims: dict[int, str], over: np.ndarray, oversize: np.ndarray,
    small_angle: float | None = None,
) -> list[Exemption]:
    """The verdict on each claimed exemption of a cell that is over a bound.

    ``over``: mask of cells over the radius-edge (or minimum angle) bound; ``oversize``:
    over the size bound. Claimed cells within every bound need no excuse and are not
    returned. See the module docstring for the rule.
    """
    info = ctx.mesh.info or {}
    theta = float(small_angle if small_angle is not None
                  else info.get("small_angle", DEFAULT_SMALL_ANGLE))
    todo = [(k, r) for k, r in sorted(claims.items()) if over[k] or oversize[k]]
    out: list[Exemption] = []
    need_angle = [k for k, r in todo if not oversize[k] and r in (SMALL_ANGLE, UNSPECIFIED)]
    feats: InputFeatures | None = None
    members: dict[int, frozenset[int]] = {}
    if need_angle and ctx.plc is not None:
        feats = ctx.cache.get(("input_features", theta))
        if feats is None:
            feats = InputFeatures(ctx, theta)
            ctx.cache[("input_features", theta)] = feats
        members = feats.features_of(ctx.cells[need_angle].ravel())
    complete = info.get("complete")
    for k, reason in todo:
        vs = [int(v) for v in ctx.cells[k]]
        if oversize[k]:
            out.append(Exemption(k, reason, False, "size bounds are never excused"))
        elif reason in (SMALL_ANGLE, UNSPECIFIED):
            if feats is None:
                out.append(Exemption(k, reason, False,
                                     "no input given to verify a small input angle against"))
                continue
            ev = feats.justify(vs, members)
            if ev is None:
                ev = feats.terminator(k)
            if ev is None:
                fs = {v: sorted(feats.name(f) for f in members[v]) for v in vs}
                out.append(Exemption(k, reason, False,
                                     f"no two vertices on input features meeting below "
                                     f"{theta:g} degrees", {"vertex_features": fs}))
            else:
                out.append(Exemption(k, reason, True, "small input angle", ev))
        elif reason == PRECISION:
            ok, ev = _precision_ok(ctx, ctx.cells[k])
            out.append(Exemption(k, reason, ok, f"the cell spans {ev['span_ulps']:.3g} ulps"
                                 if ev["span_ulps"] is not None else "zero coordinates", ev))
        elif reason == BUDGET:
            if complete is False:
                out.append(Exemption(k, reason, True, "the run stopped on its budget"))
            else:
                out.append(Exemption(k, reason, False,
                                     f"left by the budget, but the engine says complete="
                                     f"{complete!r}"))
        else:
            out.append(Exemption(k, reason, False, f"unknown reason {reason!r}"))
    return out
