"""The statistics of the project (every p-value, interval and detectable difference):
``sweeps`` the tests across the levels of a sweep (stats.csv: ANOVA, pairwise tests with
Bonferroni, the smallest detectable differences), ``intervals`` one-sample tests, trends,
intervals and the seeds a test needs, ``bootstrap`` the run bootstrap of the event analyses.

Besides the sweeps, the claims (``claims.verdicts``) take every p-value and interval from here:

* ``one_sample``: Student's one-sample t-test of a mean against a value (one- or two-sided), e.g.
  the per-run border-origin fraction of leaders against 0.5;
* ``trend``: the least-squares slope of y on x and its t-test p (``statsmodels`` OLS), with the
  seed as a fixed block effect under common random numbers;
* ``run_weights``, ``bootstrap_difference``: the event-minus-control difference of pooled means
  and its percentile interval from resampling whole runs, on the bootstrap's own random stream
  (``bootstrap_rng``);
* ``t_interval`` (the interval of a t-tested estimate), ``detectable_from_interval``,
  ``detectable_from_p`` and ``seeds_to_detect``: what the robustness study
  (``studies.robustness.analysis``) asks of a test, the seeds at which it would see a given effect.
"""

from .bootstrap import (
    STREAM_BOOTSTRAP,
    bootstrap_difference,
    bootstrap_mean,
    bootstrap_rng,
    run_weights,
)
from .intervals import (
    detectable_from_interval,
    detectable_from_p,
    one_sample,
    seeds_to_detect,
    t_interval,
    trend,
)
from .sweeps import (
    BLOCKED,
    COLUMNS,
    INDEPENDENT,
    POWER,
    anova_bonferroni,
    detectable_anova,
    detectable_paired,
    detectable_rm_anova,
    detectable_ttest,
    pooled_sd,
    stats_table,
)

__all__ = ["BLOCKED", "COLUMNS", "INDEPENDENT", "POWER", "STREAM_BOOTSTRAP", "anova_bonferroni",
           "bootstrap_difference", "bootstrap_mean", "bootstrap_rng", "detectable_anova",
           "detectable_from_interval", "detectable_from_p", "detectable_paired",
           "detectable_rm_anova", "detectable_ttest", "one_sample", "pooled_sd", "run_weights",
           "seeds_to_detect", "stats_table", "t_interval", "trend"]
