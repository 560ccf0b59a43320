# Local profile: used automatically by `snakemake` in this directory (workflow-specific profile).
cores: 2                    # one YADE thread per job, jobs in parallel (see README: -j1 is fastest here)
printshellcmds: false
keep-going: true            # one failing parameter set does not stop the others
rerun-incomplete: true
retries: 0
latency-wait: 5
show-failed-logs: true
