"""``python -m wam.transport run_dir=... task=drag|lift|cradle``: does a trained hold carry
the person?

For each body, the trained policy holds a bobbing (waves) humanoid deterministically for its
``max_steps`` steps, exactly as in ``wam.evaluate``; the final Γ_U and Γ-success (Γ > Γ_ref)
are recorded. Then the anchor weld is released and the robot transports the person
(``wam.sim.transport_moves``): ``drag`` slides the robot 1 m backwards through the water, ``lift``
raises its torso 0.15 m with the person seated under normal gravity, carrying the share
``lift_self_support`` of its weight on its own legs (0 = a limp person of full weight),
``cradle`` raises it 0.15 m with a person floating on their back in buoyant water
(``water=buoyant`` or a run trained with it) and records the share of the weight the arms
carry and how close the arm actuators are to their effort limits. The
environment is an ordinary ``HoldingEnv`` built with a ``TransportScene`` of the same body,
motion, controller and placement, so the hold is the one the policy was trained on.

Writes ``<run_dir>/eval/transport.csv`` (rows of other tasks and of lifts at other
self-supports are kept), a plot of the displacements ``eval/<stem>.png`` and rendered frames of
two episodes chosen by a stated rule, the first held and the first not-held one of the episode
list, ``eval/<stem>_frames.png`` (the rule and each row's reason in ``<stem>_frames.json``,
``wam.protocols.transport_pictures``), where ``<stem>`` is ``transport_<task>`` for a
drag and a lift at the default self-support, ``transport_lift-full`` at full weight and
``transport_lift-ss<percent>`` otherwise (see ``output_stem``), and prints, per body, the
fraction of Γ-successful holds that also hold physically and the point-biserial correlation of
final Γ_U with holding. ``video=true`` also records the first body's first episode (hold,
release, transport) as ``eval/videos/<stem>.mp4`` and a looping ``.gif`` (``wam.protocols.video``).

This module is the command line only (the summary printed); the options' schema and checks are
``wam.config`` (``TransportConf``, ``validate_transport``), the protocol
``wam.protocols.transport_protocol`` and the scene ``wam.sim.transport_scene``.
"""

from __future__ import annotations

import sys
import time
from typing import NoReturn

import hydra
from omegaconf import DictConfig

from wam.cli import run_checked
from wam.config import (
    TransportConf,
    TransportSettings,
    body_list,
    register_schemas,
    validate_transport,
)
from wam.protocols.transport_protocol import summarize, transport_run

register_schemas()


def _fail(message: str) -> NoReturn:
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


def settings_of(tcfg: DictConfig) -> TransportSettings:
    """The checked settings of the command line; exit 2 with one line if an option is bad.

    Args:
        tcfg: the composed ``conf/transport.yaml``.

    Returns:
        The transport settings (``wam.config.validate_transport``: the bodies and ``video``
        are checked too).
    """
    try:
        return validate_transport(tcfg)
    except ValueError as err:
        _fail(str(err))


@hydra.main(config_path="../conf", config_name="transport", version_base="1.3")
def main(tcfg: DictConfig) -> None:
    """Hydra entry point: check the options, then hold and transport for one run."""
    settings = settings_of(tcfg)
    from wam.agents.manifest import resolve_policy

    try:
        run_dir = resolve_policy(str(tcfg.run_dir)) if tcfg.run_dir is not None else None
    except ValueError as err:
        _fail(str(err))
    if run_dir is None or not (run_dir / "final_model.zip").exists() \
            or not (run_dir / "config.yaml").exists():
        _fail(f"run_dir={tcfg.run_dir!r} is not a trained run (needs config.yaml and "
              f"final_model.zip); train first: python -m wam.run")
    assert run_dir is not None
    t0 = time.perf_counter()
    from wam.agents.storage import PolicyFileError

    try:
        frame = transport_run(run_dir, settings, body_list(tcfg), frames=bool(tcfg.frames),
                              video=bool(tcfg.get("video", False)))
    except PolicyFileError as err:
        _fail(f"cannot load the policy: {err}")
    except ValueError as err:
        _fail(str(err))
    for line in summarize(frame):
        print(line)
    load = (f" (self-support {settings.lift_self_support:g}, gravcomp "
            f"{settings.lift_gravcomp:g}, squeeze {settings.lift_squeeze:g})"
            if settings.task == "lift" else "")
    print(f"transport {settings.task}{load}: {len(frame)} episodes in "
          f"{time.perf_counter() - t0:.0f} s -> {run_dir / 'eval' / 'transport.csv'}")


if __name__ == "__main__":
    run_checked(main, "transport", TransportConf, validate_transport)
