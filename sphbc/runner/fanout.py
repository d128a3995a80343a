"""Fan-out of independent runs: serially in this process, or over dask.distributed.

One engine for ``sphbc compare``, ``sphbc sweep`` and the studies scripts:

* neither ``workers`` nor ``scheduler``: the runs one after the other in this process,
  each with ``threads`` numba threads (None: numba's default);
* ``workers = N``: a :class:`distributed.LocalCluster` of N worker processes (spawned,
  loopback only, one task thread each), every run with ``threads`` numba threads (default
  1; the JIT cache on disk is shared).  With the default, once fewer runs are left than
  this machine has cores, each run still going is offered cores // runs-left threads,
  taken up at its next step (:func:`_offer_cores`): the last run of a study does not
  leave cores idle, and the output does not depend on the thread count;
* ``scheduler = ADDRESS``: the runs go to an existing dask scheduler (its workers need
  the same environment, plugins included, and the outputs' folder on a shared file
  system: docs/cluster.md).

A run travels as its plain config dict (:func:`sphbc.api.execute`) and writes its own
file; what comes back is a small :class:`Outcome`.  A refused run (a one-line
:class:`sphbc.errors.SphbcError`), one that raises anything else, and one whose worker
process dies are outcomes too and lose none of the others.  A run stopped by SIGINT or
SIGTERM (serial), or a Ctrl-C in this process, stops the fan-out: nothing more starts,
:class:`Interrupted` is raised after the finished runs are counted.
"""
import logging
import numbers
import os
import signal
import sys
import threading
import uuid
import warnings
from contextlib import contextmanager
from dataclasses import dataclass

from ..errors import ConfigError


@dataclass
class Outcome:
    """What one run gave: its file (``path``), or why it has none (``refused``: the case
    or a parameter refused in one line; ``failed``: anything else, e.g. a worker that
    died); ``signal`` is the SIGINT/SIGTERM number that stopped it."""
    label: object
    path: str = None
    refused: str = None
    failed: str = None
    signal: int = None


class Interrupted(Exception):
    """The fan-out was stopped by a signal during run ``label``; ``outcomes`` holds what
    finished (or was cut off) before."""

    def __init__(self, label, signum, outcomes):
        super().__init__(f"interrupted during {label}")
        self.label, self.signum, self.outcomes = label, signum, outcomes


def run_one(config, threads=None, token=None, follow_offers=False):
    """Run one config dict in this process (also the task a dask worker runs): an
    :class:`Outcome` without its label.

    ``token``: a dask task's mark.  When a worker dies, dask recomputes the results it
    held, finished runs included; a finished run leaves ``<out>.<token>.done`` beside its
    file, and a recomputation that finds it returns the file instead of running again.
    ``follow_offers``: the run takes up the threads that :func:`_offer_cores` offers."""
    from .execute import execute
    from ..errors import SphbcError
    if threads:
        config = dict(config, threads=int(threads))
    if follow_offers:
        inner = config.get("progress")

        def progress(t):
            _take_offer(token)
            if inner is not None:
                inner(t)
        config = dict(config, progress=progress)
    done = _done_mark(config, token)
    if done is not None and os.path.exists(done):
        return Outcome(None, path=config["out"])
    try:
        sim, path = execute(config)
    except SphbcError as exc:
        return Outcome(None, refused=str(exc))
    except Exception as exc:  # a plugin or core bug: the other runs go on
        return Outcome(None, failed=f"{type(exc).__name__}: {exc}")
    finally:
        _OFFERED.pop(token, None)
    if sim is None:  # resume: finished already, kept as it is
        return Outcome(None, path=path)
    signum = (sim.stop_signal or 2) if sim.status == "interrupted" else None
    if done is not None and signum is None:
        open(done, "w").close()
    return Outcome(None, path=path, signal=signum)


def _done_mark(config, token):
    return None if token is None or not config.get("out") else f"{config['out']}.{token}.done"


# in a worker: the numba threads offered to runs, by the run's token (an offer may arrive
# before its run has started on the worker, and one for another run is never taken)
_OFFERED = {}


def _accept_offer(offers):
    """Run in a worker by :func:`_offer_cores` (through ``Client.run``): {token: threads}."""
    _OFFERED.update({token: int(n) for token, n in offers.items()})


def _take_offer(token):
    """In the run's own thread (numba's thread count is per thread), at each step: use the
    threads offered to this run, at most the ones numba started."""
    n = _OFFERED.get(token, 0)
    if n:
        import numba
        n = min(n, numba.config.NUMBA_NUM_THREADS)
        if n != numba.get_num_threads():
            numba.set_num_threads(n)


def local_cores():
    """The cores this process may run on."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()


def _offer_cores(client, futures, cores, tokens):
    """Once fewer runs are left than ``cores``, offer each of them cores // runs-left numba
    threads.  The offer goes to every worker, keyed by the run's token (``tokens``, by
    future key): a run still waiting for a worker finds it wherever it starts."""
    left = {f.key for f in futures if not f.done()}
    if not left or cores // len(left) < 2:
        return
    try:
        client.run(_accept_offer, {tokens[k]: cores // len(left) for k in left})
    except Exception:  # a worker gone meanwhile: the offer is only an offer
        pass


def check_target(workers, scheduler, spelled=""):
    """The one check of where a user asks runs to go (``spelled``: the entry point's prefix
    of the option names, ``--`` on the command line): ``workers`` an integer >= 1 or None,
    and not together with ``scheduler``."""
    if workers is not None and (isinstance(workers, bool) or not isinstance(
            workers, numbers.Integral) or workers < 1):
        raise ConfigError(f"{spelled}workers = {workers!r}: must be an integer >= 1")
    if workers is not None and scheduler:
        raise ConfigError(f"{spelled}workers and {spelled}scheduler: give one (a local "
                          "cluster, or an existing scheduler's address)")


def fan_out(configs, labels=None, workers=None, scheduler=None, threads=None, progress=True):
    """Run every config; return [:class:`Outcome`] in the order given.

    ``labels`` name the runs in the outcomes and in the progress bar (default: their
    index).  See the module docstring for ``workers``, ``scheduler`` and ``threads``."""
    labels = list(range(len(configs))) if labels is None else list(labels)
    if workers is None and scheduler is None:
        return _serial(configs, labels, threads, progress)
    return _distributed(configs, labels, workers, scheduler, threads, progress)


def _bar(total, progress):
    from tqdm import tqdm
    return tqdm(total=total, unit="run", desc="runs", leave=False, file=sys.stderr,
                disable=not (progress and sys.stderr.isatty()))


def _label(outcome, label):
    outcome.label = label
    return outcome


def _serial(configs, labels, threads, progress):
    outcomes = []
    with _bar(len(configs), progress) as bar:
        for config, label in zip(configs, labels):
            outcome = _label(run_one(config, threads), label)
            outcomes.append(outcome)
            bar.update()
            if outcome.signal:
                raise Interrupted(label, outcome.signal, outcomes)
    return outcomes


def _distributed(configs, labels, workers, scheduler, threads, progress):
    from ..errors import ConfigError
    try:
        import dask
        from distributed import Client, as_completed
    except ImportError:
        raise ConfigError("--workers/--scheduler need dask.distributed: pip install "
                          "distributed") from None
    offers = threads is None and scheduler is None  # this machine's cores, shared out
    threads = 1 if threads is None else threads
    cores = local_cores()
    cluster = None
    # a run that kills its worker is reported, not retried on the next worker; a worker
    # holds only the run it is running (dask's default saturation queues a second one on a
    # one-thread worker, which then dies with the first)
    with dask.config.set({"distributed.scheduler.allowed-failures": 0,
                          "distributed.scheduler.worker-saturation": 1.0}), _worker_environ():
        try:
            if scheduler is None:
                cluster = local_cluster(workers)
                client = Client(cluster)
            else:
                client = Client(scheduler, timeout=CONNECT_TIMEOUT)
        except OSError as exc:
            raise ConfigError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
        except RuntimeError as exc:  # e.g. "Nanny failed to start."
            raise ConfigError(
                f"--workers {workers}: the local cluster did not start ({exc}); from a Python "
                "script, call under `if __name__ == \"__main__\":` (the worker processes are "
                "spawned and import the main module)") from None
        try:
            token = uuid.uuid4().hex
            futures = [client.submit(run_one, c, threads, f"{token}-{i}", offers,
                                     key=f"sphbc-run-{i}-{_key(label)}", pure=False)
                       for i, (c, label) in enumerate(zip(configs, labels))]
            index = {f.key: i for i, f in enumerate(futures)}
            tokens = {f.key: f"{token}-{i}" for i, f in enumerate(futures)}
            outcomes = [None] * len(configs)
            with _bar(len(configs), progress) as bar, _term_as_interrupt() as term:
                try:
                    for future in as_completed(futures):
                        i = index[future.key]
                        outcome = outcomes[i] = _label(_outcome_of(future), labels[i])
                        bar.update()
                        if offers:
                            _offer_cores(client, futures, cores, tokens)
                        if outcome.signal:
                            raise Interrupted(labels[i], outcome.signal,
                                              [o for o in outcomes if o])
                    # a worker that dies takes every run it held with it, not only the one
                    # that killed it: each run lost so goes once more, alone in the cluster
                    for i, outcome in enumerate(outcomes):
                        if (outcome.failed or "").startswith("KilledWorker"):
                            again = client.submit(run_one, configs[i], threads, f"{token}-{i}",
                                                  offers, key=f"sphbc-run-{i}-again-"
                                                  f"{_key(labels[i])}", pure=False)
                            outcomes[i] = _label(_outcome_of(again), labels[i])
                except KeyboardInterrupt:
                    running = next((labels[i] for i, o in enumerate(outcomes) if o is None),
                                   "the study")
                    raise Interrupted(running, term.signum, [o for o in outcomes if o]) \
                        from None
                finally:
                    client.cancel([f for f in futures if not f.done()])
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
            for i, c in enumerate(configs):
                mark = _done_mark(c, f"{token}-{i}")
                if mark is not None and os.path.exists(mark):
                    os.remove(mark)
    return outcomes


def _outcome_of(future):
    """The :class:`Outcome` of a run's future (waiting for it); a run whose worker process
    died is a failed outcome."""
    try:
        return future.result()
    except Exception as exc:  # KilledWorker: the process died
        why = ("the run's worker process died" if type(exc).__name__ == "KilledWorker"
               else str(exc))
        return Outcome(None, failed=f"{type(exc).__name__}: {why}")


CONNECT_TIMEOUT = "10s"  # --scheduler: how long to try to reach it
# dask's nanny sets MALLOC_TRIM_THRESHOLD_ and OMP_NUM_THREADS = 1 in its workers (and in
# the process that starts them); the first turns off glibc's adaptive mmap threshold, so
# every large temporary array is mapped and unmapped again, which slows a run that makes
# temporaries every step; the second is numba's business (each run sets it)
NANNY_ENVIRON = {"MKL_NUM_THREADS": 1, "OPENBLAS_NUM_THREADS": 1}
UNSET_IN_WORKERS = ("MALLOC_TRIM_THRESHOLD_", "OMP_NUM_THREADS")
# a worker's statistical profiler samples the run's thread every 10 ms and its event loop
# ticks every 20 ms, each time taking the GIL from the run: off, and once a second
QUIET_WORKERS = {"distributed.worker.profile.enabled": False,
                 "distributed.admin.tick.interval": "1s"}


@contextmanager
def _worker_environ():
    """The nanny's environment for our workers: ``NANNY_ENVIRON``, and ``UNSET_IN_WORKERS``
    out of this process's environment (which spawned workers inherit) while the fan-out
    runs, put back after."""
    import dask
    saved = {k: os.environ.pop(k) for k in UNSET_IN_WORKERS if k in os.environ}
    try:
        with dask.config.set({"distributed.nanny.pre-spawn-environ": NANNY_ENVIRON,
                              "distributed.worker.daemon": False, **QUIET_WORKERS}):
            yield
    finally:
        os.environ.update(saved)


def local_cluster(workers):
    """A :class:`distributed.LocalCluster` of ``workers`` processes for the runs: loopback
    only, one task thread each, no memory limit, quiet (call inside ``_worker_environ``)."""
    from distributed import LocalCluster
    with warnings.catch_warnings():  # another cluster on this machine: any free port
        warnings.filterwarnings("ignore", message="Port .* is already in use")
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                            host="127.0.0.1", dashboard_address=None, memory_limit=0,
                            silence_logs=logging.CRITICAL)


class _term_as_interrupt:
    """While the client waits (main thread only): SIGTERM raises KeyboardInterrupt as
    SIGINT does, so that both cancel the runs and close the cluster; ``signum`` says
    which came."""

    def __enter__(self):
        self.signum, self.saved = signal.SIGINT, None
        if threading.current_thread() is threading.main_thread():
            self.saved = signal.signal(signal.SIGTERM, self._handle)
        return self

    def _handle(self, signum, frame):
        self.signum = signum
        raise KeyboardInterrupt

    def __exit__(self, *exc):
        if self.saved is not None:
            signal.signal(signal.SIGTERM, self.saved)
        return False


def _key(label):
    text = "-".join(map(str, label)) if isinstance(label, tuple) else str(label)
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in text)
