# Local profile: used automatically by `snakemake` in this directory (workflow-specific profile).
cores: 2                    # one YADE thread per job, jobs in parallel (a YADE thread's speed-up at 2 is 1.2-1.3: analysis/cost/thread_speedup.csv)
printshellcmds: false
keep-going: true            # one failing parameter set does not stop the others
rerun-incomplete: true
show-failed-logs: true
# retries and latency-wait are left at Snakemake's defaults (0, 5 s) here: this workflow profile is also
# loaded under --profile profiles/slurm and would override, key by key, the cluster values set there.
