"""leadercells.studies.numerics.tables: the tables mark the front, the default and the
statistical errors."""

from __future__ import annotations

import numpy as np
import pandas as pd
from testkit import shipped_config

from leadercells.studies import numerics as nm


def test_build_tables_marks_front_default_and_statistical_errors():
    cfg = shipped_config()
    plan = nm.study_plan(cfg)
    pw_rows, st_rows = [], []
    for s in plan.pathwise:
        err = 0.0 if s.kind == "full_scene" else 0.1 + s.dt * 10
        stable = not (s.scheme != "exponential" and s.dt > 0.02)
        pw_rows.append({"part": "pathwise", "substrate": "33kPa", "seed": 0, "setting": s.name,
                        "kind": s.kind, "shortcut": s.label, "scheme": s.scheme, "dt": s.dt,
                        "dt_label": nm.dt_label(s.dt), **dict(s.knobs), "stable": stable,
                        "bound_dt": 0.0165, "predicted_growth": 1.0,
                        "cost_s_per_h": (1 / s.dt) / 300 if stable else np.nan,
                        "pathwise_error_um": err if stable else np.nan,
                        "pathwise_dt_error_um": err, "pathwise_dt_median_um": err / 2,
                        "velocity_dt_error_um_h": err})
    rng = np.random.default_rng(3)
    for s in plan.statistical:
        for seed in plan.stat_seeds:
            st_rows.append({"part": "statistical", "substrate": "33kPa", "seed": seed,
                            "setting": s.name, "kind": s.kind, "shortcut": s.label,
                            "scheme": s.scheme, "dt": s.dt, "dt_label": nm.dt_label(s.dt),
                            **dict(s.knobs), "stable": True, "cost_s_per_h": 1 / s.dt / 300,
                            **{m: rng.normal(5, 1) for m in plan.measurements}})
    out = nm.build_tables([pd.DataFrame(pw_rows)], [pd.DataFrame(st_rows)], plan)
    settings = out["settings"]
    assert settings["default"].sum() == 1
    ref = settings[settings["setting"] == plan.stat_reference.name]
    assert ref["stat_error_max"].iloc[0] == 0 and ref["reference"].iloc[0] == "stat_reference"
    assert settings["pareto"].any()
    assert not settings.loc[settings["kind"] == "full_scene", "pareto"].any()
    front = settings[settings["pareto"]]
    for _, r in front.iterrows():                       # nothing on the front is dominated
        better = settings[(settings["cost_s_per_h"] <= r["cost_s_per_h"])
                          & (settings["pathwise_error_um"] < r["pathwise_error_um"])
                          & (settings["kind"] != "full_scene")]
        assert better.empty
    orders = out["orders"].set_index(["scheme", "substrate"])
    assert orders.loc[("exponential", "all"), "points"] >= 3
    assert set(out["table"]["part"]) == {"pathwise", "statistical"}
