"""Each list of names is defined once; every table keyed by those names covers exactly them.

Adding a scenario, an observation mode or a body preset to its source (``wam.sim.scene.
SCENARIOS``, ``wam.envs.representation.OBS_MODES``, ``wam.sim.humanoid.PRESETS``) fails here
until every per-name table has an entry for it.
"""

from __future__ import annotations

import importlib

from wam import calibrate, config
from wam.agents.logs import EPISODE_FIELDS, EVAL_FIELDS
from wam.envs import ENV_IDS, policy_io, representation
from wam.envs.reward import RewardParams
from wam.protocols.transport_protocol import CSV_COLUMNS
from wam.report import figures, stats, transport
from wam.sim.humanoid import PRESETS
from wam.sim.scene import DEFAULT_PLACEMENTS, SCENARIOS
from wam.sim.transport_scene import TASKS

# ``wam.report.collect`` the attribute is the function; the module is this:
collect_module = importlib.import_module("wam.report.collect")


def test_every_per_scenario_table_covers_the_scenarios() -> None:
    for table in (DEFAULT_PLACEMENTS, policy_io.SHAPES, representation.BUILDERS, ENV_IDS,
                  calibrate.LINKING_SYMBOL):
        assert set(table) == set(SCENARIOS), table


def test_every_per_obs_table_covers_the_modes() -> None:
    assert stats.OBS_ORDER == tuple(representation.OBS_MODES)
    for table in (stats.OBS_LABELS, figures.OBS_COLORS):
        assert set(table) == set(representation.OBS_MODES), table


def test_report_conditions_start_with_the_body_presets() -> None:
    assert stats.CONDITIONS[: len(PRESETS)] == tuple(PRESETS)


def test_success_threshold_is_the_reward_reference() -> None:
    assert stats.SUCCESS_THRESHOLD == RewardParams.linking_ref == config.EnvConf.linking_ref


def test_csv_columns_read_are_the_columns_written() -> None:
    assert collect_module.TRANSPORT_COLUMNS == list(CSV_COLUMNS)
    assert collect_module.OUTCOME_FIELDS == EPISODE_FIELDS[:len(collect_module.OUTCOME_FIELDS)]
    assert collect_module.EVAL_FIELDS is EVAL_FIELDS
    assert transport.TRANSPORT_TASKS == TASKS
