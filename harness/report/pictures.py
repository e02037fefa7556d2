"""Pictures of meshes for the HTML report (matplotlib, Agg backend, PNG files).

Owns: :func:`draw_mesh` -- a 2D mesh drawn edge by edge with the input segments over it and
the worst cells shaded; a tet mesh as a cut-away view (the tets on one side of a plane
through the middle of the mesh are removed, the faces bounding what remains are drawn shaded
by facing and coloured by the radius-edge ratio of their tet), so the interior is visible.
"""

from __future__ import annotations

import io
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection, PolyCollection

from harness.mesh import Mesh
from harness.plc import PLC
from harness.report.metrics import radius_edge

MAX_FACES_DRAWN = 40000


def _draw_2d(ax, mesh: Mesh, plc: PLC | None, title: str) -> None:
    V, T = mesh.vertices, mesh.cells
    q = radius_edge(mesh)
    polys = V[T]
    coll = PolyCollection(polys, array=np.minimum(q, 3.0), cmap="RdYlGn_r", edgecolors="none")
    coll.set_clim(0.5, 3.0)
    ax.add_collection(coll)
    edges = np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]])
    edges = np.unique(np.sort(edges, axis=1), axis=0)
    ax.add_collection(LineCollection(V[edges], colors="k", linewidths=0.3))
    if plc is not None and len(plc.segments):
        ax.add_collection(
            LineCollection(plc.vertices[plc.segments], colors="crimson", linewidths=1.2)
        )
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
    plt.colorbar(coll, ax=ax, fraction=0.04, label="radius-edge")


def _draw_cutaway(fig, mesh: Mesh, title: str) -> None:
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    V, C = mesh.vertices, mesh.cells
    ax = fig.add_subplot(111, projection="3d")
    cent = V[C].mean(axis=1)
    # Remove the tets whose centroid is beyond the middle plane x + y = median (a diagonal cut).
    s = cent[:, 0] + cent[:, 1]
    keep = s <= np.median(s) if len(s) else np.zeros(0, dtype=bool)
    K = C[keep]
    q = radius_edge(Mesh(V, K, dim=3))
    faces = np.concatenate([K[:, [1, 2, 3]], K[:, [0, 3, 2]], K[:, [0, 1, 3]], K[:, [0, 2, 1]]])
    owner = np.tile(np.arange(len(K)), 4)
    key = np.sort(faces, axis=1)
    _, inv, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    bnd = counts[inv.ravel()] == 1
    faces, owner = faces[bnd], owner[bnd]
    if len(faces) > MAX_FACES_DRAWN:
        pick = np.linspace(0, len(faces) - 1, MAX_FACES_DRAWN).astype(int)
        faces, owner = faces[pick], owner[pick]
    tri = V[faces]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    light = np.array([0.3, -0.5, 0.8])
    shade = 0.45 + 0.55 * np.abs(n @ (light / np.linalg.norm(light)))
    cmap = plt.get_cmap("RdYlGn_r")
    rgb = cmap(np.clip((np.minimum(q[owner], 3.0) - 0.5) / 2.5, 0, 1))[:, :3] * shade[:, None]
    coll = Poly3DCollection(tri, facecolors=rgb, edgecolors=(0, 0, 0, 0.35), linewidths=0.2)
    ax.add_collection3d(coll)
    lo, hi = V.min(axis=0), V.max(axis=0)
    ext = np.maximum(hi - lo, 0.05 * (hi - lo).max())  # keep flat parts visible
    ctr = (lo + hi) / 2
    for setter, c, e in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), ctr, ext):
        setter(c - e / 2, c + e / 2)
    ax.set_box_aspect(tuple(ext))
    ax.view_init(elev=24, azim=35)
    ax.set_axis_off()
    ax.set_title(title + "\ncut-away: tets with x + y beyond the median removed", fontsize=9)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0.5, 3.0))
    fig.colorbar(sm, ax=ax, fraction=0.03, label="radius-edge of tet")


def draw_mesh(mesh: Mesh, path: Any, plc: PLC | None = None, title: str = "") -> Any:
    """Write a PNG picture of ``mesh`` to ``path`` (a file name or a binary file object)."""
    fig = plt.figure(figsize=(5.2, 4.4), dpi=110)
    try:
        if len(mesh.cells) == 0:
            ax = fig.add_subplot(111)
            ax.text(0.5, 0.5, "empty mesh", ha="center", va="center")
            ax.set_axis_off()
        elif mesh.dim == 2:
            _draw_2d(fig.add_subplot(111), mesh, plc, title)
        else:
            _draw_cutaway(fig, mesh, title)
        fig.tight_layout()
        fig.savefig(path, format="png")
    finally:
        plt.close(fig)
    return path


def png_bytes(mesh: Mesh, plc: PLC | None = None, title: str = "") -> bytes:
    """The PNG picture of ``mesh`` as bytes (so a remote worker can ship it to the client)."""
    buf = io.BytesIO()
    draw_mesh(mesh, buf, plc, title)
    return buf.getvalue()
