# The study's sizes (Klejment 2020), for a cluster. Only what differs from config/config.yaml is given;
# Snakemake merges this file over it:
#
#   make estimate CONFIG=config/paper.yaml                                   # jobs, core-hours, memory first
#   snakemake --profile profiles/slurm --configfile config/paper.yaml        # then submit (docs/cluster.md)
#
# Resources below come from `make estimate` with the throughput measured on a 2-core workstation
# (analysis/cost/throughput.csv); re-measure on the cluster's nodes before a large submission.
results_dir: results_paper

yade:
  checkpoint_minutes: 30          # runs of many hours save their state every 30 min and resume after a timeout

resources:
  # runtime in minutes per job (one core each), mem_mb per job. `make estimate CONFIG=config/paper.yaml` on
  # GenGeo packings at Appendix B's settings (insertFails 1000; counts estimated from the GenGeo packings
  # measured here, `GenGeoModel` in analysis/cost/estimate.py, rough): the study's cylinder holds about
  # 580,000 spheres (the study reports about 100,000), its packing about 45 min; a compression run about
  # 120 core-hours expected (4,700 for the 39 sets, 24,000 if every set ran to the strain cap), 5 GB.
  # A run outlasts any single Slurm job: it saves a checkpoint every 30 min and resumes on each retry, so
  # raise `retries` in profiles/slurm (a run needs 5-8 days of one core: as many 24-h jobs) or the runtime.
  packing: {runtime: 720, mem_mb: 8000}
  uniaxial_compression_run: {runtime: 1440, mem_mb: 8000}
  tables: {runtime: 30, mem_mb: 2000}
  # calving at the study's radii: ~21,500 particles, dt ~3e-5 s (water rmin 0.067 m), ~2e5 steps: ~2.5 core-hours per run (rough)
  calving_run: {runtime: 360, mem_mb: 2000}

packings:
  # Study Section 4.2 / Appendix A: cylinder 0.2 m high, 0.1 m in diameter, radii 0.3-3 mm, GenGeo as in
  # config.yaml (the packer and its settings come from there). The study reports about 100,000 particles;
  # GenGeo at insertFails 1000 fills these radii (ratio 10) to about 580,000 (estimate, see above).
  uniaxial_cylinder:
    shape: cylinder
    dims: [0.05, 0.2]             # radius, height (m)
    radius_range: [3.0e-4, 3.0e-3]
    seed: 1
  # Calving (Section 5.2, Table 13): the study's radii, ice 0.2-0.8 m and water 0.067-0.267 m, in the
  # same planar slabs as config.yaml (GenGeo 2-D: about 1,500 ice and 20,000 water discs, estimated; the
  # study's 3D blocks would hold far more water particles). docs/calving.md.
  calving_ice: {shape: slab, dims: [46.0, 10.0, 2.0], radius_range: [0.2, 0.8], seed: 1}
  calving_water: {shape: slab, dims: [35.0, 20.0, 2.0], radius_range: [0.067, 0.267], seed: 2}
  # Brazilian (Section 4.3): the same 10 mm x 5 mm disc as config.yaml, at the study's own radii: Rmax
  # 0.2 mm, Rmin 0.1, 0.08, 0.06, 0.04, 0.027 mm (Rmax/Rmin 2 to 7.4): GenGeo gives about 21,000, 32,000,
  # 57,000, 125,000 and 270,000 particles (estimated; the study: 5e4 to 2e6).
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
  # Bond strength: at 0.2-0.8 m the root of the overhang has fewer bonds across it; check the three
  # design goals in calving_claims.csv before trusting the receivers (cohesion_Pa may need recalibration).
  after_impact_s: 4.5
