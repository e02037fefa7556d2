"""Real-world 2D inputs of our own making: the PSLGs of ``corpus/real/ours__*.poly``.

Owns: five inputs shaped like what users of a 2D mesher bring, each exercising the features
of a planar straight-line graph together, and the writer of their files and manifest rows.

- ``ours__gear``: a spur gear (trapezoidal teeth on a root circle), a bore with a keyway and
  six lightening holes (hole points), one region;
- ``ours__letter_R``: the outline of a capital R in font units: a bowl of circular arcs, a
  counter (a hole), a diagonal leg meeting the bowl;
- ``ours__map``: a coastline with lakes (holes), an island inside a lake, offshore islands,
  a river (an open polyline ending on the coast) and towns (free vertices); land, islands
  and the lake island are regions with attributes and area bounds;
- ``ours__cross_section``: a layered geological cross-section: a 3 m thin layer across a
  1000 m section, a wedge pinching out at about 2.9 degrees, a weathered wedge meeting the
  surface at about 1.9 degrees, a lens with sharp tips; every layer a region with its own
  attribute and area bound;
- ``ours__composite``: a composite plate: fibres of two materials (regions with their own
  attribute and area bound), a half fibre on the plate's edge, a void (a hole) and a crack
  (an open segment).

Every coordinate is rounded to a dyadic grid before the PSLG is built (like
:mod:`harness.generators.families2d`), so each file is exactly what its coordinates say.
The pseudo-random coastline uses :class:`random.Random` with a fixed seed (its sequence is
stable across Python versions); loops are star-shaped about a centre with radii bounded away
from their neighbours', which makes them simple and disjoint by construction (and
:func:`harness.validate.validate` confirms it exactly, see ``tests/test_real2d.py``).
Loops follow the families' convention: outer boundaries counterclockwise, holes clockwise.

These inputs are ours (MIT, like the rest of the repository). Regenerate with
``python -m harness.generators.real2d [--out corpus/real]``; the output is byte-identical.
"""

from __future__ import annotations

import argparse
import math
import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np

from harness.generators.families2d import Point2, PSLGBuilder, round_dyadic, shoelace
from harness.plc import PLC, Region

DEFAULT_OUT = Path("corpus") / "real"


@dataclass
class RealCase:
    """One input: its file stem, builder, exact domain area and manifest reason."""

    stem: str
    build: Callable[[], PLC]
    area: Callable[[], Fraction]  # the domain's area from the loops (shoelace), exactly
    reason: str


def _pt(x: float, y: float, bits: int) -> Point2:
    return (round_dyadic(x, bits), round_dyadic(y, bits))


def _arc(cx: float, cy: float, r: float, a0: float, a1: float, n: int, bits: int) -> list[Point2]:
    """n + 1 points on the circle from angle a0 to a1 (radians, either direction), rounded."""
    return [
        _pt(cx + r * math.cos(a0 + (a1 - a0) * k / n), cy + r * math.sin(a0 + (a1 - a0) * k / n),
            bits)
        for k in range(n + 1)
    ]  # fmt: skip


def _circle(cx: float, cy: float, r: float, n: int, bits: int, *, clockwise: bool) -> list[Point2]:
    pts = _arc(cx, cy, r, 0.0, 2.0 * math.pi, n, bits)[:-1]
    return pts[::-1] if clockwise else pts


def _region(b: PSLGBuilder, p: Point2, attribute: float, max_area: float | None) -> None:
    b.regions.append(
        Region(point=np.array([float(p[0]), float(p[1])]), attribute=attribute, max_size=max_area)
    )


def _area(*loops: Sequence[Point2]) -> Fraction:
    """Signed shoelace sum: counterclockwise loops add, clockwise (hole) loops subtract."""
    return sum((shoelace(lp) for lp in loops), Fraction(0))


# --------------------------------------------------------------------------- the gear

GEAR_BITS = 12  # millimetres on a 2^-12 mm grid


def _gear_loops() -> tuple[list[Point2], list[Point2], list[list[Point2]]]:
    """(outline ccw, bore with keyway cw, lightening holes cw)."""
    teeth, r_root, r_tip = 20, 17.5, 22.0
    pitch = 2 * math.pi / teeth
    outline: list[Point2] = []
    for k in range(teeth):
        a = k * pitch
        # root arc (3 points), flank up, tip (2 points), flank down
        for f in (0.0, 0.12, 0.24):
            outline.append(_pt(r_root * math.cos(a + f * pitch), r_root * math.sin(a + f * pitch),
                               GEAR_BITS))  # fmt: skip
        for f, r in ((0.36, r_tip), (0.64, r_tip), (0.76, r_root)):
            outline.append(_pt(r * math.cos(a + f * pitch), r * math.sin(a + f * pitch), GEAR_BITS))
        outline.append(
            _pt(r_root * math.cos(a + 0.88 * pitch), r_root * math.sin(a + 0.88 * pitch), GEAR_BITS)
        )
    # bore of radius 5 with a 2 mm keyway at +x, 1.5 mm deep; listed clockwise
    r_b, half_w = 5.0, 1.0
    a_key = math.asin(half_w / r_b)
    bore = _arc(0.0, 0.0, r_b, a_key, 2 * math.pi - a_key, 30, GEAR_BITS)
    x_key = r_b * math.cos(a_key)
    bore += [_pt(x_key + 1.5, -half_w, GEAR_BITS), _pt(x_key + 1.5, half_w, GEAR_BITS)]
    bore = bore[::-1]
    holes = [
        _circle(11.0 * math.cos(a), 11.0 * math.sin(a), 3.0, 20, GEAR_BITS, clockwise=True)
        for a in (2 * math.pi * k / 6 + math.pi / 6 for k in range(6))
    ]
    return outline, bore, holes


def gear() -> PLC:
    outline, bore, holes = _gear_loops()
    b = PSLGBuilder()
    b.loop(outline, marker=1)
    b.loop(bore, marker=2)
    b.hole((0, 0))
    for k, h in enumerate(holes):
        b.loop(h, marker=3)
        a = 2 * math.pi * k / 6 + math.pi / 6
        b.hole(_pt(11.0 * math.cos(a), 11.0 * math.sin(a), GEAR_BITS))
    _region(b, _pt(0.0, 15.0, GEAR_BITS), 1.0, None)
    return b.build("ours__gear")


def gear_area() -> Fraction:
    outline, bore, holes = _gear_loops()
    return _area(outline, bore, *holes)


# --------------------------------------------------------------------------- the letter R

R_BITS = 4  # font units on a 1/16 grid


def _letter_r_loops() -> tuple[list[Point2], list[Point2]]:
    """(outline ccw, counter cw) of a capital R, 700 units high."""
    cx, cy, r_out, r_in = 400.0, 520.0, 180.0, 80.0
    a_leg = math.radians(-72.0)  # where the leg's right edge meets the bowl
    outline = [_pt(100, 0, R_BITS), _pt(220, 0, R_BITS), _pt(220, 340, R_BITS),
               _pt(330, 340, R_BITS), _pt(520, 0, R_BITS), _pt(660, 0, R_BITS)]  # fmt: skip
    outline += _arc(cx, cy, r_out, a_leg, math.pi / 2, 24, R_BITS)  # to the top (400, 700)
    outline.append(_pt(100, 700, R_BITS))
    counter = [_pt(220, 440, R_BITS), _pt(400, 440, R_BITS)]
    counter += _arc(cx, cy, r_in, -math.pi / 2, math.pi / 2, 16, R_BITS)[1:-1]
    counter += [_pt(400, 600, R_BITS), _pt(220, 600, R_BITS)]
    return outline, counter[::-1]


def letter_r() -> PLC:
    outline, counter = _letter_r_loops()
    b = PSLGBuilder()
    b.loop(outline, marker=1)
    b.loop(counter, marker=2)
    b.hole(_pt(300, 520, R_BITS))
    return b.build("ours__letter_R")


def letter_r_area() -> Fraction:
    return _area(*_letter_r_loops())


# --------------------------------------------------------------------------- the map

MAP_BITS = 10  # kilometres on a 2^-10 km grid


def _star(
    rng: random.Random, cx: float, cy: float, r: float, wobble: float, n: int, *, clockwise: bool
) -> list[Point2]:
    """A star-shaped loop about (cx, cy): radius r (1 + noise), |noise| <= wobble, n points."""
    modes = [(k, rng.uniform(-1.0, 1.0), rng.uniform(0.0, 2 * math.pi)) for k in range(2, 9)]
    norm = sum(abs(a) / k for k, a, _ in modes)
    pts = []
    for i in range(n):
        t = 2 * math.pi * i / n
        noise = sum(a / k * math.sin(k * t + ph) for k, a, ph in modes) / norm * wobble
        noise += rng.uniform(-0.15, 0.15) * wobble  # the jagged part of a coastline
        rr = r * (1.0 + max(-wobble, min(wobble, noise)))
        pts.append(_pt(cx + rr * math.cos(t), cy + rr * math.sin(t), MAP_BITS))
    return pts[::-1] if clockwise else pts


def _map_parts() -> dict[str, list[list[Point2]]]:
    rng = random.Random(20261213)
    coast = _star(rng, 0.0, 0.0, 100.0, 0.2, 180, clockwise=False)  # radii in [80, 120]
    lakes = [(-30.0, 20.0, 18.0), (35.0, -25.0, 12.0), (10.0, 50.0, 9.0)]  # centre, radius
    lake_loops = [_star(rng, x, y, r, 0.25, 48, clockwise=True) for x, y, r in lakes]
    lake_island = [_star(rng, -30.0, 20.0, 6.0, 0.2, 20, clockwise=False)]  # in the first lake
    offshore = [_star(rng, 150.0 * math.cos(a), 150.0 * math.sin(a), r, 0.25, 24, clockwise=False)
                for a, r in ((0.3, 12.0), (2.2, 8.0), (4.0, 15.0))]  # fmt: skip
    return {"coast": [coast], "lakes": lake_loops, "lake_island": lake_island,
            "offshore": offshore}  # fmt: skip


def map_with_lakes() -> PLC:
    parts = _map_parts()
    coast = parts["coast"][0]
    b = PSLGBuilder()
    b.loop(coast, marker=1)
    for lp in parts["lakes"]:
        b.loop(lp, marker=2)
    for lp in parts["lake_island"] + parts["offshore"]:
        b.loop(lp, marker=3)
    for x, y, _ in ((-30.0 + 10.0, 20.0, 0), (35.0, -25.0, 0), (10.0, 50.0, 0)):
        b.hole(_pt(x, y, MAP_BITS))  # inside each lake, outside the lake island
    # a river from the coast (vertex 0, at angle 0) inland, ending at a spring
    river = [coast[0]] + [
        _pt(x, y, MAP_BITS)
        for x, y in ((65.0, 4.0), (52.0, -3.0), (44.0, 5.0), (30.0, 2.0), (22.0, 8.0))
    ]
    for p, q in zip(river, river[1:]):
        b.segment(p, q, marker=4)
    for x, y in ((-60.0, -40.0), (0.0, -60.0), (60.0, 40.0), (-10.0, 5.0)):  # towns
        b.vertex(_pt(x, y, MAP_BITS))
    _region(b, _pt(-60.0, 0.0, MAP_BITS), 1.0, 40.0)  # mainland
    _region(b, _pt(-30.0, 20.0, MAP_BITS), 3.0, 2.0)  # the island in the first lake
    for a, r in ((0.3, 12.0), (2.2, 8.0), (4.0, 15.0)):
        _region(b, _pt(150.0 * math.cos(a), 150.0 * math.sin(a), MAP_BITS), 2.0, 10.0)
    return b.build("ours__map")


def map_area() -> Fraction:
    p = _map_parts()
    return _area(*p["coast"], *p["lakes"], *p["lake_island"], *p["offshore"])


# --------------------------------------------------------------------------- the cross-section

XS_BITS = 8  # metres on a 1/256 m grid


def _xs_lens() -> list[Point2]:
    """A lens centred at (750, -100), 160 m long, 12 m thick, counterclockwise."""
    n, a, h = 16, 80.0, 6.0
    lower = [(750.0 + a * t, -100.0 - h * (1 - t * t)) for t in (-1 + 2 * k / n for k in range(n))]
    upper = [(750.0 - a * t, -100.0 + h * (1 - t * t)) for t in (-1 + 2 * k / n for k in range(n))]
    return [_pt(x, y, XS_BITS) for x, y in lower + upper]


def cross_section() -> PLC:
    """The section [0, 1000] x [-300, 0] with its interfaces (see the module docstring).

    Interfaces (y in metres, downwards negative): E from (0, -10) up to the surface at
    (300, 0) (about 1.9 degrees); A: y = -40 - x/50; B: y = A - 3 (the thin layer); D from
    (0, -120) through P = (600, -150) to (1000, -170); C: y = -150 from x = 0 to P (the
    pinch-out at P, about 2.9 degrees); the lens between B and D.
    """
    b = PSLGBuilder()
    left = [0, -10, -40, -43, -120, -150, -300]  # left edge, top down
    right = [0, -60, -63, -170, -300]
    for y0, y1 in zip(left, left[1:]):
        b.segment((0, y0), (0, y1), marker=1)
    for y0, y1 in zip(right, right[1:]):
        b.segment((1000, y0), (1000, y1), marker=1)
    b.segment((0, -300), (1000, -300), marker=1)
    b.segment((0, 0), (300, 0), marker=2)  # the surface, split where E reaches it
    b.segment((300, 0), (1000, 0), marker=2)
    b.segment((0, -10), (300, 0), marker=3)  # E
    b.segment((0, -40), (1000, -60), marker=3)  # A
    b.segment((0, -43), (1000, -63), marker=3)  # B
    b.segment((0, -120), (600, -150), marker=3)  # D, left of P
    b.segment((600, -150), (1000, -170), marker=3)  # D, right of P
    b.segment((0, -150), (600, -150), marker=3)  # C
    b.loop(_xs_lens(), marker=4)
    layers = [  # (a point inside, attribute, max area m^2)
        ((100, -1), 1.0, 200.0),  # weathered wedge above E
        ((500, -10), 2.0, 800.0),  # between the surface/E and A
        ((500, -51.5), 3.0, 20.0),  # the thin layer between A and B
        ((200, -90), 4.0, 800.0),  # between B and D (and around the lens)
        ((100, -133), 5.0, 100.0),  # the pinching wedge between D and C
        ((500, -250), 6.0, 1500.0),  # below C and D
        ((750, -100), 7.0, 40.0),  # the lens
    ]
    for p, attr, mx in layers:
        _region(b, (Fraction(p[0]), Fraction(p[1])), attr, mx)
    return b.build("ours__cross_section")


def cross_section_area() -> Fraction:
    return Fraction(1000 * 300)  # the lens and the layers partition the section


# --------------------------------------------------------------------------- the composite

CP_BITS = 12


def _composite_parts() -> tuple[list[Point2], list[tuple[float, float, float, float]]]:
    """(plate outline ccw, fibres (x, y, radius, material)); fibres at the edge are cut."""
    fibres = [(20.0, 15.0, 6.0, 1.0), (42.0, 30.0, 8.0, 2.0), (70.0, 18.0, 5.0, 1.0),
              (80.0, 42.0, 7.0, 2.0), (25.0, 45.0, 5.0, 1.0)]  # fmt: skip
    return [_pt(0, 0, CP_BITS), _pt(100, 0, CP_BITS), _pt(100, 60, CP_BITS),
            _pt(0, 60, CP_BITS)], fibres  # fmt: skip


def composite() -> PLC:
    outline, fibres = _composite_parts()
    b = PSLGBuilder()
    # the bottom edge carries a half fibre at x = 50 (a semicircle on the edge)
    half = _arc(50.0, 0.0, 4.0, math.pi, 0.0, 12, CP_BITS)  # from (46, 0) over to (54, 0)
    for p, q in zip(half, half[1:]):
        b.segment(p, q, marker=2)
    for p, q in ((outline[0], half[0]), (half[0], half[-1]), (half[-1], outline[1])):
        b.segment(p, q, marker=1)
    for p, q in ((outline[1], outline[2]), (outline[2], outline[3]), (outline[3], outline[0])):
        b.segment(p, q, marker=1)
    for x, y, r, _ in fibres:
        b.loop(_circle(x, y, r, 24, CP_BITS, clockwise=False), marker=2)
    b.loop(_circle(60.0, 48.0, 3.0, 16, CP_BITS, clockwise=True), marker=3)  # the void
    b.hole(_pt(60.0, 48.0, CP_BITS))
    b.segment(_pt(30.0, 30.0, CP_BITS), _pt(33.0, 31.0, CP_BITS), marker=4)  # a crack
    _region(b, _pt(5.0, 55.0, CP_BITS), 0.0, 12.0)  # matrix
    for x, y, _, mat in fibres:
        _region(b, _pt(x, y, CP_BITS), mat, 1.0 if mat == 1.0 else 2.0)
    _region(b, _pt(50.0, 2.0, CP_BITS), 1.0, 0.5)  # the half fibre
    return b.build("ours__composite")


def composite_area() -> Fraction:
    outline, _ = _composite_parts()
    void = _circle(60.0, 48.0, 3.0, 16, CP_BITS, clockwise=True)
    return _area(outline, void)  # fibres and the half fibre are regions of the plate


# --------------------------------------------------------------------------- catalogue


def catalogue() -> list[RealCase]:
    return [
        RealCase("ours__gear", gear, gear_area,
                 "ours: spur gear, 20 teeth, bore with keyway, 6 lightening holes"),
        RealCase("ours__letter_R", letter_r, letter_r_area,
                 "ours: letter R outline, arcs, a counter (hole), the leg meeting the bowl"),
        RealCase("ours__map", map_with_lakes, map_area,
                 "ours: coastline, 3 lakes (holes), an island in a lake, 3 offshore islands, "
                 "a river (open polyline), towns (free vertices), regions with area bounds"),
        RealCase("ours__cross_section", cross_section, cross_section_area,
                 "ours: layered section, a 3 m layer over 1000 m, wedges of about 2.9 and "
                 "1.9 degrees, a lens; 7 regions with attributes and their own area bounds"),
        RealCase("ours__composite", composite, composite_area,
                 "ours: plate with fibres of 2 materials (regions, own area bounds), a half "
                 "fibre on the edge, a void (hole), a crack (open segment)"),
    ]  # fmt: skip


def write_real(out: str | Path = DEFAULT_OUT) -> list[Path]:
    """Write every input of :func:`catalogue` as ``out/<stem>.poly``; returns the paths."""
    from harness.generators.writeout import write_plc_file

    out = Path(out)
    return [write_plc_file(c.build(), out / f"{c.stem}.poly") for c in catalogue()]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m harness.generators.real2d",
        description="write our real-world 2D inputs (corpus/real/ours__*.poly)",
    )
    ap.add_argument("--out", default=str(DEFAULT_OUT), help=f"output folder ({DEFAULT_OUT})")
    ns = ap.parse_args(argv)
    for p in write_real(ns.out):
        print(f"wrote {p}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
