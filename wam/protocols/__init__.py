"""Every protocol that runs a trained policy, one module each, and the table of them.

- ``success`` (Table II) and ``floating``: ``success.py`` → ``success.csv``;
- ``noise`` (Fig. 8): ``noise.py`` → ``noise.csv``;
- ``controls`` (does the policy look: Table II closed against open loop): ``controls.py`` →
  ``controls.csv``;
- ``pictures`` (Fig. 4, 7): ``pictures.py`` → ``holds.json``, ``holds/``, ``matrices.npz``;
- ``generalization`` (the grid, with the reach search ``reach.py``): ``generalization.py`` →
  ``generalization.csv``, ``reachable.csv``;
- ``video``: ``video.py`` → ``videos.json``, ``videos/``;
- ``water`` (the other water models): ``waters.py`` → ``water.csv``;
- ``transport`` (hold, release, carry; pictures in ``transport_pictures.py``):
  ``transport_protocol.py`` → ``transport.csv``, ``transport_*.png``.

``PROTOCOLS`` is that table: ``wam.evaluate`` (``wam.protocols.evaluation.evaluate_run``) runs
the evaluation protocols where it says they run, ``wam.transport`` the transport; what the
report reads and the chain asks for are these names and files. The names of ``wam.evaluate``'s
protocols are ``wam.config.EVAL_PROTOCOLS`` (the schema checks them), which this table covers
(``tests/test_evaluate.py``). Shared pieces (the paper's test domain, the seeds, loading a run)
are ``wam.protocols.common``. This face imports nothing heavy: the runners are imported from
their modules.
"""

from __future__ import annotations

from dataclasses import dataclass

SCENARIOS_BOTH = ("upright", "horizontal")


@dataclass(frozen=True)
class Protocol:
    """One protocol of the table.

    Attributes:
        name: its name (``protocols=[...]`` of ``wam.evaluate``; ``transport``).
        module: where it is implemented.
        files: what it writes under the run's ``eval/`` (a trailing ``/``: a folder).
        scenarios: the scenarios it runs on (elsewhere it is skipped without a word).
        command: the command that runs it.
    """

    name: str
    module: str
    files: tuple[str, ...]
    scenarios: tuple[str, ...] = SCENARIOS_BOTH
    command: str = "wam.evaluate"


PROTOCOLS: dict[str, Protocol] = {p.name: p for p in (
    Protocol("success", "wam.protocols.success", ("success.csv",)),
    Protocol("floating", "wam.protocols.success", ("success.csv",), ("upright",)),
    Protocol("noise", "wam.protocols.noise", ("noise.csv",), ("upright",)),
    Protocol("controls", "wam.protocols.controls", ("controls.csv",)),
    Protocol("pictures", "wam.protocols.pictures", ("holds.json", "holds/", "matrices.npz")),
    Protocol("generalization", "wam.protocols.generalization",
             ("generalization.csv", "reachable.csv"), ("upright",)),
    Protocol("video", "wam.protocols.video", ("videos.json", "videos/")),
    Protocol("water", "wam.protocols.waters", ("water.csv",)),
    Protocol("transport", "wam.protocols.transport_protocol",
             ("transport.csv", "transport_*.png", "transport_*_frames.json", "videos/"),
             command="wam.transport"),
)}
"""Every protocol, in ``wam.config.EVAL_PROTOCOLS``'s order, then ``transport``."""


def runs_on(name: str, scenario: str) -> bool:
    """Whether protocol ``name`` runs on a run of ``scenario`` (``KeyError``: not a protocol)."""
    return scenario in PROTOCOLS[name].scenarios
