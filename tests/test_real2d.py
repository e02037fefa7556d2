"""Our real-world 2D inputs (``harness.generators.real2d``, ``corpus/real/ours__*.poly``).

Each input is tested for what its docstring promises: it is a valid PSLG (exact validation),
the domain it bounds has the area its loops give (two independent exact computations: the
arrangement's cells by :func:`pslg_domain_area` and the signed shoelace sum of the loops the
generator built), it carries the features it claims (holes, regions with attributes and area
bounds, open polylines, free vertices, small input angles), the committed files are what the
generator writes, and our mesher meshes each one completely within every region's area bound.
"""

from __future__ import annotations

import math
from collections import Counter
from fractions import Fraction
from pathlib import Path

import incremesh
import numpy as np
import pytest

import harness.io as hio
from harness.generators import real2d
from harness.generators.families2d import pslg_domain_area
from harness.validate import validate

ROOT = Path(__file__).resolve().parent.parent
CASES = {c.stem: c for c in real2d.catalogue()}


def _degrees(plc) -> Counter:
    deg: Counter = Counter()
    for a, b in plc.segments:
        deg[int(a)] += 1
        deg[int(b)] += 1
    return deg


def _smallest_input_angle(plc) -> float:
    """Smallest angle (degrees, floats: a measure) between two segments at a shared vertex."""
    at: dict[int, list[int]] = {}
    for a, b in plc.segments:
        at.setdefault(int(a), []).append(int(b))
        at.setdefault(int(b), []).append(int(a))
    best = 180.0
    v = plc.vertices
    for z, ws in at.items():
        for i in range(len(ws)):
            for j in range(i + 1, len(ws)):
                d1, d2 = v[ws[i]] - v[z], v[ws[j]] - v[z]
                c = d1 @ d2 / (np.linalg.norm(d1) * np.linalg.norm(d2))
                best = min(best, math.degrees(math.acos(max(-1.0, min(1.0, c)))))
    return best


@pytest.mark.parametrize("stem", sorted(CASES))
def test_valid_pslg_with_the_area_of_its_loops(stem: str) -> None:
    c = CASES[stem]
    plc = c.build()
    validate(plc)  # raises the named error if anything crosses, repeats or degenerates
    assert pslg_domain_area(plc) == c.area() > 0


@pytest.mark.parametrize("stem", sorted(CASES))
def test_committed_file_is_what_the_generator_writes(stem: str, tmp_path: Path) -> None:
    (path,) = [p for p in real2d.write_real(tmp_path) if p.stem == stem]
    committed = ROOT / "corpus" / "real" / f"{stem}.poly"
    assert committed.read_bytes() == path.read_bytes()
    back = hio.read(committed)
    assert np.array_equal(back.vertices, CASES[stem].build().vertices)


def test_every_input_has_a_manifest_row() -> None:
    text = (ROOT / "corpus" / "MANIFEST.tsv").read_text()
    for stem in CASES:
        assert f"\n{stem}.poly\t2\t" in text, stem


def test_the_features_each_input_promises() -> None:
    gear = CASES["ours__gear"].build()
    assert len(gear.holes) == 7 and len(gear.regions) == 1
    letter = CASES["ours__letter_R"].build()
    assert len(letter.holes) == 1 and _smallest_input_angle(letter) < 60.0
    m = CASES["ours__map"].build()
    deg = _degrees(m)
    assert len(m.holes) == 3
    assert sum(1 for i in range(m.n_vertices) if deg[i] == 0) == 4  # towns
    assert sum(1 for d in deg.values() if d == 1) == 1  # the river's spring
    assert len(m.regions) == 5 and all(r.max_size for r in m.regions)
    xs = CASES["ours__cross_section"].build()
    assert _smallest_input_angle(xs) < 3.0
    assert len(xs.regions) == 7
    assert len({r.attribute for r in xs.regions}) == 7 and all(r.max_size for r in xs.regions)
    cp = CASES["ours__composite"].build()
    deg = _degrees(cp)
    assert len(cp.holes) == 1 and sum(1 for d in deg.values() if d == 1) == 2  # the crack
    assert len({r.attribute for r in cp.regions}) == 3 and all(r.max_size for r in cp.regions)


def _exact_area2(v: np.ndarray, t: np.ndarray) -> Fraction:
    a, b, c = (tuple(Fraction(float(x)) for x in v[i]) for i in t)
    return abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))


@pytest.mark.parametrize("stem", sorted(CASES))
def test_ours_meshes_it_within_every_regions_area_bound(stem: str) -> None:
    plc = CASES[stem].build()
    regions = [[*r.point, r.attribute, r.max_size or -1.0] for r in plc.regions]
    r = incremesh.mesh2d(
        plc.vertices, plc.segments, holes=plc.holes if len(plc.holes) else None,
        regions=regions or None, min_angle=25.0, max_steiner=200_000, time_limit=60,
    )  # fmt: skip
    assert r.complete, r.stop_reason
    assert {int(x) for x in r.unrefined_reason} <= {1}
    for k, tri in enumerate(r.triangles):
        lab = int(r.triangle_region[k])
        bound = plc.regions[lab - 1].max_size if lab > 0 else None
        if bound is not None:
            assert _exact_area2(r.vertices, tri) <= 2 * Fraction(bound), (stem, k)
    # the mesh covers the domain: the triangles' areas sum to the domain's (up to rounding of
    # the output coordinates of segment vertices)
    total = sum(_exact_area2(r.vertices, t) for t in r.triangles) / 2
    assert abs(float(total - CASES[stem].area())) <= 1e-9 * float(CASES[stem].area())
