"""The attributes stored with every record: parameters, seed, versions, host, time step.
"""
import os
import socket
import sys
import time

from yade import *  # noqa: F401,F403  (O, CohFrictPhys, engines... live in yade's namespace)
import yade.config


def provenance(params, timestep, extra=None):
    """Attributes stored with every record."""
    attrs = {
        "params": params,
        "seed": params.get("seed", -1),
        "yade_version": yade.config.version,
        "threads": O.numThreads,
        "host": socket.gethostname(),
        "python": sys.version.split()[0],
        "script": os.path.basename(sys.argv[0]),
        "started_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }
    attrs.update(timestep)
    attrs.update(extra or {})
    return attrs
