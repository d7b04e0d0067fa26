"""One-off extraction of the paper's reported numbers into wam/report/paper_reference.json.

Kept for provenance only; the package never imports this script and never reads the paper at
run time. Usage::

    python tools/extract_paper_reference.py PAPER.txt [--out wam/report/paper_reference.json]

PAPER.txt is the concatenated LaTeX source of Yuan et al., ICRA 2019, where each file starts at a
line ``%% file: NAME``. Extracted:

* Table II (``tab:evaluation``, includes/experiments.tex): success rate mean ± std in percent.
  The floating row is commented out in the table (and the paragraph mentioning it is commented
  out too), so only its mean (100 %) is kept, with std null.
* Fig. 6b (images/evalu_writheinter.tex): the ``\\addplot[area legend ...]`` polygon is the 95 %
  CI band (lower edge with increasing x, then the upper edge traversed backwards); the
  ``\\addplot [color=mycolor1]`` table is the mean online-evaluation linking number.
* Fig. 7 (``fig:holding``): the Gamma_U subcaptions of the example holds per humanoid model
  ((a)-(c) standard, (d) slim, (e) stout, (f) floating).
* Fig. 8 (images/test_noisy.tex): four CI bands (``fill=mycolorN``) and four mean curves
  (``color=mycolorN``) each followed by ``\\addlegendentry{sigma}``; bands are matched to curves
  by colour.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

SOURCE = (
    "Yuan et al., ICRA 2019, LaTeX source: Table II (tab:evaluation), "
    "images/evalu_writheinter.tex (Fig. 6b), images/test_noisy.tex (Fig. 8); "
    "hold examples: Fig. 7 (fig:holding) subcaptions"
)

_HOLD_LABELS = {
    "w=15": "standard",
    "w=17": "standard",
    "w=19": "standard",
    "slim": "slim",
    "fat": "stout",
    "floating": "floating",
}

_ROW = re.compile(r"^\s*([-+0-9.eE]+)\s+([-+0-9.eE]+)\s*\\\\\s*$")


def split_files(text: str) -> dict[str, str]:
    """Split the concatenated source into {file name: content}."""
    files: dict[str, str] = {}
    name = None
    lines: list[str] = []
    for line in text.splitlines():
        m = re.match(r"^%% file: (.+?)\s*$", line)
        if m:
            if name is not None:
                files[name] = "\n".join(lines)
            name, lines = m.group(1), []
        else:
            lines.append(line)
    if name is not None:
        files[name] = "\n".join(lines)
    return files


def _rows(block: str) -> list[tuple[float, float]]:
    """Numeric (x, y) rows of a pgfplots ``table[row sep=crcr]`` body."""
    out = []
    for line in block.splitlines():
        m = _ROW.match(line)
        if m:
            out.append((float(m.group(1)), float(m.group(2))))
    return out


def parse_table2(experiments: str) -> dict:
    """Success rates (percent) of Table II."""
    table = re.search(r"\\begin\{table\}.*?\\label\{tab:evaluation\}", experiments, re.S)
    if table is None:
        raise ValueError("Table II (tab:evaluation) not found")
    body = table.group(0)
    row = re.compile(
        r"^(%\s*)?(Standard|Slim|Stout|Floating)\s*&\s*\$([0-9.]+)\\%\\pm([0-9.]+)\\%\$", re.M
    )
    out: dict[str, dict] = {}
    for m in row.finditer(body):
        commented, name, mean, std = m.group(1), m.group(2).lower(), m.group(3), m.group(4)
        if commented:
            out[name] = {
                "mean": float(mean),
                "std": None,
                "note": "text only",
                "detail": "row commented out in Table II; only the mean is used",
            }
        else:
            out[name] = {"mean": float(mean), "std": float(std)}
    for name in ("standard", "slim", "stout"):
        if name not in out:
            raise ValueError(f"Table II row {name!r} not found")
    if "floating" not in out:
        out["floating"] = {"mean": 100.0, "std": None, "note": "text only"}
    return out


def parse_holds(experiments: str) -> dict[str, list[float]]:
    """Linking numbers of the example holds in Fig. 7 (subcaptions), per humanoid model."""
    pat = re.compile(
        r"\\caption\{\$\\Gamma_\{\\mathrm\{U\}\}=([0-9.]+)\$\}\s*\\label\{fig:([^}]+)\}"
    )
    out: dict[str, list[float]] = {}
    for m in pat.finditer(experiments):
        model = _HOLD_LABELS.get(m.group(2))
        if model is not None:
            out.setdefault(model, []).append(float(m.group(1)))
    if set(out) != set(_HOLD_LABELS.values()):
        raise ValueError(f"Fig. 7 subcaptions incomplete: {sorted(out)}")
    return out


def split_band(points: list[tuple[float, float]]) -> tuple[list[float], list[float], list[float]]:
    """Split a closed CI polygon into (x, lower, upper): lower edge forward, upper backwards."""
    turn = next((i for i in range(1, len(points)) if points[i][0] <= points[i - 1][0]), len(points))
    lower = points[:turn]
    upper = points[turn:][::-1]
    if [p[0] for p in lower] != [p[0] for p in upper]:
        raise ValueError("band polygon edges do not share x values")
    return [p[0] for p in lower], [p[1] for p in lower], [p[1] for p in upper]


def _area_blocks(tex: str) -> list[tuple[str, list[tuple[float, float]]]]:
    pat = re.compile(
        r"\\addplot\[area legend[^\]]*fill=(\w+)[^\]]*\]\s*table.*?\{(.*?)\}--cycle;", re.S
    )
    return [(m.group(1), _rows(m.group(2))) for m in pat.finditer(tex)]


def _line_blocks(tex: str) -> list[tuple[str, list[tuple[float, float]], str | None]]:
    pat = re.compile(
        r"\\addplot \[color=(\w+)\]\s*table\[row sep=crcr\]\{%(.*?)\};"
        r"(\s*\\addlegendentry\{([^}]*)\})?",
        re.S,
    )
    return [(m.group(1), _rows(m.group(2)), m.group(4)) for m in pat.finditer(tex)]


def parse_fig6b(tex: str) -> dict:
    """Online evaluation mean and 95 % CI band (Fig. 6b)."""
    bands = _area_blocks(tex)
    lines = _line_blocks(tex)
    if len(bands) != 1 or len(lines) != 1:
        raise ValueError(f"expected 1 band and 1 curve in Fig. 6b, got {len(bands)}/{len(lines)}")
    bx, lo, up = split_band(bands[0][1])
    return {
        "episodes": [int(x) for x, _ in lines[0][1]],
        "linking": [y for _, y in lines[0][1]],
        "band_episodes": [int(x) for x in bx],
        "band_lower": lo,
        "band_upper": up,
    }


def parse_fig8(tex: str) -> dict:
    """Mean linking per step and 95 % CI per noise level sigma (Fig. 8)."""
    bands = {colour: split_band(pts) for colour, pts in _area_blocks(tex)}
    out: dict[str, dict] = {}
    for colour, pts, legend in _line_blocks(tex):
        if legend is None:
            raise ValueError(f"curve {colour} has no legend entry")
        bx, lo, up = bands[colour]
        steps = [int(x) for x, _ in pts]
        if steps != [int(x) for x in bx]:
            raise ValueError(f"band and curve steps differ for {colour}")
        out[f"{float(legend):.1f}"] = {
            "steps": steps,
            "linking": [y for _, y in pts],
            "lower": lo,
            "upper": up,
        }
    return dict(sorted(out.items(), key=lambda kv: float(kv[0])))


def extract(text: str) -> dict:
    """Build the paper_reference.json dictionary from the concatenated LaTeX source."""
    files = split_files(text)
    return {
        "source": SOURCE,
        "success": parse_table2(files["includes/experiments.tex"]),
        "online_eval": parse_fig6b(files["images/evalu_writheinter.tex"]),
        "noise": parse_fig8(files["images/test_noisy.tex"]),
        "holds_examples": parse_holds(files["includes/experiments.tex"]),
    }


def main(argv: list[str] | None = None) -> int:
    """CLI entry point."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("paper", type=Path, help="concatenated LaTeX source of the paper")
    parser.add_argument(
        "--out",
        type=Path,
        default=Path(__file__).resolve().parents[1] / "wam" / "report" / "paper_reference.json",
    )
    args = parser.parse_args(argv)
    ref = extract(args.paper.read_text(encoding="utf-8"))
    args.out.write_text(json.dumps(ref, indent=1) + "\n", encoding="utf-8")
    s0, s3 = ref["noise"]["0.0"]["linking"][10], ref["noise"]["0.3"]["linking"][10]
    print(f"wrote {args.out}: sigma=0 step10={s0}, sigma=0.3 step10={s3}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
