# The study's sizes (Klejment 2020), for a cluster. Only what differs from config/config.yaml is given;
# Snakemake merges this file over it:
#
#   make estimate CONFIG=config/paper.yaml                                   # jobs, core-hours, memory first
#   snakemake --profile profiles/slurm --configfile config/paper.yaml        # then submit (docs/cluster.md)
#
# Resources below are the estimate's own suggestion (`--forceall --resources`), from the throughput measured on a
# 2-core workstation (analysis/cost/throughput.csv); re-measure on the cluster's nodes before a large submission
# (`python -m analysis.cost.estimate --measure`, about 15 minutes; threads: `python analysis/cost/bench_threads.py`).
results_dir: results_paper
tier: study                       # the study's packing sizes (every table's column `tier`)

yade:
  checkpoint_minutes: 30          # runs of many hours save their state every 30 min and resume after a timeout

resources:
  # The block `python -m analysis.cost.estimate --config config/paper.yaml --forceall --resources` prints (paste it
  # again after a change of the plan or of analysis/cost/*.csv; tests/test_paper_estimate.py fails while any rule
  # here asks for less than the estimate needs): runtime = 1.5 x the longest job's expected wall time, at most
  # 1,440 min for the scenes that checkpoint (compression, stability sweep, Brazilian: a timed-out run resumes on
  # its rule's retries) and the whole of it for those that cannot (calving and its water, stretching, packings);
  # mem_mb = 1.25 x the largest job's memory (at least 500). Numbers below from the estimate of 22 Dec 2026
  # (docs/cluster.md has the whole table; results/tables/yade_model/estimate_check.md how far the model is from real runs).
  # threads: 1 everywhere. YADE's OpenMP at 2 threads against 1 (engine_model esys, analysis/cost/thread_speedup.csv,
  # 22 Dec 2026): 1.33 x on a 90,000-particle cylinder at the study's radii, 1.22 x on the study-size Brazilian disc,
  # i.e. 2 cores at an efficiency of 0.67 and 0.61 (the estimate suggests threads only from 0.7). For the compression
  # runs, whose longest (190 h) sets the study's wall time, threads: 2 would make it 142 h (about 2 of 8 days less)
  # for 2,400 more core-hours (7,300 in all instead of 4,950): set it below if the wall time matters more.
  # Open: at the study's radii a compression step measured about 2 x the model's (docs/cluster.md, section 1): the
  # compression runs may need about twice the retries below; they resume from their checkpoints when resubmitted.
  packing: {runtime: 49, mem_mb: 500}                    # 21 GenGeo packings (one thread); the study's cylinder, about 613,000 spheres, 0.54 h
  uniaxial_compression_run: {runtime: 1440, mem_mb: 9200, threads: 1, retries: 13}   # 43 runs (39 sets, 4 seed-scatter) of about 613,000 particles, 190 h the longest: 1,440-min jobs that checkpoint every 30 min, resubmitted up to 13 times (the longest needs 9 such jobs)
  stability_run: {runtime: 340, mem_mb: 9200, threads: 1}   # 56 runs on the study's cylinder, 3.8 h the longest (10,000 steps)
  brazilian_run: {runtime: 481, mem_mb: 4500, threads: 1}   # 11 discs (5, 6 seed-scatter), 21,000-287,000 particles, 5.3 h the longest (g741); checkpoints
  stretching_run: {runtime: 10, mem_mb: 500, threads: 1}    # 32 runs of 3,479 particles, under a minute each
  calving_settle: {runtime: 370, mem_mb: 2200, threads: 1}  # the water at the study's radii (about 128,000 spheres) settles in 4.1 h; no checkpoint
  calving_run: {runtime: 1583, mem_mb: 2300, threads: 1}    # 11 runs (9, 2 seed-scatter) of about 132,000 particles, 17.6 h the longest; no checkpoint: one 26.4-h job (a partition that allows it: slurm_partition here)
  tables: {runtime: 10, mem_mb: 500}                     # the table rules, seconds each (light_rules.csv)

packings:
  # Study Section 4.2 / Appendix A: cylinder 0.2 m high, 0.1 m in diameter, radii 0.3-3 mm, GenGeo as in
  # config.yaml (the packer and its settings come from there). The study reports about 100,000 particles;
  # GenGeo at insertFails 1000 fills these radii (ratio 10) to about 613,000 (GenGeo model of analysis/cost, from the
  # GenGeo packings made here, one a quarter of this cylinder's radius and height at these radii: 89,834 particles).
  uniaxial_cylinder:
    shape: cylinder
    dims: [0.05, 0.2]             # radius, height (m)
    radius_range: [3.0e-4, 3.0e-3]
    seed: 1
  # Calving (Section 5.2, Table 13, Appendix B): the study's 3-D blocks 2 m deep at the study's radii, ice
  # 0.2-0.8 m (GenGeo 3-D: 4,020 spheres, as config.yaml) and water 0.067-0.267 m (about 128,000 spheres by the
  # GenGeo model of analysis/cost). docs/calving.md.
  calving_ice: {shape: box, dims: [46.0, 10.0, 2.0], radius_range: [0.2, 0.8], seed: 1}
  calving_water: {shape: box, dims: [35.0, 20.0, 2.0], radius_range: [0.067, 0.267], seed: 2}
  # Brazilian (Section 4.3): the same 10 mm x 5 mm disc as config.yaml, at the study's own radii: Rmax
  # 0.2 mm, Rmin 0.1, 0.08, 0.06, 0.04, 0.027 mm (Rmax/Rmin 2 to 7.4): GenGeo gives 21,469 (made here) and
  # about 34,000, 60,000, 133,000 and 287,000 particles (GenGeo model; the study: 5e4 to 2e6).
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
