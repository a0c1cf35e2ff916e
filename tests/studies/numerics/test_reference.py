"""The simulator's step equals the plain vectorised reference step byte for byte.

The reference (leadercells.studies.numerics.reference) finds the neighbours and the border the obvious
way: a fresh k-d tree of the pairs within r_cut every step, one sort for the nearest cell per
sector, np.unique for the symmetric union, the full triangulation for the border. The
simulator's search takes every shortcut (the Verlet list kept through divisions, the k-d
tree's leaf order, cache-sized chunks, the sector slots' winners for the union, the band
triangulation, frames kept through divisions). Same seeding, same noise: the same floats.
"""

import numpy as np
import pytest

import leadercells as lc
from leadercells.core.step import Caches, StepNoise, step
from leadercells.model.neighbours import neighbour_search, sector_frame_vectors
from leadercells.model.noise import rng_streams
from leadercells.model.seeding import seed_monolayer
from leadercells.studies.numerics.reference import plain_neighbours, reference_step


def run(stepper, p, substrate, seed, n_steps):
    rngs = rng_streams(seed, substrate)
    st = seed_monolayer(p, rngs["seeding"])
    if p.sector_frame != "random":
        st.sector_angle = None
    caches = Caches()
    for _ in range(n_steps):
        st, caches, _ = stepper(st, caches, p, StepNoise(rngs["noise"].standard_normal((st.n, 2)),
                                                         rngs["division"]))
    return st


KNOBS = [{}, {"symmetric": False}, {"sector_frame": "lab"}, {"sector_frame": "velocity"},
         {"sector_frame": "lab", "symmetric": False}, {"neighbours": "delaunay"},
         {"border_method": "full"}, {"integrator": "heun"}, {"neighbour_skin": 0.0},
         {"r_cut": 35.0, "border_edge_max": 35.0}, {"curvature_method": "tangent",
                                                     "cable_direction": "inward"},
         {"T0": 3.0}]                              # many divisions: the Verlet list's extensions


@pytest.mark.parametrize("over", KNOBS, ids=lambda o: ",".join(f"{k}={v}" for k, v in o.items()) or "default")
def test_step_equals_the_plain_reference(over):
    p = lc.resolve_params(None, "21kPa", over)
    fast = run(step, p, "21kPa", 4, 60)
    plain = run(reference_step, p, "21kPa", 4, 60)
    assert fast.n == plain.n and fast.n > 444                     # divisions happened
    for name in ("x", "v", "eta", "ids", "parent", "birth"):
        np.testing.assert_array_equal(getattr(fast, name), getattr(plain, name), err_msg=name)


@pytest.mark.parametrize("over", [{}, {"symmetric": False}, {"sector_frame": "lab"}])
def test_plain_and_fast_searches_find_the_same_relation_on_a_spread_sheet(over):
    """A 12 h sheet (holes, fingers, detached cells): the same sectors and edges."""
    p = lc.resolve_params(None, "33kPa", over)
    ds = lc.simulate("33kPa", seed=1, hours=12.0, params=p, record=[12.0])
    alive = np.isfinite(ds.x[0].values)
    x = np.stack([ds.x[0].values[alive], ds.y[0].values[alive]], axis=1).astype(float)
    v = np.stack([ds.vx[0].values[alive], ds.vy[0].values[alive]], axis=1).astype(float)
    angle = np.random.default_rng(0).uniform(0, 2 * np.pi, len(x))
    fcs = sector_frame_vectors(p, v, angle)
    nh_fast, _, sec_fast = neighbour_search(x, p, None, fcs)
    nh_plain, sec_plain = plain_neighbours(x, p, fcs)
    np.testing.assert_array_equal(sec_fast, sec_plain)
    np.testing.assert_array_equal(nh_fast.i, nh_plain.i)
    np.testing.assert_array_equal(nh_fast.j, nh_plain.j)
    assert nh_fast.symmetric == nh_plain.symmetric == p.symmetric
