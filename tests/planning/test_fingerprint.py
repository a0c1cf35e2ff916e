"""leadercells.planning.fingerprint: the fingerprints are today's (hard-checked, issue 23) and
normalise as JSON."""



from leadercells.planning.experiments import (
    experiment_runs,
    run_fingerprint,
)
from leadercells.planning.fingerprint import fingerprint, section
from leadercells.studies.numerics.timestep import (
    timestep_fingerprint,
    timestep_plan,
)


def test_the_fingerprints_are_todays(loaded_config):
    run = next(r for r in experiment_runs(loaded_config, "substrates") if r.name == "9.4kPa_seed0")
    fp = run_fingerprint(run, loaded_config)
    assert list(fp) == ["model", "substrate", "overrides", "seed", "stream", "hours", "record"]
    assert fp["substrate"] == {"9.4kPa": dict(loaded_config["substrates"]["9.4kPa"])}
    assert fp["model"] == dict(loaded_config["model"])
    assert (fp["overrides"], fp["seed"], fp["stream"], fp["record"]) == ({}, 0, 0, run.record)
    assert timestep_fingerprint(loaded_config, "21kPa") == {
        "model": loaded_config["model"], "substrate": loaded_config["substrates"]["21kPa"],
        "analysis": loaded_config["analysis"], "check": loaded_config["numerics"]["timestep"]}
    assert timestep_plan(loaded_config) is not None


def test_fingerprint_normalises_as_json():
    assert fingerprint(a=(1, 2), b={"c": 1.5}) == {"a": [1, 2], "b": {"c": 1.5}}
    assert list(fingerprint(z=1, a=2)) == ["z", "a"]                 # the order given
    assert section({"x": {"y": 3}}, "x", "y") == 3
    assert section({"x": None}, "x") == {} and section({}, "x", "y") == {}
