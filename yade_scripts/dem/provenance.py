"""The attributes stored with every record: parameters, seed, versions, host, time step.

`run_provenance` is what every record stores whatever the engine (plain Python: the ESyS-Particle scripts in
esys_scripts/ use it too); `provenance` adds YADE's version and thread count.
"""
import os
import socket
import sys
import time


def run_provenance(params, timestep, extra=None):
    """Parameters, seed, host, Python, script, start time, the time step and `extra`."""
    attrs = {
        "params": params,
        "seed": params.get("seed", -1),
        "host": socket.gethostname(),
        "python": sys.version.split()[0],
        "script": os.path.basename(sys.argv[0]),
        "started_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }
    attrs.update(timestep)
    attrs.update(extra or {})
    return attrs


def provenance(params, timestep, extra=None):
    """Attributes stored with every YADE record."""
    import yade.config
    from yade import Omega

    return run_provenance(params, timestep, dict({"yade_version": yade.config.version,
                                                  "threads": Omega().numThreads}, **(extra or {})))
