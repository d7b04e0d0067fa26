"""The command-line boundary of the Hydra entry points: one line, exit 2, nothing written.

Hydra reports a bad group option (``obs=foo``) or a type error (``train.episodes=abc``) in
several lines, and accepts a new key (``+algo.lr=0``) that nothing reads. ``precheck``
composes the command line itself, exactly as Hydra will (same search path, ``--config-dir``,
``--config-name``; each value of a ``-m`` sweep on its own), before Hydra's main runs: any
composition error, any key outside the typed schema, and any value the command's ``validate``
(``wam.config``: ``validate``, ``validate_eval``, ``validate_transport``) refuses becomes
``error: KEY=VALUE ...; allowed: ...`` on stderr and exit code 2.

The schemas it checks against and their ``validate`` functions live in ``wam.config`` (the one
home of every schema); this module imports nothing of ``wam``.
"""

from __future__ import annotations

import os
import re
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

CONF_DIR = Path(__file__).resolve().parent.parent / "conf"


class CommandLineError(ValueError):
    """A command line that does not compose or validate (one-line message)."""


def _one_line(text: object) -> str:
    return " ".join(str(text).split())


def _text(err: BaseException) -> str:
    """The message of ``err`` and of its causes."""
    parts = []
    while err is not None:
        parts.append(str(err))
        err = err.__cause__  # type: ignore[assignment]
    return "\n".join(parts)


def _named(err: Exception, overrides: list[str]) -> str | None:
    """The override the error is about: the one with the longest key its message names."""
    text = _text(err)
    keys = [(o.split("=", 1)[0].lstrip("+~"), o) for o in overrides]
    named = [(len(k), o) for k, o in keys if re.search(rf"'{re.escape(k)}'|\b{re.escape(o)}\b",
                                                         text)]
    return max(named)[1] if named else None


TYPE_NAMES = {"Integer": "an integer", "Float": "a number", "String": "a string"}


def _keys_at(schema: type, override: str) -> str:
    """The schema's keys beside the key of ``override`` (``algo.lr=0``: those of ``algo``)."""
    parent = override.split("=", 1)[0].lstrip("+~").rpartition(".")[0]
    node = OmegaConf.structured(schema)
    known = OmegaConf.select(node, parent) if parent else node
    return ", ".join(map(str, known.keys())) if isinstance(known, DictConfig) else "the schema"


def _composition_error(err: Exception, override: str | None, schema: type) -> str:
    """Hydra's (multi-line) composition message as ``KEY=VALUE ...; allowed: ...``."""
    text = _text(err)
    options = re.search(r"Available options in '[^']*':\n((?:\t\S+\n?)+)", text)
    allowed = ", ".join(options.group(1).split()) if options else ""
    missing = re.search(r"In '[^']*': Could not find '([^']*)'", text) or \
        re.search(r"Could not find '([^']*)'", text)
    if options and missing:
        group, _, value = missing.group(1).rpartition("/")
        return f"{group}={value} is not an option of {group}; allowed: {allowed}"
    where = override or "the command line"
    if re.search(r"Key '[^']+' not in '[^']+'", text) and override:
        return f"{where} is not a known key; allowed: {_keys_at(schema, override)}"
    if typed := re.search(r"could not be converted to (\w+)", text):
        kind = TYPE_NAMES.get(typed.group(1), f"a {typed.group(1)} value")
        return f"{where} is not {kind}; allowed: {kind}"
    if "not a valid bool" in text:
        return f"{where} is not a boolean; allowed: true, false"
    cause = err.__cause__ if isinstance(err.__cause__, OmegaConfBaseException) else err
    detail = str(cause).splitlines()[0] if str(cause) else type(cause).__name__
    return f"{where}: {_one_line(detail)}; allowed: see conf/ and the schema in wam/"


def _unknown_key(cfg: DictConfig, schema: type) -> str | None:
    """The first key of ``cfg`` outside ``schema`` (``+key=value`` adds one), as an error."""
    known = OmegaConf.to_container(OmegaConf.structured(schema))
    given = OmegaConf.to_container(cfg, resolve=False)

    def walk(have: Any, want: Any, prefix: str) -> str | None:
        if not (isinstance(have, dict) and isinstance(want, dict)) or not want:
            return None  # a leaf, or an open mapping (a ``dict[str, Any]`` field)
        for key, value in have.items():
            if key not in want:
                return (f"{prefix}{key}={value} is not a known key; allowed: "
                        f"{', '.join(map(str, want))}")
            problem = walk(value, want[key], f"{prefix}{key}.")
            if problem:
                return problem
        return None

    return walk(given, known, "")


def _variants(overrides: list[str]) -> list[list[str]]:
    """The override lists to compose: each value of every sweep override in turn (the other
    sweeps at their first value), or the overrides themselves when nothing sweeps. An
    ``interval(a,b)`` (the search range of an optimising sweeper, ``hydra/sweeper=optuna``) is
    checked at both ends."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.core.override_parser.types import IntervalSweep

    parsed = OverridesParser.create().parse_overrides(overrides)
    choices: list[list[str]] = []
    for text, o in zip(overrides, parsed, strict=True):
        if o.is_sweep_override() and not o.is_hydra_override():
            key = o.get_key_element()
            value = o.value()
            if isinstance(value, IntervalSweep):  # an optimising sweeper's range: both ends
                choices.append([f"{key}={value.start}", f"{key}={value.end}"])
            else:
                choices.append([f"{key}={v}" for v in o.sweep_string_iterator()])
        else:
            choices.append([text])
    firsts = [c[0] for c in choices]
    out = [firsts]
    for i, values in enumerate(choices):
        out += [firsts[:i] + [v] + firsts[i + 1:] for v in values[1:]]
    return out


def _first_of_range(overrides: list[str]) -> list[str]:
    """``seed=a-b`` (the range sweeper's syntax) as ``seed=a``, so the rest can be validated."""
    return [re.sub(r"^seed=(\d+)-\d+$", r"seed=\1", o) for o in overrides]


def precheck(argv: Sequence[str], config_name: str, schema: type,
             validate: Callable[[DictConfig], Any] | None = None,
             config_dir: Path = CONF_DIR) -> None:
    """Compose (and validate) the command line as Hydra will; raise ``CommandLineError``.

    Args:
        argv: the arguments after the program name.
        config_name: the entry point's primary config (``--config-name`` overrides it).
        schema: the typed schema every key must belong to.
        validate: a check of the composed config that raises ``ValueError`` (``wam.run``).
        config_dir: the entry point's config folder.

    Raises:
        CommandLineError: the first problem, as one line.
    """
    from hydra._internal.hydra import Hydra
    from hydra._internal.utils import create_config_search_path, get_args_parser
    from hydra.core.global_hydra import GlobalHydra
    from hydra.errors import HydraException
    from hydra.types import RunMode

    args = get_args_parser().parse_args(list(argv))
    if args.help or args.hydra_help or args.cfg or args.info or args.shell_completion:
        return  # Hydra's own informational modes
    if not _parses(args.overrides):
        raise CommandLineError(_syntax_error(args.overrides))
    overrides = list(args.overrides)
    search = create_config_search_path(str(config_dir))
    if args.config_dir is not None:
        extra = os.path.abspath(args.config_dir)
        if not os.path.isdir(extra):
            raise CommandLineError(f"--config-dir={args.config_dir} is not a folder; "
                                   f"allowed: an existing folder of configs")
        search.prepend(provider="command-line", path=f"file://{extra}")
    GlobalHydra.instance().clear()
    hydra = Hydra.create_main_hydra2(task_name="precheck", config_search_path=search)
    try:
        for variant in _variants(overrides):
            try:
                cfg = hydra.compose_config(args.config_name or config_name,
                                           _first_of_range(variant), run_mode=RunMode.RUN)
            except (HydraException, OmegaConfBaseException) as err:
                message = _composition_error(err, _named(err, variant), schema)
                raise CommandLineError(message) from None
            cfg = OmegaConf.masked_copy(cfg, [str(k) for k in cfg if k != "hydra"])
            problem = _unknown_key(cfg, schema)
            if problem:
                raise CommandLineError(problem)
            if validate is not None:
                try:
                    validate(cfg)
                except ValueError as err:
                    raise CommandLineError(_one_line(err)) from None
    finally:
        GlobalHydra.instance().clear()


def _parses(overrides: list[str]) -> bool:
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException

    try:
        OverridesParser.create().parse_overrides(overrides)
    except HydraException:
        return False
    return True


def _syntax_error(overrides: list[str]) -> str:
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException

    for o in overrides:
        try:
            OverridesParser.create().parse_override(o)
        except HydraException as err:
            return (f"{o} cannot be parsed ({_one_line(str(err).splitlines()[0])}); "
                    f"allowed: KEY=VALUE, quote values with special characters")
    return "the overrides cannot be parsed; allowed: KEY=VALUE"


def run_checked(main: Callable[[], Any], config_name: str, schema: type,
                validate: Callable[[DictConfig], Any] | None = None) -> None:
    """``precheck`` ``sys.argv``, then call the Hydra ``main``; exit 2 with one line on error.

    Args:
        main: the ``@hydra.main`` function.
        config_name: its primary config.
        schema: its typed schema.
        validate: as for ``precheck``.
    """
    try:
        precheck(sys.argv[1:], config_name, schema, validate)
    except CommandLineError as err:
        print(f"error: {err}", file=sys.stderr)
        sys.exit(2)
    main()
