"""``wam.stages``: stages run on a few slots, one folder's stages in order, failures stop all."""

from __future__ import annotations

import sys
import time
from pathlib import Path

import pytest

from wam.stages import Stage, join, run_stages


def _append(path: Path, text: str, sleep: float = 0.0) -> list[str]:
    """``python`` arguments that append ``text`` (a start and an end mark) to ``path``."""
    code = (f"import time; p = open({str(path)!r}, 'a'); p.write('<{text} '); p.flush(); "
            f"time.sleep({sleep}); p.write('{text}> '); p.close()")
    return ["-c", code]


def test_two_slots_overlap_and_one_folder_runs_in_order(tmp_path: Path) -> None:
    trace = tmp_path / "trace.txt"
    stages = [Stage("a", _append(trace, "a1", 1.5), folder="A"),
              Stage("a", _append(trace, "a2", 0.0), folder="A"),
              Stage("b", _append(trace, "b", 0.0))]
    timings: dict[str, float] = {}
    run_stages(stages, 2, timings, tmp_path, tmp_path / "logs")
    marks = trace.read_text().split()
    assert marks.index("a1>") < marks.index("<a2")  # same folder: one after the other
    assert marks.index("<b") < marks.index("a1>")   # another stage ran beside a1
    assert set(timings) == {"a", "b"} and timings["a"] >= 1.5
    assert len(list((tmp_path / "logs").glob("*.log"))) == 3


def test_one_slot_runs_in_order_and_then_adds_stages(tmp_path: Path) -> None:
    trace = tmp_path / "trace.txt"
    group = [Stage("g", _append(trace, f"g{i}")) for i in range(3)]
    later = [Stage("after", _append(trace, "after"))]
    stages = [*join(group, lambda: later), Stage("last", _append(trace, "last"))]
    run_stages(stages, 1, {}, tmp_path)
    assert trace.read_text().split() == ["<g0", "g0>", "<g1", "g1>", "<g2", "g2>", "<last",
                                         "last>", "<after", "after>"]


def test_join_of_nothing_gives_the_later_stages_at_once() -> None:
    later = [Stage("x", ["-c", "pass"])]
    assert join([], lambda: later) is later


def test_a_failed_stage_stops_the_chain_and_names_its_log(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    slow = Stage("slow", ["-c", "import time; time.sleep(30)"])
    bad = Stage("bad", ["-c", "import sys; print('the reason'); sys.exit(3)"])
    t0 = time.perf_counter()
    with pytest.raises(SystemExit, match=r"stage 'bad' failed with exit code 3 \(log: .*bad\.log"):
        run_stages([slow, bad, Stage("never", ["-c", "pass"])], 2, {}, tmp_path,
                   tmp_path / "logs")
    assert time.perf_counter() - t0 < 20  # the slow one was stopped, not waited for
    assert "the reason" in capsys.readouterr().err
    assert not any("never" in p.name for p in (tmp_path / "logs").iterdir())


@pytest.mark.parametrize(("jobs", "logs"), [(0, None), (2, None)])
def test_bad_jobs_are_refused(tmp_path: Path, jobs: int, logs: Path | None) -> None:
    with pytest.raises(ValueError, match="jobs"):
        run_stages([Stage("x", ["-c", "pass"])], jobs, {}, tmp_path, logs)


def test_stages_run_with_this_interpreter(tmp_path: Path) -> None:
    out = tmp_path / "exe.txt"
    run_stages([Stage("x", ["-c", f"import sys; open({str(out)!r}, 'w').write(sys.executable)"])],
               1, {}, tmp_path)
    assert out.read_text() == sys.executable
