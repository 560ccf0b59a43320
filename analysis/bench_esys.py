"""`python analysis/bench_esys.py`: the speed figure the project's time budget is scaled by (YADE's, and ESyS-Particle's,
particle-steps per second on one core); the benchmark itself is analysis/cost/bench_esys.py."""
import os
import runpy

if __name__ == "__main__":
    runpy.run_path(os.path.join(os.path.dirname(os.path.abspath(__file__)), "cost", "bench_esys.py"), run_name="__main__")
