"""How calls from several Python threads share the machine (docs/python.md, "Segment arrays").

Times two `deformseg.segment` calls on the same arrays, three ways, alternating, for a number
of rounds, and prints each way's median wall time:

- one after the other, each on every core (the process's shared pool, the default);
- one after the other, each on one thread of its own (`threads=1`);
- side by side from two Python threads, each with `threads=1` (the GIL is released while the
  library computes, so they overlap).

Usage: `python python/benchmarks/threads.py FRAMES_DIR [--method auto] [--rounds 7]`, with
FRAMES_DIR any input `deformseg.read` takes (for example `deformseg demo --frames 1472
--triangles 269 --out f2`). BENCHMARKS.md gives its figures.
"""

from __future__ import annotations

import argparse
import statistics
import time
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Callable, Dict, List

import deformseg


def main() -> None:
    parser = argparse.ArgumentParser(description="Two segment calls in turn and side by side.")
    parser.add_argument("frames")
    parser.add_argument("--method", default="paper")
    parser.add_argument("--rounds", type=int, default=7)
    arguments = parser.parse_args()
    vertices, faces, _ = deformseg.read(arguments.frames)
    options: Dict[str, Any] = {"method": arguments.method}

    def call(**extra: Any) -> Any:
        return deformseg.segment(vertices, faces, **options, **extra)

    def shared_pool_in_turn() -> None:
        call()
        call()

    def own_thread_in_turn() -> None:
        call(threads=1)
        call(threads=1)

    def own_thread_side_by_side() -> None:
        with ThreadPoolExecutor(max_workers=2) as pool:
            for future in [pool.submit(call, threads=1) for _ in range(2)]:
                future.result()

    ways: Dict[str, Callable[[], None]] = {
        "two calls in turn, every core each": shared_pool_in_turn,
        "two calls in turn, threads=1 each": own_thread_in_turn,
        "two calls side by side, threads=1 each": own_thread_side_by_side,
    }
    call()  # warm-up: the pool, the allocator, the pages of the arrays
    times: Dict[str, List[float]] = {name: [] for name in ways}
    for _ in range(arguments.rounds):
        for name, way in ways.items():
            start = time.perf_counter()
            way()
            times[name].append(time.perf_counter() - start)
    print(f"{arguments.frames}: {vertices.shape[0]} frames × {faces.shape[0]} triangles, "
          f"method {arguments.method}, {arguments.rounds} rounds, medians")
    for name, measured in times.items():
        print(f"  {name}: {statistics.median(measured) * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
