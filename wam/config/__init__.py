"""Typed configuration: the one home of every schema and its checks.

- ``wam.config.run``: a training run (``conf/config.yaml``; ``Config``, ``validate``,
  ``load_run_config``, ``ADDED_KEYS``), registered as ``wam_schema``.
- ``wam.config.evaluation``: the protocols' command lines: ``python -m wam.evaluate``
  (``EvalConf``, ``validate_eval``, the generalisation grid ``GeneralizationConf`` /
  ``load_grid``) and ``python -m wam.transport`` (``TransportConf``, ``TransportSettings``,
  ``validate_transport``), registered as ``evaluate_schema`` / ``transport_schema``.

Every name of both is importable from ``wam.config``. This package sits just above
``wam.envs`` (its choices are the envs' and the scene's names) and below ``wam.agents``; it
never imports a protocol or a command (``tests/test_layers.py``).
"""

from wam.config.evaluation import *  # noqa: F403
from wam.config.run import *  # noqa: F403
