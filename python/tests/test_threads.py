"""The GIL is released while the library works: two Python threads remesh
at once, and each result equals the sequential one."""

import threading

import numpy as np

import hquad


def test_two_threads_equal_the_sequential_results(sample, sample_constraints_path):
    V, F = sample
    jobs = [
        dict(constraints=sample_constraints_path, target_vertices=900),
        dict(target_vertices=600, conforming=True),
    ]
    sequential = [hquad.remesh(V, F, **kw) for kw in jobs]
    results = [None, None]
    errors = []
    inside = threading.Barrier(2)

    def run(k):
        try:
            inside.wait(timeout=60)
            results[k] = hquad.remesh(V, F, **jobs[k])
        except BaseException as e:  # reported below, not swallowed
            errors.append(e)

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=600)
    assert not errors
    for got, want in zip(results, sequential):
        assert np.array_equal(got.V, want.V)
        assert np.array_equal(got.face_offsets, want.face_offsets)
        assert np.array_equal(got.face_indices, want.face_indices)


def test_gil_is_released_during_the_work(sample):
    # While a remesh runs, another Python thread keeps running: it counts
    # progress calls it did not make and ticks of its own.
    V, F = sample
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    before = []
    calls = []
    hquad.remesh(V, F, target_vertices=900, progress=lambda s, sec: (calls.append(s), before.append(len(ticks))))
    stop.set()
    t.join()
    # the ticker ran while the library worked: behind a held GIL it could
    # tick about once per callback at most (55 calls here; about 500 ticks
    # with the GIL released)
    assert before[-1] - before[0] >= 3 * len(before), (len(before), before[-1] - before[0])
