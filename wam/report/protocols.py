"""Which protocol a run follows: the paper's (``conf/paper.yaml``) or the recommended recipe
(``conf/config.yaml``, the default of ``python -m wam.run``).

Both configs are composed from ``conf/`` as Hydra composes them, and compared key by key; the
keys where they differ (today ``algo.*``, ``domain.square``, ``env.laplacian_graph``) decide:
a run is ``paper`` when it has the paper's value on every one of them, ``recipe`` when it has
the recipe's, else ``None`` (another protocol, shown under its group only). So a user's sweep
with the defaults is the recipe, and a change of the recipe in ``conf/`` moves the report with
it.
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

from wam.runs.identity import EXCLUDED, flat, normalised

CONF_DIR = Path(__file__).resolve().parents[2] / "conf"
PROTOCOLS = {"paper": "paper", "recipe": "config"}
"""Protocol name → its config in ``conf/``."""
LABELS = {"paper": "paper protocol", "recipe": "recipe"}


@functools.lru_cache(maxsize=1)
def distinguishing_keys() -> dict[str, dict[str, Any]]:
    """``{protocol: {key: value}}`` over the keys where the protocols' configs differ (``{}``
    when ``conf/`` is not there, e.g. an installed package: no run is classified)."""
    if not (CONF_DIR / "config.yaml").exists():
        return {}
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra
    from omegaconf import OmegaConf

    from wam.config import register_configs

    register_configs()
    GlobalHydra.instance().clear()
    trees = {}
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base=None):
        for name, config in PROTOCOLS.items():
            cfg = compose(config)
            cfg = OmegaConf.masked_copy(cfg, [str(k) for k in cfg if k != "hydra"])
            trees[name] = flat(normalised(cfg))
    GlobalHydra.instance().clear()
    keys = {k for k in set().union(*trees.values())
            if k not in EXCLUDED and len({repr(t.get(k)) for t in trees.values()}) > 1}
    return {name: {k: tree.get(k) for k in sorted(keys)} for name, tree in trees.items()}


def protocol_of(config: dict[str, Any]) -> str | None:
    """``paper``, ``recipe`` or ``None`` for a run's saved config (see the module docstring)."""
    try:
        tree = flat(normalised(config))
    except Exception:  # noqa: BLE001 - a config outside the schema follows no protocol
        return None
    for name, keys in distinguishing_keys().items():
        if keys and all(tree.get(k) == v for k, v in keys.items()):
            return name
    return None
