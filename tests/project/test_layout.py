"""The tests mirror the package: the tests of src/leadercells/<layer>/<module>.py are in
tests/<layer>/test_<module>.py (a package's own __init__.py: tests/<layer>/test_<layer>.py; a
top-level module: tests/test_<module>.py), so a new module's tests go where its name says and a
module's tests are found by its name.

Two lists say where that does not hold yet, or never will; both are checked against the tree, so a
stale entry fails too. WITHOUT_BEHAVIOUR never needs a test of its own. NOT_YET lists modules with
behaviour whose tests live elsewhere or are not written: it must shrink, never grow (a module that
gains its mirrored test must leave it: the test says so)."""

from pathlib import Path

from testkit import ROOT

SRC = ROOT / "src" / "leadercells"
TESTS = ROOT / "tests"

#: Modules without behaviour of their own: nothing to test under their name.
WITHOUT_BEHAVIOUR = {
    # packages' __init__.py: a docstring and re-exports (some loaded lazily by a __getattr__)
    "__init__.py", "claims/__init__.py", "config/__init__.py", "core/__init__.py",
    "figures/__init__.py", "geometry/__init__.py", "measure/__init__.py",
    "measure/events/__init__.py", "model/__init__.py", "planning/__init__.py", "stats/__init__.py",
    "studies/__init__.py", "studies/calibration/__init__.py", "studies/leaders/__init__.py",
    "studies/robustness/__init__.py", "studies/search/__init__.py",
    "reporting/__main__.py",   # python -m leadercells.reporting: calls reporting.main
    "version.py",              # one constant
    "errors.py",               # the exception classes (their messages are tested where raised)
    "blocks.py",               # registers the studies' experiment blocks with planning (wiring)
    "measure/columns.py",      # the summary's column names (data)
    "model/state.py",          # the State dataclass (data)
}

#: Modules with behaviour that have no tests/<layer>/test_<module>.py yet; where their tests are
#: today. This list must shrink: move or write the tests, then delete the line.
NOT_YET = {
    # Figs 4 and 8 drawn in tests/figures/test_fig2.py (test_fig2_fig3_fig4) and
    # tests/figures/test_eventmaps.py (Fig 8's colour scale); the leaders figure in
    # tests/studies/leaders/test_prediction.py
    "figures/fig4.py", "figures/fig8.py", "figures/leaders.py",
    "measure/events/files.py",   # the workflow's events rule (tests/workflow/test_workflow.py)
    "studies/leaders/intervention_picture.py",  # tests/figures/test_leader_interventions.py
    "studies/numerics/runners.py",   # tests/studies/numerics/test_numerics.py (end to end)
}

#: Test modules that test no one module: the checkout as a whole, the workflow, a study end to end.
NOT_A_MODULE = {
    "project/test_calibration_docs.py", "project/test_docs.py",   # the docs against the code
    "project/test_layers.py",     # the import-linter contract
    "project/test_layout.py",     # this file
    "project/test_imports.py",    # no import circle, no private name across modules (ast)
    "project/test_links.py",      # every link, anchor and docs reference resolves; page lengths
    "project/test_new_force_term_path.py",  # a new force term in a copy: 3 files, bit-identical at 0
    "planning/test_new_study_path.py",      # a new study in a copy: module, rule file, schema (+ config)
    "planning/test_fingerprints_unchanged.py",  # config fingerprints as on main after validate
    "planning/test_reserved_folders.py",    # every results/ folder of the rules is reserved
    "config/test_params_schema.py",         # Params are the schema's entries, bound by bound
    "config/test_finger_extension.py",      # config/finger_extension.yaml is config/calibrated.yaml + the extension
    "project/test_ruff.py",       # the lint
    "workflow/test_cluster.py", "workflow/test_search_workflow.py",
    "workflow/test_workflow.py",  # the Snakefile, run by Snakemake
    "studies/leaders/test_planted_force.py",  # the interventions study finds a planted force
}


def mirror(module: Path) -> Path:
    """The test module of a source module, relative to tests/."""
    rel = module.relative_to(SRC)
    if rel.name == "__init__.py":
        return Path(*rel.parts[:-1], f"test_{rel.parts[-2] if len(rel.parts) > 1 else 'leadercells'}.py")
    return rel.with_name(f"test_{rel.stem}.py")


def modules() -> dict[str, Path]:
    """Every source module, by its path under src/leadercells."""
    return {m.relative_to(SRC).as_posix(): m for m in sorted(SRC.rglob("*.py"))}


def test_every_module_with_behaviour_has_its_mirrored_test_module():
    missing = [name for name, m in modules().items()
               if name not in WITHOUT_BEHAVIOUR | NOT_YET and not (TESTS / mirror(m)).is_file()]
    assert not missing, ("no tests/<layer>/test_<module>.py for: " + ", ".join(missing)
                         + " (write it, or say why in tests/project/test_layout.py)")


def test_the_exceptions_are_modules_and_not_yet_shrinks():
    mods = modules()
    stale = sorted((WITHOUT_BEHAVIOUR | NOT_YET) - set(mods))
    assert not stale, f"listed but no such module: {stale}"
    assert not WITHOUT_BEHAVIOUR & NOT_YET
    done = sorted(n for n in NOT_YET if (TESTS / mirror(mods[n])).is_file())
    assert not done, f"these have their test module now: delete them from NOT_YET: {done}"


def test_every_test_module_is_named_after_a_module():
    """A test module sits where its module is (or is listed in NOT_A_MODULE), so no test file
    hides under a name that is no module's."""
    mirrored = {mirror(m).as_posix() for m in modules().values()}
    tests = {p.relative_to(TESTS).as_posix() for p in TESTS.rglob("test_*.py")
             if "testkit" not in p.parts and "data" not in p.relative_to(TESTS).parts[:1]}
    stray = sorted(tests - mirrored - NOT_A_MODULE)
    assert not stray, f"test modules named after no module (move them, or list them): {stray}"
    assert not NOT_A_MODULE - tests, f"listed but absent: {sorted(NOT_A_MODULE - tests)}"
