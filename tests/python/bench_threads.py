"""Benchmark: one cage build against two builds on two Python threads at once (the GIL is
released during library calls, so the two overlap). Prints wall times and their ratio.

    python tests/python/bench_threads.py data/makehuman
"""

import sys
import threading
import time
from pathlib import Path

import cagecast
from cagecast.files import read_obj, read_skeleton_json

data = Path(sys.argv[1] if len(sys.argv) > 1 else "data/makehuman")
polygons = read_obj(data / "template.obj")
rig_file = read_skeleton_json(data / "template.skeleton.json")
skin = cagecast.Mesh(polygons.positions, polygons.face_counts, polygons.face_indices)
rig = cagecast.Skeleton(rig_file.positions, rig_file.parents, rig_file.names)
ends = ["hand_l", "hand_r", "foot_l", "foot_r", "head"]
options = cagecast.CageOptions.with_density(12, 12, 6)


def build():
    cage = cagecast.Cage.build(skin, rig, ends, options)
    cage.repair(skin)


def best_of(runs, work):
    times = []
    for _ in range(runs):
        started = time.perf_counter()
        work()
        times.append(time.perf_counter() - started)
    return min(times)


def two_threads():
    threads = [threading.Thread(target=build) for _ in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()


one = best_of(3, build)
two = best_of(3, two_threads)
print(f"one build + repair (12,12,6): {one:.3f} s; two on two threads at once: {two:.3f} s; "
      f"ratio {two / one:.2f}")
