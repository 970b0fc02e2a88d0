"""The CMA-ES loop (pycma) in normalized coordinates, with checkpoint and resume.

    opt = CMAOptimizer(objective, x0, sigma0=0.15, seed=1, checkpoint="run.ckpt")
    result = opt.run(generations=100, backend=make_backend(objective))

``objective(z) -> result`` takes a normalized vector z in [0, 1]^n and returns an object with a
``cost`` attribute (or a float). A checkpoint after every generation holds the strategy, numpy's
global random state (pycma draws its samples from it) and the history, so a resumed run asks
for exactly the candidates an uninterrupted run would.
"""
from __future__ import annotations

import math
import pathlib
import pickle
import time
from dataclasses import dataclass, field

import numpy as np


@dataclass
class Generation:
    index: int
    best: float
    median: float
    sigma: float
    evaluations: int
    evals_per_s: float
    wall_s: float


@dataclass
class OptimizeState:
    es: object
    rng_state: tuple
    history: list = field(default_factory=list)
    best_cost: float = math.inf
    best_z: np.ndarray | None = None
    best_result: object = None
    evaluations: int = 0
    wall_s: float = 0.0
    rejected: int = 0          # candidates that improved the cost but failed ``accept``


def _cost(r) -> float:
    return float(r if isinstance(r, (int, float)) else r.cost)


class CMAOptimizer:
    def __init__(self, x0, sigma0: float = 0.15, *, seed: int = 1, popsize: int | None = None,
                 checkpoint: str | pathlib.Path | None = None, resume: bool = False, log=print):
        import cma

        self.checkpoint = pathlib.Path(checkpoint) if checkpoint else None
        self.log = log
        if resume and self.checkpoint and self.checkpoint.exists():
            with open(self.checkpoint, "rb") as f:
                self.state: OptimizeState = pickle.load(f)
            np.random.set_state(self.state.rng_state)
            self.log(f"resumed from {self.checkpoint}: generation {len(self.state.history)}, "
                     f"{self.state.evaluations} evaluations, best {self.state.best_cost:.4f}")
        else:
            opts = {"seed": int(seed), "bounds": [0.0, 1.0], "verbose": -9, "tolfun": 1e-11, "tolx": 1e-11}
            if popsize:
                opts["popsize"] = int(popsize)
            es = cma.CMAEvolutionStrategy(np.clip(np.asarray(x0, float), 0.0, 1.0), float(sigma0), opts)
            self.state = OptimizeState(es=es, rng_state=np.random.get_state())

    @property
    def es(self):
        return self.state.es

    def _save(self) -> None:
        if not self.checkpoint:
            return
        self.state.rng_state = np.random.get_state()
        tmp = self.checkpoint.with_suffix(self.checkpoint.suffix + ".tmp")
        with open(tmp, "wb") as f:
            pickle.dump(self.state, f)
        tmp.replace(self.checkpoint)

    def run(self, generations: int, backend, *, target_cost: float | None = None, progress: bool = True,
            on_generation=None, accept=None, max_checks: int = 3) -> OptimizeState:
        """Run until ``generations`` generations in total (resumed ones count) or ``target_cost``.

        ``accept(z, result) -> bool``: an extra check a candidate must pass to become the best
        (e.g. a 100 s walk). Per generation, the candidates that would improve the best are checked
        in cost order, at most ``max_checks`` of them; the search itself (CMA ranking) still sees
        every cost, so the check changes what is reported, not where the search goes.
        """
        st = self.state
        bar = None
        if progress:
            try:
                from tqdm import tqdm

                bar = tqdm(total=generations, initial=len(st.history), unit="gen", dynamic_ncols=True)
            except ImportError:
                bar = None
        try:
            while len(st.history) < generations and not st.es.stop():
                t0 = time.perf_counter()
                zs = st.es.ask()
                results = backend.map([np.asarray(z) for z in zs])
                costs = [_cost(r) for r in results]
                st.es.tell(zs, costs)
                dt = time.perf_counter() - t0
                st.evaluations += len(zs)
                st.wall_s += dt
                order = [int(j) for j in np.argsort(costs, kind="stable") if costs[j] < st.best_cost]
                if accept is not None:
                    order = order[:max_checks]
                for i in order:
                    if accept is None or accept(np.asarray(zs[i]), results[i]):
                        st.best_cost, st.best_z, st.best_result = costs[i], np.asarray(zs[i]).copy(), results[i]
                        break
                    st.rejected += 1
                g = Generation(index=len(st.history) + 1, best=min(costs), median=float(np.median(costs)),
                               sigma=float(st.es.sigma), evaluations=st.evaluations, evals_per_s=len(zs) / dt,
                               wall_s=st.wall_s)
                st.history.append(g)
                self._save()
                line = (f"gen {g.index:4d}  best {g.best:10.4f}  median {g.median:10.4f}  sigma {g.sigma:.4f}  "
                        f"evals {g.evaluations:6d}  {g.evals_per_s:6.2f} evals/s  best so far {st.best_cost:.4f}")
                if bar is not None:
                    bar.update(1)
                    bar.write(line)
                else:
                    self.log(line)
                if on_generation is not None:
                    on_generation(st, g)
                if target_cost is not None and st.best_cost <= target_cost:
                    break
        finally:
            if bar is not None:
                bar.close()
        return st


def convergence_plot(history: list[Generation], path: pathlib.Path, title: str = "") -> pathlib.Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ev = [g.evaluations for g in history]
    fig, ax = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    ax[0].plot(ev, [g.best for g in history], label="generation best")
    ax[0].plot(ev, [g.median for g in history], label="generation median", alpha=0.7)
    best_so_far = np.minimum.accumulate([g.best for g in history])
    ax[0].plot(ev, best_so_far, "k--", label="best so far")
    ax[0].set_ylabel("cost")
    ax[0].legend(fontsize=8)
    ax[0].grid(alpha=0.3)
    ax[1].semilogy(ev, [g.sigma for g in history])
    ax[1].set_ylabel("CMA sigma")
    ax[1].set_xlabel("evaluations")
    ax[1].grid(alpha=0.3)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
