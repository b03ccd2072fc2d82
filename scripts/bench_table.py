#!/usr/bin/env python3
"""Prints the Markdown tables of BENCHMARKS.md from criterion's saved estimates
(target/criterion/**/new/estimates.json, written by `cargo bench -p deformseg`): medians only."""
import json
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent / "target" / "criterion"
# Paper, Table 1: total seconds on an Intel Core 3.40 GHz PC, Matlab.
PAPER = {"Michael": 2.1, "Gorilla": 1.9, "Camel": 3.3, "Horse": 0.5, "Face1": 565.8, "Face2": 1128.9}
STAGES = ["1 OBJ parsing (parallel)", "2 strain", "3 normalisation (eq. 1)", "4 D_f (eq. 2)",
          "5 D_s (eq. 3)", "6 Algorithm 1 and merge", "7 end to end"]


def median_seconds(group: str, function: str, value: str) -> float | None:
    path = ROOT / group / function / value / "new" / "estimates.json"
    if not path.exists():
        return None
    return json.loads(path.read_text())["median"]["point_estimate"] / 1e9


def fmt(seconds: float | None) -> str:
    if seconds is None:
        return "–"
    if seconds < 1e-3:
        return f"{seconds * 1e6:.1f} µs"
    if seconds < 1:
        return f"{seconds * 1e3:.2f} ms"
    return f"{seconds:.2f} s"


def stage_table() -> None:
    sizes = sorted(p.name for p in (ROOT / "stages" / STAGES[0]).iterdir() if p.name != "report")
    order = ["Michael", "Gorilla", "Camel", "Horse", "Face1", "Face2", "horse-gallop"]
    sizes.sort(key=lambda s: order.index(s.split()[0]) if s.split()[0] in order else 99)
    head = ["data (triangles × frames)"] + [s.split(" ", 1)[1] for s in STAGES] + ["paper, Table 1", "paper ÷ ours"]
    print("| " + " | ".join(head) + " |")
    print("|---" + "|---:" * (len(head) - 1) + "|")
    for size in sizes:
        name = size.split()[0]
        cells = [median_seconds("stages", stage, size) for stage in STAGES]
        paper = PAPER.get(name)
        ratio = f"{paper / cells[-1]:,.0f}×" if paper and cells[-1] else "–"
        label = size.replace("x", " × ", 1)
        print("| " + " | ".join([label] + [fmt(c) for c in cells] + [f"{paper} s" if paper else "–", ratio]) + " |")


def throughput_table() -> None:
    for group in sorted(p.name for p in ROOT.iterdir() if p.name.startswith("obj ")):
        for function in sorted(p.name for p in (ROOT / group).iterdir() if p.name != "report"):
            path = ROOT / group / function / "new" / "estimates.json"
            bench = ROOT / group / function / "new" / "benchmark.json"
            if not path.exists() or not bench.exists():
                continue
            seconds = json.loads(path.read_text())["median"]["point_estimate"] / 1e9
            throughput = json.loads(bench.read_text()).get("throughput") or {}
            size = throughput.get("Bytes")
            rate = f"{size / seconds / 1e6:,.0f} MB/s" if size else "–"
            print(f"| {group} | {function} | {fmt(seconds)} | {rate} |")


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "obj":
        print("| benchmark | variant | median | throughput |")
        print("|---|---|---:|---:|")
        throughput_table()
    else:
        stage_table()
