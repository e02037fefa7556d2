"""The paper's Figure 8 input (the unit cube with a square pyramid removed from its top face)
meshed by incremesh.mesh3d: conforming only (``max_radius_edge=None``: the refinement that
conformity and the facets' own meshes need), final at radius-edge 1.1 (at 2.0 the conforming
mesh already meets the bound), and radius-edge 2.0 with max volume 0.002. Writes
``figure8.png`` beside this script: the boundary triangles of each mesh, seen from above the
pit, coloured by facet, with the counts in the titles.

Usage: python reports/figures/figure8.py [OUT.png]
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import incremesh
import matplotlib.pyplot as plt
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from harness.generators.families3d import cube_minus_pyramid


def _panel(ax, r: incremesh.Mesh3DResult, title: str) -> None:
    V, T, F = r.vertices, r.triangles, r.triangle_facet
    colours = plt.cm.tab10(F % 10)
    ax.add_collection3d(Poly3DCollection(V[T], facecolors=colours, edgecolors="k",
                                         linewidths=0.3, alpha=0.9))
    ax.set_xlim(0, 1), ax.set_ylim(0, 1), ax.set_zlim(0, 1)
    ax.view_init(elev=35, azim=-60)
    ax.set_box_aspect((1, 1, 1))
    ax.set_axis_off()
    ax.set_title(f"{title}\n{len(V)} vertices, {len(r.tetrahedra)} tetrahedra, "
                 f"{len(T)} facet triangles", fontsize=9)


def main() -> None:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).with_name("figure8.png")
    plc = cube_minus_pyramid()
    conforming = incremesh.mesh3d(plc, max_radius_edge=None, max_facet_radius_edge=None)
    final = incremesh.mesh3d(plc, max_radius_edge=1.1)
    sized = incremesh.mesh3d(plc, max_radius_edge=2.0, max_volume=0.002)
    fig = plt.figure(figsize=(13, 4.8))
    _panel(fig.add_subplot(1, 3, 1, projection="3d"), conforming,
           "conforming (max_radius_edge=None)")
    _panel(fig.add_subplot(1, 3, 2, projection="3d"), final, "final (max_radius_edge=1.1)")
    _panel(fig.add_subplot(1, 3, 3, projection="3d"), sized,
           "max_radius_edge=2.0, max_volume=0.002")
    fig.suptitle("Figure 8's input: the unit cube minus a square pyramid (incremesh.mesh3d)",
                 y=0.99)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
