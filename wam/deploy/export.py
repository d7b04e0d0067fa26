"""``python -m wam.deploy export --policy RUN_DIR|NAME --out policy.onnx``: the actor as ONNX.

The exported graph and its metadata are described in ``wam.deploy.onnx_policy``. The graph is
traced through the policy's own modules — ``pi_features_extractor`` (with any preprocessing it
holds, e.g. buffers of an observation normaliser), ``lstm_actor``,
``mlp_extractor.forward_actor`` and ``action_net`` (the Tanh mean) — so whatever the policy
computes for a deterministic action is exported with it. The export uses torch's TorchScript
exporter (``dynamo=False``: one ONNX ``LSTM`` node, no onnxscript needed); needs the ``deploy``
extra (``pip install -e '.[deploy]'``).
"""

from __future__ import annotations

import io
import json
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import torch as th
from torch import nn

from wam.agents.manifest import resolve_policy
from wam.commands import ArgumentParser
from wam.config import load_run_config
from wam.deploy.controller import HoldingController, _resolve_paths
from wam.deploy.onnx_policy import (
    ACTION_OUTPUT,
    FORMAT,
    METADATA_KEY,
    STATE_INPUTS,
    STATE_OUTPUTS,
)
from wam.files import atomic_write_bytes

OPSET = 17


class ExportedActor(nn.Module):
    """The deterministic actor of a recurrent SB3 policy as one step with explicit LSTM state.

    Args:
        policy: a ``RecurrentActorCriticPolicy`` (e.g. ``TopologyLstmPolicy``).
        keys: the observation keys, in the order of the graph's inputs.
    """

    def __init__(self, policy: Any, keys: Sequence[str]) -> None:
        super().__init__()
        self.features_extractor = policy.pi_features_extractor
        self.lstm = policy.lstm_actor
        self.mlp_extractor = policy.mlp_extractor
        self.action_net = policy.action_net
        self.keys = list(keys)

    def forward(self, *inputs: th.Tensor) -> tuple[th.Tensor, th.Tensor, th.Tensor]:
        """``(*observations, h, c)`` → ``(action mean (1, A), h_out, c_out)``."""
        *observations, h, c = inputs
        features = self.features_extractor(dict(zip(self.keys, observations, strict=True)))
        out, (h_out, c_out) = self.lstm(features.unsqueeze(0), (h, c))
        latent = self.mlp_extractor.forward_actor(out.squeeze(0))
        return self.action_net(latent), h_out, c_out


def export_onnx(policy_path: str | Path, out: str | Path,
                config_path: str | Path | None = None) -> dict[str, Any]:
    """Export a run's actor to ``out`` (written atomically, ``wam.files``).

    Args:
        policy_path: a run directory, a ``.zip`` or a shipped policy's name
            (``reports/policies.json``), as ``HoldingController.load`` takes.
        out: the ``.onnx`` file to write.
        config_path: the run's ``config.yaml`` (default: the one beside the policy).

    Returns:
        The metadata written (see ``wam.deploy.onnx_policy``).
    """
    policy_path = resolve_policy(policy_path)  # a shipped name stands for its run folder
    if policy_path.suffix == ".onnx":
        raise ValueError(f"policy={policy_path} is an ONNX file already; allowed: a run "
                         f"folder, its final_model.zip or a shipped policy's name")
    zip_path, config = _resolve_paths(policy_path, config_path)
    ctrl = HoldingController.load(policy_path, config_path)
    cfg = load_run_config(config)
    settings = {"scenario": ctrl.scenario, "obs": ctrl.obs,
                "action_scale": ctrl.action_scale, "laplacian_graph": ctrl.laplacian_graph,
                "action": ctrl.action, "max_steps": int(cfg.env.max_steps),
                "source": str(zip_path)}
    policy = getattr(ctrl.model, "policy", None)
    if policy is None:
        raise ValueError(f"policy={policy_path} is not a torch policy; allowed: a run "
                         f"folder, its final_model.zip or a shipped policy's name")
    return export_actor(policy, settings, Path(out))


def export_actor(policy: Any, settings: dict[str, Any], out: Path) -> dict[str, Any]:
    """Export a recurrent policy's deterministic actor with ``settings`` as its metadata.

    Args:
        policy: a ``RecurrentActorCriticPolicy`` with a ``spaces.Dict`` observation space.
        settings: the ``SETTINGS`` fields (and any extra ones, e.g. ``source``).
        out: the ``.onnx`` file (written atomically: ``wam.files.atomic_write_bytes``).

    Returns:
        The metadata written (``settings`` plus format, inputs and LSTM size).
    """
    import onnx

    policy.set_training_mode(False)
    space = policy.observation_space.spaces
    keys = sorted(space)
    lstm = policy.lstm_actor
    state_shape = (lstm.num_layers, 1, lstm.hidden_size)
    args = (*(th.zeros((1, *space[k].shape)) for k in keys),
            th.zeros(state_shape), th.zeros(state_shape))
    buf = io.BytesIO()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the TorchScript exporter's deprecation notices
        th.onnx.export(ExportedActor(policy, keys), args, buf, dynamo=False,  # type: ignore[arg-type]
                       input_names=[*keys, *STATE_INPUTS],
                       output_names=[ACTION_OUTPUT, *STATE_OUTPUTS], opset_version=OPSET)
    model = onnx.load_from_string(buf.getvalue())
    meta = {"format": FORMAT, **settings, "inputs": keys, "lstm_layers": lstm.num_layers,
            "lstm_hidden": lstm.hidden_size}
    entry = model.metadata_props.add()
    entry.key, entry.value = METADATA_KEY, json.dumps(meta)
    model.producer_name = "wam"
    onnx.checker.check_model(model)
    atomic_write_bytes(out, model.SerializeToString())
    return meta


def main(argv: Sequence[str] | None = None) -> int:
    """``export --policy RUN_DIR|NAME [--config CONFIG] --out FILE.onnx``; exit 2 on bad input."""
    parser = ArgumentParser(
        prog="python -m wam.deploy export",
        description="Write a trained run's deterministic actor (LSTM state as explicit "
                    "inputs/outputs) and its settings as one ONNX file for onnxruntime.")
    parser.add_argument("--policy", required=True,
                        help="a run directory (final_model.zip + config.yaml), a .zip, or a "
                             "shipped policy's name (reports/policies.json)")
    parser.add_argument("--config", default=None,
                        help="the run's config.yaml (default: the one beside the policy)")
    parser.add_argument("--out", required=True, help="the .onnx file to write")
    args = parser.parse_args(argv)
    if Path(args.out).suffix != ".onnx":
        print(f"error: --out={args.out} is not allowed; allowed: a path ending in .onnx",
              file=sys.stderr)
        return 2
    try:
        meta = export_onnx(args.policy, args.out, args.config)
    except Exception as error:  # any load/export failure is one line at the CLI boundary
        print(f"error: cannot export the policy: {' '.join(str(error).split())}",
              file=sys.stderr)
        return 2
    print(f"exported {args.policy} -> {args.out} ({meta['scenario']}, obs={meta['obs']}, "
          f"inputs {', '.join(meta['inputs'])})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
