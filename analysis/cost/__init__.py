"""Tools that run YADE or ESyS-Particle themselves to measure cost, outside the workflow's records-to-tables path:

    benchmark          particle-steps per second, recording and criterion overheads (`make bench`)
    bench_esys         ESyS-Particle beside YADE on the same GenGeo cylinder (`make bench`)
    bench_stretching   what leaving out rotations saves in the stretching scene
    bench_moment_rule  ESyS's breaking rule in YADE (engine_model esys): its cost and error to failure (`make bench`)
    bench_threads      YADE's OpenMP speed-up at 2 threads on study-size packings (thread_speedup.csv, the estimate's)
    estimate           core-hours, longest job, memory and threads of a config's planned jobs (`make estimate`): the
                       command line and its printouts (docs/cluster.md's table)
    pricing            the planned jobs (Snakemake's dry run) priced per rule and resources key, suggested resources,
                       the whole plan's wall time: what estimate, check, measure and analysis/claims/cost.py share
    scenes             the cost model of one planned job, one per scene (steps to the scene's stop x cost per step)
    model              what the model is made of: measured throughput, time-step bounds, GenGeo counts, finished runs
    measure            `estimate --measure`: the throughput behind the model (throughput.csv, light_rules.csv)
    check              `estimate --check`: the model against real runs (results/tables/estimate_check.csv|md)
    leave_out_savings  wall time with and without what a scene leaves out (rule leave_out_savings)

Each builds its runs' parameters with the workflow's own plan (plan/), so that it measures the runs the workflow makes.
"""

# A compression material whose bonds never break in a capped run: a benchmark measures stepping, not failure.
STRONG_BONDS = {"density": 2260.0, "young_Pa": 1e11, "poisson": 0.25, "cohesion_Pa": 1e10, "tan_angle": 1.0}
