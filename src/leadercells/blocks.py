"""Every experiment block: the config's `experiments:` and the blocks each study derives.

Planning (``leadercells.planning.experiments``) fans blocks out into runs but never imports a
study; each study provides the blocks it derives (``studies.variants.variant_blocks``,
``studies.robustness.study.robustness_blocks``) and this module, above the studies, registers
them with planning (``register_blocks``). ``import leadercells`` imports it, so every lookup of a
derived experiment by name finds its block.
"""

from __future__ import annotations

from .planning.experiments import register_blocks
from .studies.robustness.study import robustness_blocks
from .studies.variants import variant_blocks

#: The studies' derived blocks, in lookup order (after the config's own `experiments:`).
STUDY_BLOCKS = (variant_blocks, robustness_blocks)
for _derive in STUDY_BLOCKS:
    register_blocks(_derive)

