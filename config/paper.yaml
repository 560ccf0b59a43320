# The study's sizes (Klejment 2020), for a cluster. Only what differs from config/config.yaml is given;
# Snakemake merges this file over it:
#
#   make estimate CONFIG=config/paper.yaml                                   # jobs, core-hours, memory first
#   snakemake --profile profiles/slurm --configfile config/paper.yaml        # then submit (docs/cluster.md)
#
# Resources below come from `make estimate` with the throughput measured on a 2-core workstation
# (analysis/cost/throughput.csv); re-measure on the cluster's nodes before a large submission
# (`python -m analysis.cost.estimate --measure`, about 15 minutes).
results_dir: results_paper

yade:
  checkpoint_minutes: 30          # runs of many hours save their state every 30 min and resume after a timeout

resources:
  # runtime in minutes per job (one core each), mem_mb per job, retries for runs longer than one Slurm job: the
  # suggestion of `python -m analysis.cost.estimate --config config/paper.yaml --forceall --resources` (1.5 x the
  # longest job's expected CPU time, 1.25 x its memory; throughput measured on a 2-core workstation, 2026-12-17).
  # Per rule (jobs, longest job): compression 39 runs of the study's cylinder at Appendix B's GenGeo settings
  # (about 500,000 spheres by the GenGeo model; the study reports about 100,000), about 93 core-hours each,
  # 151 the longest, 6 GB: 1,440-min jobs that checkpoint every 30 min, resubmitted up to 10 times (the longest
  # run needs about 7 such jobs). Brazilian: 5 discs, 21,000-240,000 particles, 0.1-8.0 core-hours. Stability
  # sweep: 56 runs of 10,000 steps on the study's cylinder, 3 core-hours each. Calving: 9 runs, 0.3 core-hours.
  # Stretching: 28 runs, under a minute each. docs/cluster.md has the whole table; results/tables/estimate_check.md
  # how far the model is from real runs.
  packing: {runtime: 30, mem_mb: 2000}              # GenGeo, one thread: the cylinder about 13 min (estimate)
  uniaxial_compression_run: {runtime: 1440, mem_mb: 7500, retries: 10}
  brazilian_run: {runtime: 780, mem_mb: 3800}       # the g741 disc (240,000 particles) about 8 h; checkpoints every 30 min
  stability_run: {runtime: 280, mem_mb: 7500}
  stretching_run: {runtime: 10, mem_mb: 500}
  calving_settle: {runtime: 20, mem_mb: 500}
  calving_run: {runtime: 30, mem_mb: 1000}
  tables: {runtime: 30, mem_mb: 2000}               # measured at smoke size (light_rules.csv): kept generous

packings:
  # Study Section 4.2 / Appendix A: cylinder 0.2 m high, 0.1 m in diameter, radii 0.3-3 mm, GenGeo as in
  # config.yaml (the packer and its settings come from there). The study reports about 100,000 particles;
  # GenGeo at insertFails 1000 fills these radii (ratio 10) to about 500,000 (GenGeo model, see above).
  uniaxial_cylinder:
    shape: cylinder
    dims: [0.05, 0.2]             # radius, height (m)
    radius_range: [3.0e-4, 3.0e-3]
    seed: 1
  # Calving (Section 5.2, Table 13, Appendix B): the study's 3-D blocks 2 m deep at the study's radii, ice
  # 0.2-0.8 m (GenGeo 3-D: 4,020 spheres, as config.yaml) and water 0.067-0.267 m (about 3e5 spheres by GenGeo's
  # count at 0.2-0.4 m, 11,142, x (0.2/0.067)^3; the GenGeo model of analysis/cost). docs/calving.md.
  calving_ice: {shape: box, dims: [46.0, 10.0, 2.0], radius_range: [0.2, 0.8], seed: 1}
  calving_water: {shape: box, dims: [35.0, 20.0, 2.0], radius_range: [0.067, 0.267], seed: 2}
  # Brazilian (Section 4.3): the same 10 mm x 5 mm disc as config.yaml, at the study's own radii: Rmax
  # 0.2 mm, Rmin 0.1, 0.08, 0.06, 0.04, 0.027 mm (Rmax/Rmin 2 to 7.4): GenGeo gives 21,469 (made here) and
  # about 32,000, 55,000, 116,000 and 241,000 particles (GenGeo model; the study: 5e4 to 2e6).
  brazilian_g200: {shape: cylinder, dims: [0.005, 0.005], radius_range: [1.0e-4, 2.0e-4], seed: 1}
  brazilian_g250: {shape: cylinder, dims: [0.005, 0.005], radius_range: [8.0e-5, 2.0e-4], seed: 1}
  brazilian_g333: {shape: cylinder, dims: [0.005, 0.005], radius_range: [6.0e-5, 2.0e-4], seed: 1}
  brazilian_g500: {shape: cylinder, dims: [0.005, 0.005], radius_range: [4.0e-5, 2.0e-4], seed: 1}
  brazilian_g741: {shape: cylinder, dims: [0.005, 0.005], radius_range: [2.7e-5, 2.0e-4], seed: 1}
  # Stretching (Section 4.4) already runs at the study's size in config.yaml (plate 10 x 10 x 1 mm,
  # radii 0.1-0.3 mm): no entry here.

brazilian:
  # the study's whole Rmax/Rmin range 2-7.41 (the default leaves 7.41 out for time)
  packings: [brazilian_g200, brazilian_g250, brazilian_g333, brazilian_g500, brazilian_g741]

uniaxial_compression:
  # The study ran 2e6 steps of 5e-6 s; the time step here is set by the bonded network (much smaller
  # at a radius ratio of 10), so the step cap is raised to let every set reach failure or the strain cap.
  max_steps: 50000000

calving:
  # The study's 2e6 steps of 1e-4 s are 200 s under its gravity of 9.81 mm/s2, i.e. 200 / 31.6 = 6.3 s
  # under 9.81 m/s2 (docs/calving.md): runs go on 4.5 s after the impact (about 1.8 s after release).
  # Bond strength: the ice is config.yaml's; only the water is finer. Check the three design goals in
  # calving_claims.csv before trusting the receivers (`snakemake calving_cohesion` searches the cohesion).
  after_impact_s: 4.5
