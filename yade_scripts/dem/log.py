"""Progress lines on stdout (each rule redirects them into the run's log file).
"""
import time


def log(msg):
    """One progress line on stdout (the rule redirects it into the run's log file)."""
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", flush=True)
