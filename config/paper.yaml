# The study's sizes (Klejment 2020), for a cluster. Only what differs from config/config.yaml is given;
# Snakemake merges this file over it:
#
#   make estimate CONFIG=config/paper.yaml                                   # jobs, core-hours, memory first
#   snakemake --profile profiles/slurm --configfile config/paper.yaml        # then submit (docs/cluster.md)
#
# Resources below come from `make estimate` with the throughput measured on a 2-core workstation
# (analysis/throughput.csv); re-measure on the cluster's nodes before a large submission.
results_dir: results_paper

yade:
  checkpoint_minutes: 30          # runs of many hours save their state every 30 min and resume after a timeout

resources:
  # runtime in minutes per job (one core each), mem_mb per job. `make estimate` prints the suggested values.
  packing: {runtime: 2880, mem_mb: 4000}
  uniaxial_compression_run: {runtime: 2880, mem_mb: 4000}
  tables: {runtime: 30, mem_mb: 4000}

packings:
  # Study Section 4.2 / Appendix A: cylinder 0.2 m high, 0.1 m in diameter, radii 0.3-3 mm. The study
  # reports about 100,000 particles; packing/make_packing.py draws radii uniform by number in
  # [rmin, rmax] and fills a solid fraction of 0.6, which for these radii gives about 30,000 spheres
  # (the study's generator evidently had more small ones). Dimensions and radii are the study's.
  uniaxial_cylinder:
    shape: cylinder
    dims: [0.05, 0.2]             # radius, height (m)
    radius_range: [3.0e-4, 3.0e-3]
    seed: 1

uniaxial_compression:
  # The study ran 2e6 steps of 5e-6 s; the time step here is set by the bonded network (much smaller
  # at a radius ratio of 10), so the step cap is raised to let every set reach failure or the strain cap.
  max_steps: 50000000

# Other scenes: their paper-scale sizes go here once their sections exist in config/config.yaml.
# brazilian:      study Section 4.3: disc 10 mm x 5 mm, Rmax 0.2 mm, Rmin 0.027-0.1 mm (50k to 2M particles)
# stretching:     study Section 4.4: plate 10 x 10 x 1 mm, radii 0.1-0.3 mm (about 3,580 particles)
# calving:        study Section 5.2: ice radii 0.2-0.8 m, water radii 0.067-0.267 m
