"""leadercells.measure.finger_measure: fingers, spikes and lobes by length, width and cells on
planted shapes, invariance under rotation and translation, the thresholds, tip speeds and tracks."""

from __future__ import annotations

import numpy as np
import pytest
from testkit.fingers import length, noisy_circle, polar

from leadercells.geometry import alpha_shape_loops, outward_normals
from leadercells.measure import finger_measure as fm
from leadercells.measure import front


def finger_disc(k, L=100.0, W=60.0, R=250.0, step=5.0, phase=0.0):
    """Counter-clockwise outline: a circle of radius R with k rectangular fingers, each L um long
    beyond the chord across its base and W um wide, at angles phase + 2 pi j / k."""
    half = np.arcsin(W / 2 / R)
    pts = []
    for j in range(k):
        th, nxt = phase + 2 * np.pi * j / k, phase + 2 * np.pi * (j + 1) / k
        u = np.array([np.cos(th), np.sin(th)])
        b1 = R * np.array([np.cos(th - half), np.sin(th - half)])
        b2 = R * np.array([np.cos(th + half), np.sin(th + half)])
        for p, q in ((b1, b1 + L * u), (b1 + L * u, b2 + L * u), (b2 + L * u, b2)):
            n = max(1, int(np.ceil(np.hypot(*(q - p)) / step)))
            pts += [p + (q - p) * f for f in np.arange(n) / n]
        a0, a1 = th + half, nxt - half
        n = max(1, int(np.ceil(R * (a1 - a0) / step)))
        pts += [R * np.array([np.cos(a), np.sin(a)]) for a in a0 + (a1 - a0) * np.arange(n) / n]
    return np.array(pts)


def kinds(prots):
    return sorted(p["kind"] for p in prots)


def rigid(xy, phi, shift):
    c, s = np.cos(phi), np.sin(phi)
    return xy @ np.array([[c, -s], [s, c]]).T + np.asarray(shift)


def lobed_disc(R=250.0, c=230.0, rho=110.0, n=2880):
    """The union of a disc of radius R and a disc of radius rho centred at (c, 0): a broad lobe
    with two concave feet, the outline r(theta) = max(R, the small circle's outer crossing)."""
    def r(th):
        s = np.sin(th)
        reach = c * np.cos(th) + np.sqrt(np.clip(rho ** 2 - (c * s) ** 2, 0.0, None))
        return np.where((np.abs(s) <= rho / c) & (np.cos(th) > 0), np.maximum(R, reach), R)
    return polar(r, n=n)


@pytest.mark.parametrize("k", [1, 2, 3, 5, 8])
@pytest.mark.parametrize("L, W", [(100.0, 60.0), (60.0, 45.0), (200.0, 45.0)])
def test_a_disc_with_k_fingers_has_k_fingers_of_their_length_and_width(k, L, W):
    prots = fm.protrusions(finger_disc(k, L, W, phase=0.3))
    assert kinds(prots) == ["finger"] * k
    for p in prots:
        assert p["L"] == pytest.approx(L, rel=0.10)
        assert p["W"] == pytest.approx(W, rel=0.10)
        assert p["N"] >= fm.MIN_CELLS


def test_fingers_of_cells_on_a_lattice_hold_their_cells():
    """A sheet of cells on a triangular lattice (18 um): a disc of radius 200 um with 4 fingers
    110 um long and 72 um wide, its border the alpha shape at 30 um (as the simulator's). Four
    fingers, L and W within a lattice spacing of the planted ones, each holding the cells of its
    rectangle to within a lattice spacing of the disc's edge."""
    a, R, L, W = 18.0, 200.0, 110.0, 72.0
    i, j = np.meshgrid(np.arange(-30, 31), np.arange(-30, 31))
    lat = a * np.stack([(i + 0.5 * j).ravel(), (j * np.sqrt(3) / 2).ravel()], axis=1)
    lat += 0.3                                              # off the symmetry lines
    keep = np.hypot(*lat.T) <= R
    rect = []
    for th in np.pi / 4 + np.pi / 2 * np.arange(4):
        u, v = np.array([np.cos(th), np.sin(th)]), np.array([-np.sin(th), np.cos(th)])
        along, across = lat @ u, lat @ v
        rect.append((np.abs(across) <= W / 2) & (along > 0) & (along <= np.sqrt(R**2 - (W / 2)**2) + L))
    keep |= np.any(rect, axis=0)
    xy = lat[keep]
    loops, _ = alpha_shape_loops(xy, 30.0)
    order = loops[0]
    on = np.zeros(len(xy), bool)
    on[order] = True
    prots = fm.protrusions(xy[order], xy[~on], d=20.0)
    assert kinds(prots) == ["finger"] * 4
    for p in prots:
        assert abs(p["L"] - L) < a and abs(p["W"] - W) < a
        # its cells: at least those of its rectangle a lattice spacing beyond the disc's edge, at
        # most those beyond a spacing inside it
        axes = np.pi / 4 + np.pi / 2 * np.arange(4)
        j = int(np.argmin(np.hypot(np.cos(axes) - p["tip"][0] / np.hypot(*p["tip"]),
                                   np.sin(axes) - p["tip"][1] / np.hypot(*p["tip"]))))
        along = xy @ np.array([np.cos(axes[j]), np.sin(axes[j])])
        own = rect[j][keep]
        assert int((own & (along > R + a)).sum()) <= p["N"] <= int((own & (along > R - a)).sum())


def test_a_one_cell_spike_is_a_spike_not_a_finger():
    loop = noisy_circle(250.0, 90)
    loop[10] *= 290.0 / 250.0                               # one border cell 40 um proud
    prots = fm.protrusions(loop, noisy_circle(200.0, 60), d=20.0)
    assert kinds(prots) == ["spike"]
    assert prots[0]["N"] == 1 and prots[0]["L"] == pytest.approx(40.0, abs=4.0)
    assert prots[0]["W"] < 40.0


def test_a_broad_bump_and_a_polygon_corner_are_lobes():
    prots = fm.protrusions(lobed_disc())
    assert kinds(prots) == ["lobe"]
    assert prots[0]["W"] > prots[0]["L"] >= 40.0
    # a regular hexagon: six 120-degree corners, each wider at half its height than it is tall
    ang = 2 * np.pi * np.arange(6) / 6
    v = 250.0 * np.stack([np.cos(ang), np.sin(ang)], axis=1)
    hexagon = np.concatenate([v[i] + np.outer(np.arange(20) / 20, v[(i + 1) % 6] - v[i])
                              for i in range(6)])
    assert kinds(fm.protrusions(hexagon)) == ["lobe"] * 6


def test_a_finger_on_a_lobe_is_measured_from_the_lobes_flank():
    """A finger 80 um long and 50 um wide standing on the top of a broad lobe (``lobed_disc``,
    90 um beyond the disc): one finger, its length from the chord across its own base on the lobe,
    not from the lobe's feet (which would give about 170 um)."""
    lobe = np.roll(lobed_disc(), 1440, axis=0)               # the lobe mid-array
    w, L = 50.0, 80.0
    inside = (np.abs(lobe[:, 1]) < w / 2) & (lobe[:, 0] > 0)
    cut = np.flatnonzero(inside)
    before, after = lobe[: cut[0]], lobe[cut[-1] + 1:]
    x0, x1 = before[-1, 0], after[0, 0]
    top = max(x0, x1) + L
    sides = np.concatenate([
        np.column_stack([np.linspace(x0, top, 20, endpoint=False), np.full(20, before[-1, 1])]),
        np.column_stack([np.full(10, top), np.linspace(before[-1, 1], after[0, 1], 10, endpoint=False)]),
        np.column_stack([np.linspace(top, x1, 20, endpoint=False), np.full(20, after[0, 1])])])
    loop = np.concatenate([before, sides, after])
    prots = fm.protrusions(loop)
    fingers = [p for p in prots if p["kind"] == "finger"]
    assert len(fingers) == 1
    assert fingers[0]["L"] == pytest.approx(L, rel=0.10)
    assert fingers[0]["W"] == pytest.approx(w, rel=0.10)


@pytest.mark.parametrize("noise", [3.0, 5.0])
def test_a_noisy_disc_has_no_protrusion(noise):
    for seed in range(20):
        assert fm.protrusions(noisy_circle(250.0, 90, noise, seed), noisy_circle(200.0, 60)) == [], seed


def test_rotating_or_translating_a_sheet_changes_nothing():
    # between the fingers the disc dips (by 5 %): troughs there, not anywhere along a flat arc
    loop = finger_disc(3, 100.0, 60.0, phase=0.2)
    th = np.arctan2(loop[:, 1], loop[:, 0])
    loop *= (1 - 0.05 * np.sin(1.5 * (th - 0.2)) ** 2)[:, None]
    loop = np.concatenate([loop[:100], loop[100:101] * 1.2, loop[101:]])      # and a spike
    inner = noisy_circle(150.0, 50)
    ref = fm.protrusions(loop, inner)
    assert kinds(ref) == ["finger"] * 3 + ["spike"]
    for phi, shift in [(0.7, (0.0, 0.0)), (2.1, (1234.5, -987.0)), (0.0, (333.0, 17.0))]:
        got = fm.protrusions(rigid(loop, phi, shift), rigid(inner, phi, shift))
        for p, q in zip(sorted(ref, key=length), sorted(got, key=length), strict=True):
            assert (p["kind"], p["N"]) == (q["kind"], q["N"])
            assert p["L"] == pytest.approx(q["L"], abs=0.5) and p["W"] == pytest.approx(q["W"], abs=0.5)
    rr = front.roughness(loop)
    moved = front.roughness(rigid(loop, 1.3, (50.0, 80.0)))
    assert moved["w"] == pytest.approx(rr["w"], rel=1e-9) and moved["mode"] == rr["mode"]


def test_classify_thresholds():
    d = 20.0
    assert fm.classify(40.0, 40.0, 5, d) == "finger"
    assert fm.classify(39.9, 39.0, 5, d) == "spike"         # too short
    assert fm.classify(60.0, 39.9, 9, d) == "spike"         # too narrow
    assert fm.classify(60.0, 45.0, 4, d) == "spike"         # too few cells
    assert fm.classify(60.0, 60.1, 9, d) == "lobe"          # wider than long


def test_tip_speed_against_the_front_and_leaders_at_the_tips():
    loop = finger_disc(2, 100.0, 60.0, step=10.0)
    v = 10.0 * outward_normals(loop)                      # every loop cell 10 um/h outward
    leader = np.zeros(len(loop), bool)
    prots = fm.protrusions(loop, leader=leader, loop_v=v)
    tips = [p["tip_vertex"] for p in prots]
    for p in prots:
        v[p["tip_vertex"]] = 40.0 * p["direction"]        # the tip cells 40 um/h along the finger
    leader[tips[0]] = True
    prots = fm.protrusions(loop, leader=leader, loop_v=v)
    assert [p["tip_vertex"] for p in prots] == tips
    for p in prots:
        assert p["tip_speed"] == pytest.approx(40.0)
        assert p["front_speed"] == pytest.approx(np.mean(np.einsum("ij,ij->i", v, outward_normals(loop))))
    assert [p["leader_at_tip"] for p in prots] == [True, False]
    per = fm.frame_fingers(prots, loop)
    assert per["fingers"] == 2 and per["leader_tip_pct"] == 50.0
    assert per["tip_speed_ratio"] == pytest.approx(40.0 / prots[0]["front_speed"])
    area = abs(0.5 * np.sum(loop[:, 0] * np.roll(loop[:, 1], -1) - np.roll(loop[:, 0], -1) * loop[:, 1]))
    assert per["fingers_per_mm"] == pytest.approx(2 / (2 * np.sqrt(np.pi * area) / 1000))
    assert per["finger_L"] == pytest.approx(100.0, rel=0.1)


def test_tracks_follow_tips_and_end_when_they_vanish():
    frames = [(0.5 * i, np.array([[100.0 + 2 * i, 0.0]] + ([[0.0, 200.0 + 3 * i]] if i < 4 else [])))
              for i in range(10)]
    frames.append((5.0, np.zeros((0, 2))))
    tracks = fm.track_tips(frames, radius=40.0)
    assert sorted(t["frames"] for t in tracks) == [4, 10]
    assert sorted(t["lifetime"] for t in tracks) == [2.0, 5.0]
    # a tip that jumps farther than the radius starts a new track
    assert len(fm.track_tips([(0.0, [[0.0, 0.0]]), (0.5, [[50.0, 0.0]])], 40.0)) == 2


def test_a_finger_on_the_flat_side_of_an_elongated_sheet_is_found():
    """An ellipse 640 x 440 um with a finger 60 um long and 45 um wide on its flat side (r = 220
    um, where the sheet's equal-area circle, r = 265 um, would stand 45 um above the finger's
    base): the front's own circle there is what the finger must stand d above."""
    th = np.linspace(0, 2 * np.pi, 1200, endpoint=False) - np.pi / 2      # start at the bottom
    ell = np.column_stack([320.0 * np.cos(th), 220.0 * np.sin(th)])
    w, L = 45.0, 60.0
    cut = np.flatnonzero((np.abs(ell[:, 0]) < w / 2) & (ell[:, 1] > 0))
    before, after = ell[: cut[0]], ell[cut[-1] + 1:]
    top = max(before[-1, 1], after[0, 1]) + L
    sides = np.concatenate([
        np.column_stack([np.full(20, before[-1, 0]), np.linspace(before[-1, 1], top, 20, endpoint=False)]),
        np.column_stack([np.linspace(before[-1, 0], after[0, 0], 10, endpoint=False), np.full(10, top)]),
        np.column_stack([np.full(20, after[0, 0]), np.linspace(top, after[0, 1], 20, endpoint=False)])])
    prots = fm.protrusions(np.concatenate([before, sides, after]))
    fingers = [p for p in prots if p["kind"] == "finger"]
    assert len(fingers) == 1
    assert fingers[0]["L"] == pytest.approx(L, rel=0.10) and fingers[0]["W"] == pytest.approx(w, rel=0.10)
