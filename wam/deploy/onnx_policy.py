"""A holding policy exported to ONNX, run with onnxruntime: no torch on the robot computer.

``python -m wam.deploy export`` (``wam.deploy.export``) writes the deterministic actor of a
trained run as one ONNX graph::

    inputs   <key> (1, *shape) float32 per observation key (sorted, e.g. laplacian, writhe),
             h (layers, 1, hidden), c (layers, 1, hidden) float32: the LSTM state
    outputs  action (1, 14) float32: the Tanh mean head (the deterministic action),
             h_out, c_out: the LSTM state after this step

The graph is the policy's own modules traced end to end (features extractor, with whatever
preprocessing it holds, LSTM, actor latent, mean head), so it computes what
``RecurrentPPO.predict(..., deterministic=True)`` computes. Everything the controller needs to
rebuild observations from measurements rides in the file as ONNX ``metadata_props``: one key
``METADATA_KEY`` whose value is a JSON object with the fields ``SETTINGS`` (scenario, obs
mode, action scale, Laplacian graph mode, action parameterisation ``action``, episode length
``max_steps``; a file exported before a field existed gets ``ADDED_SETTINGS``) and ``format``,
``inputs``, ``lstm_layers``, ``lstm_hidden``, ``source``. One file is the whole deployment.

``OnnxPolicy`` has the part of ``RecurrentPPO``'s interface ``HoldingController`` uses
(``observation_space``, ``predict``), so ``HoldingController.load("policy.onnx")`` runs it
unchanged. This module imports numpy, gymnasium and onnxruntime only.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from gymnasium import spaces

METADATA_KEY = "wam"
"""The ``metadata_props`` key holding the JSON settings."""
FORMAT = 1
"""Version of the input/output/metadata layout; bumped when it changes."""
SETTINGS = ("scenario", "obs", "action_scale", "laplacian_graph", "action", "max_steps")
"""Fields of the metadata that ``HoldingController`` needs besides the graph itself."""
ADDED_SETTINGS = {"action": "delta"}
"""Fields of ``SETTINGS`` added after policies were first exported (in the same ``FORMAT``),
with the value the older files meant: a file without ``action`` has delta actions."""
STATE_INPUTS = ("h", "c")
STATE_OUTPUTS = ("h_out", "c_out")
ACTION_OUTPUT = "action"


def _require_onnxruntime() -> Any:
    try:
        import onnxruntime
    except ImportError:
        raise ImportError("running an .onnx policy needs onnxruntime: "
                          "pip install -e '.[deploy]'") from None
    return onnxruntime


def parse_metadata(meta: Mapping[str, str], source: str) -> dict[str, Any]:
    """The checked settings of an exported policy from its ``metadata_props``.

    Args:
        meta: the model's custom metadata (key → string).
        source: the file name, for the error messages.

    Returns:
        The decoded JSON object (``SETTINGS`` fields typed: ``action_scale`` float,
        ``max_steps`` int, the rest str; a field of ``ADDED_SETTINGS`` the file lacks has the
        value older files meant).

    Raises:
        ValueError: missing or unreadable metadata, another format version, a missing field.
    """
    if METADATA_KEY not in meta:
        raise ValueError(f"{source} has no {METADATA_KEY!r} metadata; export the policy with "
                         f"python -m wam.deploy export --policy RUN_DIR --out FILE.onnx")
    try:
        data = json.loads(meta[METADATA_KEY])
    except json.JSONDecodeError as err:
        raise ValueError(f"{source}: metadata {METADATA_KEY!r} is not JSON: {err}") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        found = data.get("format") if isinstance(data, dict) else None
        raise ValueError(f"{source}: metadata format={found!r} is not supported; "
                         f"allowed: {FORMAT} (re-export with this version of wam)")
    data = {**ADDED_SETTINGS, **data}
    missing = [k for k in (*SETTINGS, "inputs") if k not in data]
    if missing:
        raise ValueError(f"{source}: metadata misses {missing[0]!r}; required: "
                         f"{', '.join((*SETTINGS, 'inputs'))}")
    data["action_scale"] = float(data["action_scale"])
    data["max_steps"] = int(data["max_steps"])
    for key in ("scenario", "obs", "laplacian_graph", "action"):
        data[key] = str(data[key])
    return data


class OnnxPolicy:
    """An exported recurrent actor run with onnxruntime, with ``RecurrentPPO.predict``'s call.

    Args:
        path: the ``.onnx`` file written by ``wam.deploy.export``.
        threads: onnxruntime intra-op threads (1 suits one small policy per control step).

    Attributes:
        settings: the metadata (see ``parse_metadata``).
        observation_space: ``spaces.Dict`` of the graph's observation inputs.
    """

    def __init__(self, path: str | Path, threads: int = 1) -> None:
        ort = _require_onnxruntime()
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"policy {path} not found")
        options = ort.SessionOptions()
        options.intra_op_num_threads = threads
        options.inter_op_num_threads = 1
        self.session = ort.InferenceSession(str(path), options,
                                            providers=["CPUExecutionProvider"])
        self.settings = parse_metadata(self.session.get_modelmeta().custom_metadata_map,
                                       str(path))
        inputs = {i.name: i for i in self.session.get_inputs()}
        keys = [str(k) for k in self.settings["inputs"]]
        expected = [*keys, *STATE_INPUTS]
        if sorted(inputs) != sorted(expected):
            raise ValueError(f"{path}: graph inputs {sorted(inputs)} do not match the metadata "
                             f"{sorted(expected)}")
        self.keys = keys
        self.observation_space = spaces.Dict({
            k: spaces.Box(-np.inf, np.inf, tuple(int(d) for d in inputs[k].shape[1:]),
                          np.float32) for k in keys})
        self.state_shape = tuple(int(d) for d in inputs["h"].shape)
        self.output_names = [ACTION_OUTPUT, *STATE_OUTPUTS]

    def initial_state(self) -> tuple[np.ndarray, np.ndarray]:
        """The cleared LSTM state ``(h, c)`` of a new episode (zeros, as sb3-contrib's)."""
        return (np.zeros(self.state_shape, np.float32), np.zeros(self.state_shape, np.float32))

    def predict(self, observation: Mapping[str, np.ndarray],
                state: tuple[np.ndarray, np.ndarray] | None = None,
                episode_start: np.ndarray | None = None,
                deterministic: bool = True) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray]]:
        """One step of the actor, as ``RecurrentPPO.predict`` for one (non-vector) observation.

        Args:
            observation: ``{key: array of the key's shape}``.
            state: ``(h, c)`` from the previous call, or None for a new episode.
            episode_start: ``[True]`` clears ``state`` first (the episode's first step).
            deterministic: must be True: the file holds the mean head only.

        Returns:
            The action ``(14,)`` clipped to ``[-1, 1]`` (as SB3 clips to the action space) and
            the new state ``(h, c)``.
        """
        if not deterministic:
            raise ValueError("deterministic=False is not supported; allowed: True (the "
                             "exported actor has the mean head only)")
        if state is None or (episode_start is not None and bool(np.asarray(episode_start)[0])):
            state = self.initial_state()
        feed = {k: np.asarray(observation[k], dtype=np.float32)[None] for k in self.keys}
        feed.update(zip(STATE_INPUTS, state, strict=True))
        action, h, c = self.session.run(self.output_names, feed)
        return np.clip(action[0], -1.0, 1.0), (h, c)
