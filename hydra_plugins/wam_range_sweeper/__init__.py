"""Hydra sweeper plugin that expands integer ranges ``a-b`` in sweep overrides."""

from hydra_plugins.wam_range_sweeper.range_sweeper import (
    RangeOverrideError,
    RangeSweeper,
    RangeSweeperConf,
    expand_ranges,
)

__all__ = ["RangeOverrideError", "RangeSweeper", "RangeSweeperConf", "expand_ranges"]
