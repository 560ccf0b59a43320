"""Progress lines on stdout (each rule redirects them into the run's log file).
"""
import time


def log(msg):
    """One progress line on stdout (the rule redirects it into the run's log file)."""
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", flush=True)


def duration(seconds):
    """A wall time as a reader takes it in: 42 s, 3 min 12 s, 2 h 05 min."""
    seconds = int(round(seconds))
    if seconds < 60:
        return f"{seconds} s"
    if seconds < 3600:
        return f"{seconds // 60} min {seconds % 60:02d} s"
    return f"{seconds // 3600} h {seconds % 3600 // 60:02d} min"


def _number(value):
    return str(value) if isinstance(value, int) else f"{value:.4g}"


class Progress:
    """What a run's progress lines say (`dem.run_loop.run_until` writes them): the step, the share of the way to
    the run's nearest planned end, an estimate of the wall time left, the simulated time and the values a reader
    follows (the load, the intact bonds).

    `ends`: callables of the sampled state returning (value, target, label), a stop criterion the run heads for at a
    steady pace (the strain towards its cap, the plate's travel towards its cap, the simulated time towards its
    end); the step cap is always one. The line gives the end with the largest value / target (the run stops at the
    first one reached) and the time left to it at this attempt's pace so far: a failure criterion (a peak drop, a
    split) can end the run sooner, so the estimate is an upper bound.
    `shown`: the values of the line, each a key of the sampled state or a (label, callable of the state) pair;
    None: every number of the state.

    Everything comes from the row the scene samples at a record anyway (its bond count included): a progress line
    costs no step of its own and leaves the record as it is.
    """

    def __init__(self, shown=None, ends=()):
        self.shown = shown
        self.ends = list(ends)
        self.opened = time.time()  # when this attempt's run loop started (run_until calls open)
        self.start = None  # wall time and every end's value at the first sample of this attempt

    def _ends(self, state, step, max_steps):
        return [(step, max_steps, f"step cap {max_steps}")] + [end(state) for end in self.ends]

    def open(self):
        self.opened = time.time()

    def begin(self, state, step, max_steps):
        """The reference of the pace: called by run_until after its first sample (a resumed run starts mid-way)."""
        self.start = (time.time(), [value for value, _, _ in self._ends(state, step, max_steps)])

    def values(self, state):
        if self.shown is None:
            return [(k, v) for k, v in state.items() if isinstance(v, (int, float)) and k not in ("step", "time")]
        return [(item, state[item]) if isinstance(item, str) else (item[0], item[1](state)) for item in self.shown]

    def line(self, state, step, sim_time, max_steps, reason=None):
        """The progress line after the sample `state` at `step`; `reason`: the run stops here, for that reason."""
        ends = self._ends(state, step, max_steps)
        nearest = max(range(len(ends)), key=lambda k: ends[k][0] / ends[k][1] if ends[k][1] else 0.0)
        value, target, label = ends[nearest]
        share = value / target if target else 0.0
        started, values_then = self.start if self.start is not None else (time.time(), [v for v, _, _ in ends])
        elapsed = time.time() - started
        if reason:
            pace = f"stops after {duration(time.time() - self.opened)} of wall time ({reason})"
        elif value > values_then[nearest] and elapsed > 0:
            left = (target - value) * elapsed / (value - values_then[nearest])
            pace = f"about {duration(max(0.0, left))} left"
        else:
            pace = "time left not known yet"
        shown = " ".join(f"{k}={_number(v)}" for k, v in self.values(state))
        return f"step {step} ({100 * share:.1f} % of the {label}), {pace}; t={sim_time:.3e} s {shown}"
