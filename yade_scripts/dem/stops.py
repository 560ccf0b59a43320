"""Stop criteria of the physics (failure); the numerical ones are in watchdog.
"""

class PeakDrop:
    """Failure: after the peak, the monitored value has fallen below `fraction` of the peak."""

    def __init__(self, fraction, min_peak=0.0):
        self.fraction = fraction
        self.min_peak = min_peak
        self.peak = 0.0

    def check(self, value):
        self.peak = max(self.peak, value)
        if self.peak > self.min_peak and value < self.fraction * self.peak:
            return f"failure: value fell to {value / self.peak:.2f} of its peak (< {self.fraction})"
        return None


class SplitStop:
    """The plate has split: no bond path between the clamps (then a tail of `tail` x that strain), or
    the stress stayed below `fraction` of its peak over a strain interval `zero_strain`."""

    def __init__(self, tail, fraction, zero_strain):
        self.tail, self.fraction, self.zero_strain = tail, fraction, zero_strain
        self.split_strain = None
        self.split_time = None
        self.how = None
        self.peak = 0.0
        self.low_since = None

    def check(self, s):
        self.peak = max(self.peak, s["stress"])
        if self.split_strain is None:
            if s["connected"] == 0.0:
                self.split_strain, self.split_time, self.how = s["strain"], s["time"], "no bond path between the clamps"
            elif self.peak > 0 and s["stress"] < self.fraction * self.peak:
                if self.low_since is None:
                    self.low_since = s["strain"]
                elif s["strain"] - self.low_since >= self.zero_strain:
                    self.split_strain, self.split_time = self.low_since, s["time"]
                    self.how = f"stress below {self.fraction} of its peak over a strain of {self.zero_strain}"
            else:
                self.low_since = None
        if self.split_strain is not None and s["strain"] >= (1.0 + self.tail) * self.split_strain:
            return f"split: {self.how} at strain {self.split_strain:.4g}"
        return None


def clamps_connected(bottom, top, intact):
    """True while a path of intact bonds (pairs of ids) links the bottom clamp to the top clamp (union-find);
    `bottom`, `top`: the clamps' ids (SplitStop's `connected`)."""
    parent = {}

    def find(i):
        while parent.get(i, i) != i:
            parent[i] = parent.get(parent[i], parent[i])
            i = parent[i]
        return i

    for group in (bottom, top):
        for i in group[1:]:
            parent[find(i)] = find(group[0])
    for a, b in intact:
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[ra] = rb
    return find(bottom[0]) == find(top[0])
