"""The step function and the run loop around it: purity, and the loop as a plain sequence of
steps."""

import copy
import dataclasses

import numpy as np
from conftest import CONFIG

import leadercells as lc
from leadercells.config.params import Params, resolve_params
from leadercells.core.step import Caches, StepNoise, step
from leadercells.model import forces
from leadercells.model.noise import rng_streams
from leadercells.model.seeding import seed_monolayer

# a small disc that divides often, sectors at random angles: every stream is drawn from
OVER = dict(n_cells=120, diameter=190.0, T0=1.0, sector_frame="random")


def _params(**extra):
    return resolve_params(CONFIG, "21kPa", dict(OVER, **extra))


def _arrays(st):
    return [st.x, st.v, st.eta, st.ids, st.parent, st.birth, st.sector_angle]


def test_step_is_a_pure_function_of_its_arguments():
    p = _params()
    rngs = rng_streams(3, "21kPa")
    st, caches = seed_monolayer(p, rngs["seeding"]), Caches()
    for _ in range(7):                          # a Verlet list, a border and a density to reuse
        st, caches, _ = step(st, caches, p, StepNoise(rngs["noise"].standard_normal(st.eta.shape),
                                                      rngs["division"]))
    xi = rngs["noise"].standard_normal(st.eta.shape)
    before = [a.copy() for a in _arrays(st)]
    rho_before = caches.density.copy()
    pairs_before, size_before = caches.verlet.pairs.copy(), caches.verlet.size
    loop_before = caches.border.loop.copy()
    gen = rngs["division"]
    runs = [step(st, caches, p, StepNoise(xi, copy.deepcopy(gen))) for _ in range(2)]
    (a, ca, da), (b, cb, db) = runs
    for u, w in zip(_arrays(a), _arrays(b)):
        np.testing.assert_array_equal(u, w)
    assert a.t == b.t == 8 * p.dt and ca.step == cb.step == 8
    np.testing.assert_array_equal(ca.density, cb.density)
    assert da.displacement == db.displacement and da.n_clipped == db.n_clipped
    assert a.n > st.n                           # the step divided (T0 = 1 h): both draws agree
    for u, w in zip(before, _arrays(st)):       # the arguments are left as they were
        np.testing.assert_array_equal(u, w)
    np.testing.assert_array_equal(rho_before, caches.density)
    np.testing.assert_array_equal(loop_before, caches.border.loop)
    assert caches.step == 7 and st.t == 7 * p.dt
    # the Verlet list given: its used rows unchanged; a division appends the daughters' pairs
    # past them (Caches docstring), so the returned list is longer and both runs agree on it
    assert caches.verlet.size == size_before
    np.testing.assert_array_equal(caches.verlet.pairs, pairs_before)
    assert ca.verlet.size > size_before and cb.verlet.size == ca.verlet.size
    np.testing.assert_array_equal(ca.verlet.pairs[:size_before], pairs_before)
    np.testing.assert_array_equal(ca.verlet.pairs, cb.verlet.pairs)
    # the division generator is the step's only other random input: another draw, another state
    c, _, _ = step(st, caches, p, StepNoise(xi, np.random.default_rng(99)))
    assert c.n != a.n or not np.array_equal(c.x, a.x)


def test_a_step_that_requeries_moved_cells_leaves_the_given_verlet_list_as_it_was():
    """Cells that moved more than half the skin are re-queried (model.neighbours.requery): the
    returned list has their new build positions, the given one keeps its own arrays."""
    p = _params(T0=1e6)                          # no division: only the re-query changes the list
    rngs = rng_streams(4, "21kPa")
    st, caches = seed_monolayer(p, rngs["seeding"]), Caches()
    for _ in range(3):
        st, caches, _ = step(st, caches, p, StepNoise(rngs["noise"].standard_normal(st.eta.shape),
                                                      rngs["division"]))
    moved = np.array([0, 1, 2])                  # 3 of 120 cells: under the 5 % of a rebuild
    st.x[moved] += 0.6 * p.neighbour_skin
    vl = caches.verlet
    kept = {name: getattr(vl, name).copy() for name in ("x_built", "order", "rank", "stale")}
    kept_pairs, kept_size, kept_rebuilds = vl.pairs.copy(), vl.size, vl.rebuilds
    xi = rngs["noise"].standard_normal(st.eta.shape)
    _, after, _ = step(st, caches, p, StepNoise(xi, rngs["division"]))
    assert after.verlet.rebuilds == kept_rebuilds                     # re-queried, not rebuilt
    np.testing.assert_array_equal(after.verlet.x_built[moved], st.x[moved])
    np.testing.assert_array_equal(np.sort(after.verlet.stale), moved)
    for name, value in kept.items():
        np.testing.assert_array_equal(getattr(vl, name), value, err_msg=name)
    assert vl.size == kept_size
    np.testing.assert_array_equal(vl.pairs, kept_pairs)


def test_simulate_is_the_sequence_of_steps_fed_by_the_three_streams():
    hours, seed = 0.5, 2
    p = _params()
    ds = lc.simulate("21kPa", seed, hours=hours, params=p, record=[0.0, hours])
    # re-compose: seeding stream -> State, then per step noise-stream normals and the division
    # generator, nothing else
    rngs = rng_streams(seed, "21kPa")
    st, caches = seed_monolayer(p, rngs["seeding"]), Caches()
    births = []
    for _ in range(int(round(hours / p.dt))):
        nxt, caches, _ = step(st, caches, p, StepNoise(
            rngs["noise"].standard_normal(st.eta.shape), rngs["division"]))
        births += list(nxt.birth[nxt.ids >= st.next_id])   # the daughters of this step
        st = nxt
    assert st.n > p.n_cells and int(ds.n_cells[-1]) == st.n
    np.testing.assert_array_equal(ds.x.values[-1, st.ids], st.x[:, 0].astype(np.float32))
    np.testing.assert_array_equal(ds.vy.values[-1, st.ids], st.v[:, 1].astype(np.float32))
    np.testing.assert_array_equal(ds.parent.values[st.ids], st.parent)
    np.testing.assert_array_equal(ds.birth_time.values[st.ids], st.birth)
    # every division of the re-composed steps is one of the run's, at the same time
    born = ds.birth_time.values[ds.parent.values >= 0]
    assert len(births) > 0
    np.testing.assert_array_equal(sorted(births), sorted(born))
    assert ds.attrs["neighbour_rebuilds"] >= caches.neighbour_rebuilds > 0


def test_a_non_finite_step_is_returned_undivided_for_the_guard():
    p = _params()
    rngs = rng_streams(0, "21kPa")
    st = seed_monolayer(p, rngs["seeding"])
    st.v[5] = np.nan                                         # one cell's velocity is lost
    xi = rngs["noise"].standard_normal(st.eta.shape)
    gen = np.random.default_rng(1)
    state_before = copy.deepcopy(gen.bit_generator.state)
    new, caches, diag = step(st, Caches(), p, StepNoise(xi, gen))
    assert not np.isfinite(diag.displacement) and new.n == st.n and caches.step == 0
    assert gen.bit_generator.state == state_before          # no division was drawn


# --- a planted force term, registered at run time: the step sums the sequence it finds ---------

@dataclasses.dataclass(frozen=True)
class _PlantedParams(Params):
    """The params of a model with one more term and its parameter Fpush (um/h^2)."""

    Fpush: float = 0.0


def _push(x, v, eta, inputs, p):
    """The planted term: Fpush along the outward normal of every border cell, (L,)."""
    return np.full(len(inputs.loop), p.Fpush)


PUSH = forces.Term("push", "contour", ("Fpush",), _push, "tests/test_step.py")


def _planted(p, fpush):
    return _PlantedParams(**dataclasses.asdict(p), Fpush=fpush)


def _steps(p, n, seed=2):
    """The state after n steps from the seeding of (seed, 21 kPa)."""
    rngs = rng_streams(seed, "21kPa")
    st, caches = seed_monolayer(p, rngs["seeding"]), Caches()
    for _ in range(n):
        st, caches, _ = step(st, caches, p, StepNoise(rngs["noise"].standard_normal(st.eta.shape),
                                                      rngs["division"]))
    return st


def test_a_planted_term_gives_its_known_displacement_over_one_step(monkeypatch):
    """beta = 0 leaves friction alone in c: over one exponential step a constant extra force F
    along n_i adds F n_i phi1 to v_i and F n_i phi2 to x_i, phi1 = (1 - e^{-alpha dt})/alpha,
    phi2 = (dt - phi1)/alpha, on the border cells only (a pinch cell gets both normals)."""
    p = _params(T0=1e6, beta=0.0)                # no division: the two steps keep their rows
    rngs = rng_streams(5, "21kPa")
    st, caches = seed_monolayer(p, rngs["seeding"]), Caches()
    for _ in range(3):
        st, caches, _ = step(st, caches, p, StepNoise(rngs["noise"].standard_normal(st.eta.shape),
                                                      rngs["division"]))
    xi, gen = rngs["noise"].standard_normal(st.eta.shape), rngs["division"]
    a, _, da = step(st, caches, p, StepNoise(xi, copy.deepcopy(gen)))
    monkeypatch.setattr(forces, "TERMS", forces.with_term(PUSH, "noise"))
    F = 1000.0
    b, _, _ = step(st, caches, _planted(p, F), StepNoise(xi, copy.deepcopy(gen)))
    loop, normals = da.context.border.loop, da.context.geometry.normals
    assert len(loop) > 20
    along = forces.place_on_border(st.n, loop, normals, np.ones(len(loop)))
    phi1 = -np.expm1(-p.alpha * p.dt) / p.alpha
    phi2 = (p.dt - phi1) / p.alpha
    np.testing.assert_allclose(b.v - a.v, F * phi1 * along, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(b.x - a.x, F * phi2 * along, rtol=1e-7, atol=1e-10)
    inner = np.setdiff1d(np.arange(st.n), loop)
    np.testing.assert_array_equal(b.x[inner], a.x[inner])
    once = np.flatnonzero(np.bincount(loop, minlength=st.n) == 1)   # border cells, no pinch
    np.testing.assert_allclose(np.hypot(*(b.x - a.x)[once].T), F * phi2, rtol=1e-7)


def test_a_planted_term_at_zero_gives_the_run_without_it_bit_for_bit(monkeypatch):
    """The sequence with the planted term at Fpush = 0 runs the same bytes as the model without
    it (divisions included); at Fpush > 0 it moves the cells."""
    p = _params()
    run = dict(substrate="21kPa", seed=2, hours=0.5)
    ref, ref_state = lc.simulate(**run, params=p), _arrays(_steps(p, 30))
    # at the end of the sequence: still summed with the contour terms, where the first stands
    monkeypatch.setattr(forces, "TERMS", forces.with_term(PUSH))
    zero = lc.simulate(**run, params=_planted(p, 0.0))
    pushed = lc.simulate(**run, params=_planted(p, 300.0))
    assert int(ref.n_cells[-1]) > p.n_cells
    # the run file's float32 frames could hide a last-bit change: the float64 states too
    for u, w in zip(ref_state, _arrays(_steps(_planted(p, 0.0), 30)), strict=True):
        assert u.tobytes() == w.tobytes()
    assert set(ref.data_vars) == set(zero.data_vars)
    for name in ref.data_vars:
        assert ref[name].values.tobytes() == zero[name].values.tobytes(), name
    assert ref.x.shape != pushed.x.shape or not np.array_equal(ref.x.values, pushed.x.values,
                                                                 equal_nan=True)
