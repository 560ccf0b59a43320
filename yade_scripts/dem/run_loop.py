"""The run loop: every time step of a scene, the chunks between records, stop checks and signals.
"""
import os
import signal

from yade import *  # noqa: F401,F403  (O, CohFrictPhys, engines... live in yade's namespace)

from dem.log import Progress, log


_signals = {"defer": False, "pending": None, "step": None}  # set by run_until when a Checkpoint is enabled


def install_signal_handlers():
    """SIGTERM/SIGINT (Slurm preemption, Ctrl-C) end YADE without writing a record.

    While `run_until` runs with an enabled Checkpoint, the first signal only asks for a last
    checkpoint at the step it arrives in (then the run exits the same way); a second one exits at once.
    """
    def handler(signum, _frame):
        if _signals["defer"] and _signals["pending"] is None:
            _signals["pending"], _signals["step"] = signum, O.iter
            log(f"signal {signum} at step {O.iter}: saving a checkpoint after this step, then stopping")
            return
        log(f"signal {signum}: stopping without writing a record")
        os._exit(128 + signum)
    signal.signal(signal.SIGTERM, handler)
    signal.signal(signal.SIGINT, handler)


def advance(_dem_steps):
    """Run `_dem_steps` time steps: O.step() in a loop, not O.run(n, True), which waits about 40 ms per
    call (measured), more than the steps themselves in small scenes.

    Every O.step() of a scene goes through here, and the local names start with `_dem_`: while a
    PyRunner is active, YADE 2023.02a copies the local variables of the Python frame that calls
    O.step() into __main__, i.e. into the scene script's globals (a local `n` of the run loop once
    overwrote the stretching script's particle count; tests/test_run_loop.py shows it).

    Returns the steps run: fewer when a signal is pending (see install_signal_handlers), so that the last
    checkpoint starts at once rather than after the chunk (a chunk of a study-size run outlasts Slurm's KillWait).
    """
    for _dem_step in range(_dem_steps):
        O.step()
        if _signals["pending"] is not None:
            return _dem_step + 1
    return _dem_steps


def run_until(record_every, sample, stops, max_steps, progress_every=10, checkpoint=None, watch=None, progress=None):
    """Advance in chunks of `record_every` steps, calling `sample()` after each chunk.

    `sample()` records one row and returns a dict for the stop checks; `stops` is a list of callables
    taking that dict and returning a reason string or None. Returns (stop_reason, steps).
    `checkpoint` (a Checkpoint, already restored): saved at the end of a chunk, after the stop checks, whenever its
    interval has passed; after a signal, at once, with the steps the chunk still has to go (a resumed run finishes
    that chunk before its next row, so its rows fall on the same steps as an uncut run's).
    `watch` (a Watchdog with `every` > 0): its `quick()` runs every `every` steps inside a chunk; when it
    trips, the chunk ends there, one last row is recorded and its reason is returned.
    `progress` (a dem.log.Progress: the run's planned ends and the values it shows): every `progress_every` records
    and at the stop, a line with the step, the share of the way to the nearest planned end, the time left and those
    values; without one, the share of the step cap and every number of the sampled state.
    """
    n = 0
    reason = None
    progress = progress or Progress()
    progress.open()
    every = watch.every if watch is not None else 0
    if checkpoint is not None and checkpoint.enabled:
        _signals["defer"] = True
    unfinished = checkpoint.unfinished_chunk() if checkpoint is not None else None
    while reason is None:
        todo = unfinished or min(record_every, max(1, max_steps - O.iter))  # never past max_steps
        unfinished = None
        while todo > 0 and reason is None:
            chunk = min(todo, every - O.iter % every) if every else todo
            todo -= advance(chunk)
            if _signals["pending"] is not None and todo > 0 and checkpoint is not None:
                checkpoint.stop_inside_chunk(todo)
            if every and O.iter % every == 0:
                reason = watch.quick()
        state = sample()
        n += 1
        if n == 1:
            progress.begin(state, O.iter, max_steps)
        for stop in ([] if reason else stops):
            reason = stop(state)
            if reason:
                break
        if reason is None and O.iter >= max_steps:
            reason = f"step cap {max_steps}"
        if reason is None and checkpoint is not None:
            checkpoint.at_chunk_end()
        if n % progress_every == 0 or reason:
            log(progress.line(state, O.iter, O.time, max_steps, reason))
    return reason, O.iter
