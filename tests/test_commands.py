"""``python -m wam`` lists every command, and each follows its kind's convention."""

from __future__ import annotations

import importlib
import importlib.util
import re
from pathlib import Path

import pytest

from wam import commands
from wam.reproduce.__main__ import legacy_preset

PACKAGE = Path(__file__).resolve().parent.parent / "wam"
CONF = PACKAGE.parent / "conf"


def _source(module: str) -> str:
    spec = importlib.util.find_spec(module)
    assert spec is not None and spec.origin is not None, module
    return Path(spec.origin).read_text(encoding="utf-8")


def _runnable_modules() -> set[str]:
    """Every module of ``wam`` that ``python -m`` runs (a ``__main__`` guard or ``__main__.py``),
    but ``wam/__main__.py``, the listing itself."""
    found = set()
    for path in PACKAGE.rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        if path.name == "__main__.py" or re.search(r'^if __name__ == "__main__":', text, re.M):
            found.add(".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts))
    return found - {"wam.__main__"}


def test_every_runnable_module_is_listed() -> None:
    assert {c.module for c in commands.COMMANDS} == _runnable_modules()


@pytest.mark.parametrize("command", commands.COMMANDS, ids=lambda c: c.usage)
def test_command_follows_its_kind(command: commands.Command) -> None:
    assert command.kind in commands.KINDS
    source = _source(command.module)
    if command.kind == "hydra":
        match = re.search(r'@hydra\.main\(config_path="\.\./conf", config_name="(\w+)"', source)
        assert match, f"{command.module} has no @hydra.main on conf/"
        assert (CONF / f"{match.group(1)}.yaml").is_file()
        assert "run_checked(main" in source, "bad overrides must be one line (wam.cli)"
        assert "argparse" not in source
    else:
        assert "from wam.commands import ArgumentParser" in source and "hydra" not in source
        assert "argparse.ArgumentParser(" not in source
    spelled = command.usage.removeprefix("python -m ").split()[0]
    assert command.module in (spelled, f"{spelled}.__main__") or \
        command.usage.endswith(command.module.rsplit(".", 1)[1])


@pytest.mark.parametrize("command", [c for c in commands.COMMANDS if c.kind == "argparse"],
                         ids=lambda c: c.usage)
def test_argparse_error_is_one_line(command: commands.Command,
                                    capsys: pytest.CaptureFixture[str]) -> None:
    main = importlib.import_module(command.module).main
    with pytest.raises(SystemExit) as info:
        main(["--no-such-option"])
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    prog = command.usage
    assert len(err) == 1 and err[0].startswith(f"{prog}: error: ") and err[0].endswith("--help)")


def test_listing_shows_every_command(capsys: pytest.CaptureFixture[str]) -> None:
    assert commands.main([]) == 0
    out = capsys.readouterr().out
    for command in commands.COMMANDS:
        assert re.search(rf"^  {re.escape(command.usage)} +\[{command.kind}\]", out, re.M)


def test_listing_refuses_arguments(capsys: pytest.CaptureFixture[str]) -> None:
    assert commands.main(["run"]) == 2
    assert capsys.readouterr().err.startswith("error: python -m wam takes no arguments")


def test_legacy_preset_is_the_argparse_flag(capsys: pytest.CaptureFixture[str]) -> None:
    assert legacy_preset(["preset=smoke", "--runs", "x"]) == ["--preset=smoke", "--runs", "x"]
    assert "spelled --preset=smoke" in capsys.readouterr().err
    assert legacy_preset(["--preset", "smoke", "--check"]) == ["--preset", "smoke", "--check"]
    assert capsys.readouterr().err == ""
