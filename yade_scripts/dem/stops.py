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
