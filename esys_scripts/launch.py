"""Start one ESyS-Particle run: `mpirun -np workers+1 esysparticle scene.py ARGS`, its master and workers held on
`workers` cores of their own, Open MPI yielding when idle, killed whole after a time-out.

    python3 esys_scripts/launch.py --workers W [--timeout-minutes M] scene.py ARGS...

Why: ESyS's master steps its workers from Python and waits in MPI while they compute; Open MPI waits by spinning,
so by default a one-worker job holds two cores at 100 % (and mpirun binds rank n to core n, so two jobs put both
masters on core 0 and both workers on core 1). Measured here, stretching model A (3,479 particles, 2,175 steps):
one job on 2 cores 31.8 s; pinned to one core with mpi_yield_when_idle 30.6 s; pinned without it > 120 s; two
jobs at once on 2 cores, unpinned 61 s each, pinned one core each 29-30 s each.

The cores come from this process's affinity set (Slurm's cpuset on a cluster); a core is taken by holding an
exclusive lock on `$ESYS_CORE_LOCKS/cpu<N>.lock` (default /tmp/esys-core-locks) for the run, so concurrent
launches on one machine take different cores; when fewer than `workers` are free it waits for them.
On time-out (exit 124) or a signal, the run's whole process group is killed: killing mpirun alone leaves its
ESyS ranks running. Should the launcher itself be killed (SIGKILL), mpirun gets SIGTERM and ends its ranks.
The exit code is mpirun's.
"""
import argparse
import ctypes
import ctypes.util
import fcntl
import os
import shutil
import signal
import subprocess
import sys
import time

KILL_GRACE_SECONDS = 30
PR_SET_PDEATHSIG = 1  # linux/prctl.h


def take_cores(count, lock_dir, poll_seconds=0.5):
    """`count` cores of the affinity set, each with its lock held (file objects kept open by the caller)."""
    allowed = sorted(os.sched_getaffinity(0))
    count = min(count, len(allowed))
    os.makedirs(lock_dir, exist_ok=True)
    announced = False
    while True:
        held = []
        for cpu in allowed:
            lock = open(os.path.join(lock_dir, f"cpu{cpu}.lock"), "w")
            try:
                fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                lock.close()
                continue
            held.append((cpu, lock))
            if len(held) == count:
                return [c for c, _ in held], [f for _, f in held]
        for _, lock in held:
            lock.close()
        if not announced:
            print(f"launch: waiting for {count} free core(s) of {allowed} (locks in {lock_dir})", flush=True)
            announced = True
        time.sleep(poll_seconds)


def _own_session_dying_with_parent():
    """In the child before exec: a session of its own (the run can be killed as a group without the launcher), and
    SIGTERM when the launcher dies, even by SIGKILL (mpirun then ends its ranks)."""
    os.setsid()
    libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
    libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)


def mpirun_command(workers, scene, scene_args, esys=None):
    esys = esys or shutil.which("esysparticle") or "esysparticle"
    return ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-np", str(workers + 1),
            esys, scene, *scene_args]


def run(workers, scene, scene_args, timeout_minutes=None, lock_dir=None):
    lock_dir = lock_dir or os.environ.get("ESYS_CORE_LOCKS", "/tmp/esys-core-locks")
    cores, locks = take_cores(workers, lock_dir)
    os.sched_setaffinity(0, cores)  # inherited by mpirun and its ranks (--bind-to none keeps it)
    env = dict(os.environ, OMPI_MCA_mpi_yield_when_idle="1", ESYS_LAUNCH_CORES=",".join(map(str, cores)))
    cmd = mpirun_command(workers, scene, scene_args)
    print(f"launch: cores {cores}: {' '.join(cmd[:8])} ...", flush=True)
    proc = subprocess.Popen(cmd, env=env, preexec_fn=_own_session_dying_with_parent)

    def kill_group(sig):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            pass

    def forward(signum, _frame):
        kill_group(signum)
        try:
            proc.wait(KILL_GRACE_SECONDS)
        except subprocess.TimeoutExpired:
            kill_group(signal.SIGKILL)
        sys.exit(128 + signum)

    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(sig, forward)
    try:
        code = proc.wait(timeout_minutes * 60 if timeout_minutes else None)
    except subprocess.TimeoutExpired:
        print(f"launch: no end after {timeout_minutes} min: killing the run", file=sys.stderr, flush=True)
        kill_group(signal.SIGTERM)
        try:
            proc.wait(KILL_GRACE_SECONDS)
        except subprocess.TimeoutExpired:
            kill_group(signal.SIGKILL)
            proc.wait()
        code = 124
    kill_group(signal.SIGKILL)  # ranks left behind by an mpirun that ended on an error
    for lock in locks:
        lock.close()
    return code


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--timeout-minutes", type=float, default=None)
    parser.add_argument("scene")
    parser.add_argument("scene_args", nargs=argparse.REMAINDER)
    args = parser.parse_args(argv)
    if args.workers < 1:
        parser.error(f"--workers must be at least 1, got {args.workers}")
    return run(args.workers, args.scene, args.scene_args, args.timeout_minutes)


if __name__ == "__main__":
    sys.exit(main())
