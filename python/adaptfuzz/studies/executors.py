"""Executors for studies beyond one machine: a Dask cluster, checked before any run is sent.

Any ``concurrent.futures.Executor`` runs a study's chunks (`adaptfuzz.simulation.map_chunks`); this
module connects to a Dask scheduler (the ``dask`` extra, imported only here) and checks that every
worker imports the same adaptfuzz as the driver, so that a cluster of mixed versions fails at once
with a message naming the workers rather than halfway through a study.
"""

from __future__ import annotations

import contextlib
from typing import Iterator

from ..errors import ConfigError
from ..version import __version__

__all__ = ["dask_executor", "scheduler", "check_workers"]


def check_workers(client, where: str = "--scheduler") -> int:
    """Check that every worker of a Dask client imports this version of adaptfuzz.

    Parameters
    ----------
    client : dask.distributed.Client
        A connected client.
    where : str, default "--scheduler"
        What to name in the error.

    Returns
    -------
    int
        The number of workers.

    Raises
    ------
    ConfigError
        When there is no worker, or a worker cannot import adaptfuzz or imports another version.
    """
    # a local function travels by value (cloudpickle) and refers to nothing of this module, so that a
    # worker without adaptfuzz can run it and say so
    def probe():
        try:
            import adaptfuzz._core  # noqa: F401  (the package and its compiled core must load)
            from adaptfuzz.version import __version__ as version
        except Exception as exc:  # whatever stops the import is what the driver reports
            return f"cannot import adaptfuzz ({type(exc).__name__}: {exc})"
        return version

    versions = client.run(probe)
    if not versions:
        raise ConfigError(where, "the scheduler has no worker: start some with `dask worker ADDRESS`")
    bad = {w: v for w, v in versions.items() if v != __version__}
    if bad:
        listed = "; ".join(f"{w}: {v}" for w, v in sorted(bad.items()))
        raise ConfigError(where, f"workers must run adaptfuzz {__version__} like this process: {listed}")
    return len(versions)


@contextlib.contextmanager
def dask_executor(address: str) -> Iterator:
    """A ``concurrent.futures`` executor running on a Dask cluster, its workers checked.

    Parameters
    ----------
    address : str
        The scheduler's address, ``tcp://HOST:PORT``.

    Yields
    ------
    concurrent.futures.Executor
        ``Client.get_executor()`` of a client connected to the scheduler; the client is closed on exit.

    Raises
    ------
    ConfigError
        When dask.distributed is not installed (the ``dask`` extra), the scheduler cannot be
        reached, or a worker fails `check_workers`.
    """
    try:
        from dask.distributed import Client
    except ImportError:
        raise ConfigError("--scheduler", "needs dask.distributed: pip install 'adaptfuzz[dask]'") from None
    try:
        client = Client(address, timeout="10s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise ConfigError("--scheduler", f"cannot reach the Dask scheduler at {address}: {exc}") from None
    try:
        check_workers(client)
        yield client.get_executor()
    finally:
        client.close()


@contextlib.contextmanager
def scheduler(address: str | None) -> Iterator:
    """The executor of a command line's ``--scheduler``: a checked Dask executor, or None to run here.

    Parameters
    ----------
    address : str or None
        The scheduler's address, ``tcp://HOST:PORT``; None when the option was not given.

    Yields
    ------
    concurrent.futures.Executor or None
        `dask_executor` of ``address``, or None.

    Raises
    ------
    ConfigError
        As `dask_executor`.
    """
    if address is None:
        yield None
        return
    with dask_executor(address) as executor:
        yield executor
