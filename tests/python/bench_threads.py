"""Benchmark: one cage build against two builds on two Python threads at once, and how fast
the main Python thread runs while a build works on another thread (the GIL is released
during library calls, so it runs at about its full rate). Prints wall times and ratios.
With the library's shared pool a build already uses every core, so two builds at once take
about (one build's parallel speedup) times as long as one, whatever the GIL does. With one
worker per Python thread (`cagecast.set_worker_threads(1)`, the setting for a host that runs
its own threads) each build has a core: two at once take about as long as one, and would
take twice as long if the GIL were held.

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


def build(workers=0):
    cagecast.set_worker_threads(workers)
    cage = cagecast.Cage.build(skin, rig, ends, options)
    cage.repair(skin)


def best_of(runs, work):
    times = []
    for _ in range(runs):
        started = time.perf_counter()
        work()
        times.append(time.perf_counter() - started)
    return min(times)


def two_threads(workers):
    threads = [threading.Thread(target=build, args=(workers,)) for _ in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()


for workers, label in [(0, "shared pool"), (1, "one worker per Python thread")]:
    one = best_of(3, lambda w=workers: build(w))
    two = best_of(3, lambda w=workers: two_threads(w))
    print(f"{label}: one build + repair (12,12,6): {one:.3f} s; two on two threads at once: "
          f"{two:.3f} s; ratio {two / one:.2f}")
cagecast.set_worker_threads(0)


def loop_rate(seconds):
    count, started = 0, time.perf_counter()
    while time.perf_counter() - started < seconds:
        count += 1
    return count / seconds


alone = loop_rate(0.5)
finished = threading.Event()
worker = threading.Thread(target=lambda: (build(), finished.set()))
started = time.perf_counter()
worker.start()
count = 0
while not finished.is_set():
    count += 1
worker.join()
rate = count / (time.perf_counter() - started)
print(f"main thread's loop rate while a build runs on another thread: {rate / alone:.2f} of "
      f"its rate alone (near 0 if the GIL were held)")
