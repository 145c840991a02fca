"""The GIL is released while the library computes, and concurrent calls give the results
of sequential ones."""

import threading
import time

import numpy as np

import cloudcurve


def test_other_threads_run_during_a_reconstruction():
    pts = cloudcurve.generate("spiral", n=20000, seed=1).points
    done = threading.Event()
    out = {}

    def work():
        out["rec"] = cloudcurve.reconstruct(pts)
        done.set()

    worker = threading.Thread(target=work)
    start = time.perf_counter()
    worker.start()
    ticks = 0
    while not done.is_set():
        ticks += 1  # Python bytecode on this thread: runs only while the worker holds no GIL
        time.sleep(0.001)
    worker.join()
    elapsed = time.perf_counter() - start
    assert out["rec"].input_points == 20000
    # Holding the GIL for the whole call would leave this thread a tick or two; released, it
    # ticks about once per millisecond (allow a loaded machine a tenth of that).
    assert ticks >= max(10, 0.1 * elapsed * 1000), (ticks, elapsed)


def test_concurrent_calls_match_sequential_ones():
    clouds = [cloudcurve.generate(s, n=1500, seed=2).points for s in ("spiral", "ellipse", "helix", "trefoil")]
    sequential = [cloudcurve.reconstruct(c).to_json() for c in clouds]
    results = [None] * len(clouds)

    def work(i):
        results[i] = cloudcurve.reconstruct(clouds[i]).to_json()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(clouds))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == sequential
    assert np.all([r is not None for r in results])
