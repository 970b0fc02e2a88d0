"""Parallel evaluation backends: a local process pool (default, all cores) or Ray (clusters).

Both evaluate a picklable ``objective(vector) -> result`` over a list of vectors and return the
results in input order. Each evaluation is a pure function of its vector, so the backend does
not change the results (tests check it).
"""
from __future__ import annotations

import multiprocessing as mp
import os


class SerialBackend:
    name = "serial"

    def __init__(self, objective):
        self.objective = objective
        self.workers = 1

    def map(self, vectors) -> list:
        return [self.objective(v) for v in vectors]

    def run(self, fn, jobs) -> list:
        """``[fn(job) for job in jobs]`` (a picklable top-level ``fn``), in input order."""
        return [fn(j) for j in jobs]

    def close(self) -> None:
        pass


_WORKER_OBJECTIVE = None


def _init_worker(objective) -> None:
    global _WORKER_OBJECTIVE
    # one model thread per process: the pool provides the parallelism
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    _WORKER_OBJECTIVE = objective


def _call(v):
    return _WORKER_OBJECTIVE(v)


class LocalPoolBackend:
    name = "local"

    def __init__(self, objective, workers: int | None = None):
        self.workers = workers or os.cpu_count() or 1
        # spawn: MuJoCo and numba state never crosses a fork
        ctx = mp.get_context("spawn")
        self.pool = ctx.Pool(self.workers, initializer=_init_worker, initargs=(objective,))

    def map(self, vectors) -> list:
        return self.pool.map(_call, list(vectors), chunksize=1)

    def run(self, fn, jobs) -> list:
        """``[fn(job) for job in jobs]`` on the pool's processes (idle between generations), in input order."""
        return self.pool.map(fn, list(jobs), chunksize=1)

    def close(self) -> None:
        self.pool.close()
        self.pool.join()


class RayBackend:
    """Ray actors, each holding the objective (and so its simulation) for the whole run.

    ``address``: "local" starts a private local instance (127.0.0.1, no dashboard); otherwise
    the address of a running Ray cluster (``ray://host:10001`` or ``host:6379``).
    """

    name = "ray"

    def __init__(self, objective, address: str = "local", workers: int | None = None):
        os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
        import ray

        self.ray = ray
        self._own = False
        if not ray.is_initialized():
            if address in ("local", "", None):
                ray.init(num_cpus=workers or os.cpu_count(), include_dashboard=False, _node_ip_address="127.0.0.1",
                         log_to_driver=False, configure_logging=False)
            else:
                ray.init(address=address, log_to_driver=False)
            self._own = True
        n = workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
        self.workers = n

        @ray.remote(num_cpus=1)
        class Evaluator:
            def __init__(self, objective):
                self.objective = objective

            def evaluate(self, v):
                return self.objective(v)

        self.actors = [Evaluator.remote(objective) for _ in range(n)]

    def map(self, vectors) -> list:
        vectors = list(vectors)
        refs = [self.actors[i % len(self.actors)].evaluate.remote(v) for i, v in enumerate(vectors)]
        return self.ray.get(refs)

    def run(self, fn, jobs) -> list:
        """``[fn(job) for job in jobs]`` as Ray tasks, in input order."""
        task = self.ray.remote(num_cpus=1)(fn)
        return self.ray.get([task.remote(j) for j in jobs])

    def close(self) -> None:
        for a in self.actors:
            self.ray.kill(a)
        if self._own:
            self.ray.shutdown()


def make_backend(objective, workers: int | None = None, ray_address: str | None = None):
    if ray_address:
        return RayBackend(objective, ray_address, workers)
    if workers == 1:
        return SerialBackend(objective)
    return LocalPoolBackend(objective, workers)
