# Check of analysis/cost/estimate.py against a real run (docs/cluster.md): the largest compression that
# runs here in a few minutes, merged over config/config.yaml. Predict, run, compare:
#   python -m analysis.cost.estimate --config analysis/cost/estimate_check.yaml --per-job
#   snakemake --cores 2 /tmp/estimate_check/runs/uniaxial_compression/d2260_t07.h5 \
#       /tmp/estimate_check/runs/uniaxial_compression/d2260_t03.h5 --configfile analysis/cost/estimate_check.yaml
#   (CPU seconds per job: cpu_time in /tmp/estimate_check/benchmarks/)
results_dir: /tmp/estimate_check
packings:
  uniaxial_cylinder:               # the laptop cylinder scaled by 1.4 (radii as at laptop scale): ~4,500 spheres
    shape: cylinder
    dims: [0.035, 0.14]
    radius_range: [1.2e-3, 3.6e-3]
    seed: 1
uniaxial_compression:
  sets: [d2260_t07, d2260_t03]     # cohesion/E 1e-3 and 1e-2: failure after about 1e4 and 3e4 steps
