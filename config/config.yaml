# Default, laptop-scale study (2 cores). Every key is checked against config/schema.yaml at start.
# Units are SI unless a key says otherwise. The reasoning behind each choice: docs/<scene>.md.

results_dir: results
reference_dir: reference          # the study's own tables (CSV), copied from the study
tables_only: false                # true (make tables): no rule packs or simulates, tables from the records on disk

scenes: [uniaxial_compression, brazilian, calving, stretching]    # scenes the default target builds
tier: laptop                      # the packing scale of this config, stamped on every table (column `tier`)

# The DEM model every YADE scene runs (yade_scripts/dem/esys_model.py; docs/engine_comparison.md "The study's model
# in YADE"). esys: the study's engine's, ESyS-Particle 2.3.5's, read from its source: beam from the centre distance
# at bonding, bending moment 0.5 kb theta, breaking rule with the moments, contact and wall stiffness, clamps glued by
# springs. yade: YADE's CohFrictPhys conventions (bending kr theta, `criterion` of each scene, YADE's stiffnesses).
engine_model: esys
esys_rule:                        # engine_model esys: how ESyS's rule with the moments is applied (MomentRule)
  check: scheduled                # scheduled: a bond's moment terms refreshed the sooner the nearer it is to breaking, every
                                  # step above 1 - margin; every_step: every bond every step (the reference)
  margin: 0.1                     # scheduled: bonds whose failure index is above 1 - margin are refreshed every step
  index_growth: 0.02              # scheduled: a bond at index f is refreshed again before f could pass 1 - margin growing by
                                  # this much per step (docs/engine_comparison.md: the cost and error of the choice) ...
  index_growth_intact: 0.005      # ... by this much before the first broken bond is found (no load redistributed yet) ...
  index_growth_near: 0.1          # ... and by this much for `near_steps` steps for the bonds of a broken bond's particles
  near_steps: 50
  safety: 2.0                     # ... or by this x the fastest growth of a bond away from breaks measured lately, if faster
  max_interval: 200               # scheduled: most steps between two refreshes of a bond

yade:
  executable: yade                # Debian's yade 2023.02a
  threads: 1                      # -j1: on 2 cores one thread per run is fastest; runs go in parallel
  checkpoint_minutes: 0           # save a run's state every N wall-clock minutes and resume from it (0: off; docs/cluster.md)

gengeo:                           # GenGeo, the study's packer (packing/gengeo_packing.py); packings with packer: gengeo
  python: /usr/bin/python3        # Debian's python3-gengeo 1.4 imports only in the system Python
  # Appendix B's settings, lengths in the study's mm; a packing's own `gengeo:` block overrides any of them.
  defaults: {insert_fails: 1000, max_iter: 1000, tolerance: 1.0e-6, bond_tolerance: 1.0e-5, length_unit: 1.0e-3}

container:                        # every job in the workflow's image (docs/container.md; profiles/slurm-apptainer)
  image: ""                       # e.g. dem.sif (apptainer build dem.sif container/Apptainer.def); empty: no container
  python: /opt/dem/.venv/bin/python  # the image's venv: the analysis runs there instead of in Snakemake's own
grainlearning:                    # GrainLearning 2.0.5 (calibration, rules/calibration.smk): numpy < 2, so a venv of its own
  python: .venv-gl/bin/python     # built by `make install` from requirements-calibration.txt (relative to the workflow dir)

resources:                        # per rule; Slurm reads runtime (min) and mem_mb from here
  default: {runtime: 30, mem_mb: 1000}
  packing: {runtime: 60, mem_mb: 2000}
  uniaxial_compression_run: {runtime: 60, mem_mb: 2000}
  brazilian_run: {runtime: 30, mem_mb: 1000}
  tables: {runtime: 10, mem_mb: 2000}
  calving_settle: {runtime: 20, mem_mb: 1500}
  calving_run: {runtime: 30, mem_mb: 1500}
  stretching_run: {runtime: 20, mem_mb: 1000}
  calibration_step: {runtime: 10, mem_mb: 1000}   # GrainLearning's steps and the calibration's tables

packings:
  # Every packing is GenGeo's (packer: gengeo, settings gengeo.defaults unless a packing's `gengeo:` says
  # otherwise); counts, bonds and times: results/tables/packings.csv. Counts below: seed 1 (water: 2),
  # measured with packing/gengeo_packing.py on the shared 2-core machine (load 4-5, so times are pessimistic).
  # The study's cylinder is 0.2 m x 0.1 m with radii 0.3-3 mm (~100k particles). At laptop scale the
  # cylinder is halved (0.1 m x 0.05 m, same height/diameter = 2) and the radii coarsened (ratio 3).
  uniaxial_cylinder:
    packer: gengeo
    shape: cylinder
    dims: [0.025, 0.1]            # radius, height (m)
    radius_range: [1.6e-3, 4.8e-3]  # GenGeo: 1,673 particles, 4,752 bonds, 2.3 s (1.2-3.6 mm: 4,110, too many for 39 sets)
    seed: 1
  # Brazilian discs (study Section 4.3): the study's disc (radius 5 mm, thickness 5 mm) with every radius
  # 2.5 x the study's (Rmax 0.5 mm for 0.2 mm), at the study's Rmax/Rmin = 2 to 7.4 (Rmin 0.1, 0.08,
  # 0.06, 0.04, 0.027 mm x 2.5). One packing per Rmin; name = g + 100 Rmax/Rmin.
  brazilian_g200: {packer: gengeo, shape: cylinder, dims: [0.005, 0.005], radius_range: [2.5e-4, 5.0e-4], seed: 1}   # 1,444 particles, 3,330 bonds, 4.7 s
  brazilian_g250: {packer: gengeo, shape: cylinder, dims: [0.005, 0.005], radius_range: [2.0e-4, 5.0e-4], seed: 1}   # 2,154, 5,692 bonds, 7.4 s
  brazilian_g333: {packer: gengeo, shape: cylinder, dims: [0.005, 0.005], radius_range: [1.5e-4, 5.0e-4], seed: 1}   # 3,513, 10,502 bonds, 11 s
  brazilian_g500: {packer: gengeo, shape: cylinder, dims: [0.005, 0.005], radius_range: [1.0e-4, 5.0e-4], seed: 1}   # 7,128, 23,609 bonds, 35 s
  brazilian_g741: {packer: gengeo, shape: cylinder, dims: [0.005, 0.005], radius_range: [6.75e-5, 5.0e-4], seed: 1}  # 12,601, 43,303 bonds, 93 s
  # Glacier calving (Appendix B): GenGeo 3-D blocks 2 m deep (InsertGenerator3D, as Appendix B), both coarser than
  # the study's for the budget (docs/calving.md "Scale"): ice 0.3-0.6 m (study 0.2-0.8 m), water 0.4-0.8 m (study
  # 0.067-0.267 m, about 3e5 spheres). The ice block is 35 m (main body) + 11 m (the longest overhang) long; shorter
  # overhangs are cut from it. calving_*_planar: the former planar scene (GenGeo 2-D, one layer of discs),
  # config/examples/calving_planar.yaml.
  calving_ice:
    packer: gengeo
    shape: box
    dims: [46.0, 10.0, 2.0]       # lx, ly (height), lz (depth)
    radius_range: [0.3, 0.6]      # GenGeo 3-D: 2,178 particles, 3,080 bonds (1.41 per particle), solid fraction 0.44, 4 s
    seed: 1
  calving_water:
    packer: gengeo
    shape: box
    dims: [35.0, 20.0, 2.0]       # the tank, 35 m x 20 m x 2 m; settled under gravity by rule calving_settle
    radius_range: [0.4, 0.8]      # GenGeo 3-D: 1,270 particles, 2 s (0.3-0.6: 3,284; 0.2-0.4: 11,142); its bonds are not used
    seed: 2
  calving_ice_planar:
    packer: gengeo
    shape: slab
    dims: [46.0, 10.0, 2.0]       # one layer of discs at z = lz/2
    radius_range: [0.25, 0.5]     # GenGeo 2-D: 930 particles, 1,221 bonds, 0.7 s
    seed: 1
  calving_water_planar:
    packer: gengeo
    shape: slab
    dims: [35.0, 20.0, 2.0]
    radius_range: [0.2, 0.4]      # GenGeo 2-D: 2,335 particles, 1.1 s
    seed: 2
  # Uniaxial stretching (Section 4.4): the study's plate at the study's size, 10 mm x 10 mm x 1 mm,
  # radii 0.1-0.3 mm, 3,576 particles in the study. GenGeo's count grows with insert_fails: 1,000: 2,924
  # (7 s); 10,000: 3,369 (45 s); 30,000: 3,420 (96 s; seed 2: 3,431); 50,000: 3,479 (160 s); 100,000: 3,539
  # (444 s). max_iter 100 instead of 1,000 leaves gaps above the bond tolerance (30,000: 1.6 bonds per particle).
  stretching_plate:
    packer: gengeo
    shape: box
    dims: [0.01, 0.01, 0.001]
    radius_range: [1.0e-4, 3.0e-4]
    seed: 1
    gengeo: {insert_fails: 50000} # 3,479 particles (2.7 % below the study's 3,576), 9,349 bonds, 160 s
  # The radius-ratio question (section radius_ratio): the default cylinder at Rmax 7.5 mm and Rmax/Rmin 3, 5, 10.
  uniaxial_ratio3: {packer: gengeo, shape: cylinder, dims: [0.025, 0.1], radius_range: [2.5e-3, 7.5e-3], seed: 1}
  uniaxial_ratio5: {packer: gengeo, shape: cylinder, dims: [0.025, 0.1], radius_range: [1.5e-3, 7.5e-3], seed: 1}
  uniaxial_ratio10: {packer: gengeo, shape: cylinder, dims: [0.025, 0.1], radius_range: [7.5e-4, 7.5e-3], seed: 1}

stretching:                       # uniaxial stretching, study Section 4.4, Tables 9-12 (docs/stretching.md)
  packing: stretching_plate
  models: {A: 500, B: 1000, C: 5000, D: 10000, E: 20000, F: 50000, G: 200000}   # Table 10 normalK
  run_models: all                 # or a list of model names
  units:
    # ESyS-Particle has no units. The study's scenes are in mm and s and it prints stresses in MPa, so
    # its unit system is mm, N, s (mass unit 1 t): normalK and shearK are N/mm^2 = MPa.
    modulus_to_Pa: 1.0e+6
  density_kg_m3: 1.0e+12          # unit density in mm-N-s units (1 t/mm^3; Table 9 sets none, assumed): keeps the study's wave speeds
  shearK: 100.0                   # NRotFrictionPrms shearK (study units), contacts between unbonded particles
  calibration_velocity: 1.0e-3    # m/s each clamp: the pull that gives macro E (Table 10)
  velocities: [5.0e-3, 1.0e-2, 5.0e-2]   # m/s each clamp (Table 11)
  break_distance: 0.5             # NRotBondPrms breakDistance (Fig. 7): broken when d - (R1+R2) > 0.5 (R1+R2)
  friction: 0.6                   # NRotFrictionPrms dynamicMu
  viscosity: 1.0                  # LinDampingPrms viscosity (1/s): drag -viscosity m v on every free particle
  drag_bins: 16                   # radius bins of LinearDragEngine (drag ~ r there, ~ m here): each bin exact, a particle within 8 %
  bond_detection_factor: 1.05     # grown packings only (GenGeo's own list: 9,349 bonds, 2.69 per particle; study 2.71)
  clamp_gap: 0.5                  # clamp layers: particles within 0.5 rmin of the faces y = 0 and y = ly
  dt_fraction: 0.5                # dt = fraction x min(Eq. 21, P-wave, network bound) ...
  allow_dt_above_bound: false
  max_strain_per_step: 4.0e-4     # ... and at most this clamp strain per step (4e-4 and 1e-4 gave the same curves)
  ramp_time_s: 0.01               # the study's ramp: 1000 steps of 1e-5 s
  record_strain: 2.0e-3           # strain between records
  tail_fraction: 0.1              # after the split, run on for 10 % of the split strain (the curves' tails)
  zero_stress_fraction: 0.02      # split also when the stress stays below 2 % of its peak ...
  zero_stress_strain: 0.05        # ... over a strain of 0.05
  calibration_drop_fraction: 0.2  # the calibration pull stops once its stress fell below 20 % of its peak
  strain_cap: 2.0
  max_steps: 1000000
  young_fit: [0.3, 0.8]           # macro E: slope of the calibration curve between 30 % and 80 % of its peak
  classifier: {window: 0.05, main_drop: 0.5, burst: 0.3, pre_peak: 0.2, noise: 0.15}   # analysis/stretching.py

brazilian:                        # Brazilian disc test, study Section 4.3 and Table 8 (docs/brazilian.md)
  # One run each. brazilian_g741 (Rmax/Rmin 7.41, the study's largest: 12,601 GenGeo particles, dt set by Rmin 67.5
  # um) is left out of the default for time: on 18 Dec 2026 it peaked (22.4 kN, d/D 0.016) after about 11,200 steps and
  # 12 minutes of a shared core, then held above 90 % of its peak to step 13,760 (d/D 0.022, 30 minutes), each step
  # ~5 x costlier as ESyS's rule refreshes every bond near breaking; its stop (load < 20 % of the peak, or d/D 0.1)
  # lay some 35,000 steps and hours further (docs/history.md "Verdicts that can fail"). The claims say they were judged over
  # 2-5 only; config/paper.yaml (and brazilian.packings extended) cover the study's 2-7.41.
  packings: [brazilian_g200, brazilian_g250, brazilian_g333, brazilian_g500]
  study_rmax: 2.0e-4              # the study's fixed Rmax (m); tables give each run's Rmin at the study's scale
  units: {young_to_Pa: 1.0e+6, cohesion_to_Pa: 1.0e+6}   # Table 8 youngsModulus and cohesion read in MPa
  young: 1.0e+5                   # Table 8 BrittleBeamPrms youngsModulus (MPa)
  poisson: 0.25                   # Table 8 poissonsRatio
  cohesion: 1.0e+3                # Table 8 cohesion (MPa)
  tan_angle: 1.0                  # Table 8 tanAngle
  friction: 0.4                   # contacts after breakage: Table 8 dynamicMu
  density: 2260.0                 # kg/m3; not in Table 8: the sandstone-like density of Section 4.2
  damping: 0.0                    # YADE local damping; the study's viscous 0.002 is negligible (as in compression)
  plate_young_factor: 10.0        # plate Young's modulus / bond E: the study's normalK/youngsModulus (rigid plates)
  dt_fraction: 0.5                # dt = fraction x min(Eq. 21, P-wave, bonded-network bound)
  allow_dt_above_bound: false
  velocity_over_c: 2.0e-3         # upper plate speed / sqrt(E/rho): about 25 wave transits of D to the peak. 4e-3 is not
                                  # quasi-static on GenGeo discs: the two plates' loads differ by 9-14 % before the first
                                  # break (3-6 % at 2e-3; tests/test_brazilian.py asks for < 10 %)
  ramp_transits: 10               # velocity ramp in P-wave transits of the diameter (a short ramp rings)
  records_per_transit: 10         # records per P-wave transit of the diameter (plate travel 2e-4 D)
  displacement_cap: 0.1           # stop at this plate travel / D if the disc has not split
  stop_drop_fraction: 0.2         # split: load below this fraction of its peak, after the ramp
  bond_detection_factor: 1.05     # grown packings only: pairs closer than 1.05 (R1+R2) are bonded (GenGeo: its own list)
  criterion: yade                 # yade: YADE's force criterion (Eq. 18); eq17: the study's Eq. 17 from Python;
                                  # esys: ESyS-Particle 2.3.5's BrittleBeam rule (forces in C++, moments from Python)
  eq17_every: 10                  # steps between Eq. 17 checks when criterion = eq17
  esys_every: 10                  # steps between checks of ESyS's moment terms when criterion = esys
  esys_beta1: 1.0                 # ESyS BrittleBeamPrms beta1 (weight of bending in its normal term; its default 1)
  esys_beta2: 1.0                 # ESyS beta2 (weight of twisting in its shear term; default 1)
  esys_truncated: 1.0             # ESyS truncated (tensile cut-off of its normal term; default 1; values > 1 act as 1)
  max_steps: 2000000

uniaxial_compression:
  packing: uniaxial_cylinder
  parameter_sets: config/uniaxial_parameter_sets.csv   # the study's Tables 2 and 4 (39 sets)
  sets: all                       # or a list of set_id values
  units:
    # The study prints micro Young's modulus in MPa and cohesion as "dimensionless". We read both in
    # MPa (the unit of youngsModulus in the same parameter set): with that reading the samples that
    # broke in the study are those with cohesion/E <= 0.01, as they are here. See docs/uniaxial_compression.md.
    young_to_Pa: 1.0e+6
    cohesion_to_Pa: 1.0e+6
  friction: 0.4                   # contacts after breakage; the study's dynamicMu (its staticMu 0.6 has no YADE twin)
  damping: 0.0                    # YADE local damping; the study's viscous 0.002 1/s is negligible in SI (README)
  dt_fraction: 0.5                # dt = fraction x min(Eq. 21, P-wave estimate)
  allow_dt_above_bound: false
  velocity_over_c: 2.0e-4           # upper limit of platen speed / P-wave speed sqrt(E/rho), each platen
  velocity_per_strength: 0.1      # v/c is at most this x cohesion/E (brittle sets are loaded slower)
  ramp_transits: 5                # velocity ramp length in P-wave transits of the sample height
  records_per_transit: 2          # records per P-wave transit of the sample height
  strain_cap: 0.05                # the study's total platen travel: 2e6 steps x 5e-6 s x 2 x 0.5 mm/s / 0.2 m
  stop_drop_fraction: 0.3         # failure: stress below this fraction of the peak, after the peak
  bond_detection_factor: 1.05     # grown packings only: pairs closer than 1.05 (R1+R2) are bonded (GenGeo: its own list)
  criterion: yade                 # yade: YADE's force criterion (Eq. 18); eq17: the study's Eq. 17 from Python;
                                  # esys: ESyS-Particle 2.3.5's BrittleBeam rule (forces in C++, moments from Python)
  eq17_every: 10                  # steps between Eq. 17 checks when criterion = eq17
  esys_every: 10                  # steps between checks of ESyS's moment terms when criterion = esys
  esys_beta1: 1.0                 # ESyS BrittleBeamPrms beta1 (weight of bending in its normal term; its default 1)
  esys_beta2: 1.0                 # ESyS beta2 (weight of twisting in its shear term; default 1)
  esys_truncated: 1.0             # ESyS truncated (tensile cut-off of its normal term; default 1; values > 1 act as 1)
  max_steps: 2000000

calving:
  # Glacier calving (study Section 5.2-5.3, Table 13, Appendix B); docs/calving.md explains every choice.
  ice_packing: calving_ice
  water_packing: calving_water
  heights_m: [3, 5, 10]           # fall heights: ledge above the settled water surface
  overhangs_m: [9, 10, 11]        # falling volumes 180, 200, 220 m3 (overhang x 10 m x 2 m)
  geometry:                       # Appendix B frame (GenGeo blocks and mesh files), m
    ledge_edge_x: -5.0            # cliff face (mesh "right wall for water") and end of the ledge mesh
    right_wall_x: 30.0            # plane wall behind the glacier
    left_wall_x: -40.0            # plane wall at the far end of the tank
    tank_bottom_y: -20.0          # tank bottom mesh
  gravity: 9.81                   # m/s2 (the study's scripts apply 9.81 in mm/s2, i.e. g/1000: docs/calving.md)
  ice:
    density: 940.0
    young_Pa: 1.0e+9              # the study's 1e6 x 1000: same E/(rho g L) as the study under g/1000
    poisson: 0.25
    cohesion_Pa: 4.0e+6           # from the design goals (snakemake calving_cohesion, results/tables/calving_cohesion.csv):
                                  # the study's similar 1e6 brings the 3-D main body down (4 % kept), 2e6 keeps 80 % at h10_L11
    tan_angle: 1.0
    friction: 0.4                 # contacts after breakage (the study's dynamicMu)
  water:
    density: 1000.0
    young_Pa: 1.0e+9
    ks_over_kn: 0.4               # YADE's `poisson` (ks/kn) = 1/(2(1+0.25)), as for the ice
    friction: 0.4                 # the study's FrictionPrms dynamicMu
  wall_young_Pa: 1.0e+9           # the study's walls have normalK = youngsModulus
  damping: 0.0                    # the study's viscous damping 0.002 1/s is negligible; local damping would slow the fall
  dt_fraction: 0.5
  allow_dt_above_bound: false
  bond_detection_factor: 1.05     # grown packings only (GenGeo: its own list)
  settle:                         # water settling under gravity before the ice is placed (cached rule)
    damping: 0.3                  # local damping, settling only
    kinetic_tolerance: 1.0e-5     # at rest: kinetic energy below this x m g H (the 3-D tank creeps at 2e-6 after 6 s, a
                                  # speed of about 1 cm/s; the impact brings in 1e-1 x m g H)
    min_time_s: 0.5
    max_time_s: 10.0
    check_interval_s: 0.05
  preload:                        # ice at rest on the ledge, overhang on a temporary support, before release
    damping: 0.3                  # local damping, preload only
    kinetic_tolerance: 1.0e-7     # at rest: kinetic energy below this x m_ice g h_ice
    min_time_s: 0.05
    max_time_s: 0.5               # 3-D blocks: Ek/(m g h_ice) 6e-6 after 1 s, the main body's stresses settled well before
  sample_rate_hz: 200.0           # receivers: mean acceleration over each 5 ms interval
  receivers:
    radius_m: 1.5                 # a receiver: the mass-weighted mean over the particles within 1.5 m of its point (at release)
    water:                        # x (m) and depth below the settled surface or height above the tank bottom (m), Fig. 54
                                  # as described in the text; the deep ones from the bottom: the settled surface depends
                                  # on the packing (the 3-D tank settles to y = -3.4 m), the bottom does not
      - {name: R1, x: -10.0, depth: 0.5}          # surface, below the falling block
      - {name: R2, x: -22.5, depth: 0.5}          # surface, mid-tank
      - {name: R3, x: -37.0, depth: 0.5}          # surface, far end
      - {name: R4, x: -10.0, above_bottom: 2.0}   # below the impact, near the bottom
      - {name: R5, x: -22.5, above_bottom: 2.0}   # near the bottom, mid-tank
      - {name: R6, x: -37.0, above_bottom: 2.0}   # bottom left corner
    ice:                          # x (m) and height above the ledge (m): increasing distance from the fracture at x = -5
      - {name: R1, x: -3.0, height: 5.0}
      - {name: R2, x: 3.0, height: 5.0}
      - {name: R3, x: 11.0, height: 5.0}
      - {name: R4, x: 21.0, height: 5.0}
  detach_fraction: 0.95           # broken off: this share of the overhang's particles (beyond main_body_margin_m) no
                                  # longer bonded to the main body
  after_impact_s: 3.0             # run this long after the block first touches the water (R3's peak comes 1.8-3.0 s after it)
  detach_timeout_s: 3.0           # give up if the overhang has not broken off by then
  max_time_s: 12.0
  max_steps: 1000000
  speed_cap_factor: 10.0          # watchdog: particle speed above this x free-fall speed from the ice top
  main_body_margin_m: 2.0         # the fracture zone's half-width: the design goals read the main body this far behind
                                  # the cliff edge and the overhang this far beyond it (the crack is a particle or two rough)
  analysis:
    main_event_fraction: 0.25     # main event: first to last sample with |a| >= this x the receiver's peak
    onset_fraction: 0.1           # onset: first sample after the trigger (water: first contact; ice: first bond broken)
                                  # with |a| >= this x the receiver's own peak after the trigger

calving_cohesion:
  # The ice cohesion from the study's three design goals (Section 5.2; rules/calving_cohesion.smk,
  # `snakemake calving_cohesion`, not in the default target; docs/calving_cohesion.md): each scenario at each cohesion,
  # everything else the calving section's, stopped after_impact_s after the impact (enough to see the break-up).
  # calving.ice.cohesion_Pa takes the admissible value with most room on both sides (the centre of the admissible
  # interval; results/tables/calving_cohesion.csv; tests/test_calving_cohesion.py checks they agree).
  scenarios: [h5_L10, h10_L11]    # scenarios of the calving section: the middle one; the longest overhang, highest fall
  cohesions_Pa: [1.0e+6, 2.0e+6, 4.0e+6, 8.0e+6]
  after_impact_s: 0.5

claims:
  # Every verdict in one table (results/tables/claims_summary.csv|md) and what would decide each undecided one
  # (claims_power.csv|md, priced at this scale and at the study's: study_scale over this file). A further tier (a
  # finished run of another config, e.g. at the study's resolution) adds its verdicts beside ours: tiers: {name: its
  # tables folder}.
  tiers: {}
  study_scale: [config/paper.yaml]

uncertainty:
  # The seed scatter every verdict carries (rules/uncertainty.smk, `snakemake uncertainty`; in the default target, as
  # the claims tables read it): these runs of the default study again on GenGeo packings of seeds 2 and 3 (calving:
  # the ice slab; the settled water is the default's). A case without its own seeds takes its scene's pooled relative
  # scatter (rms over the cases measured; analysis/uncertainty.py). Chosen for cost: the discs up to g333 (g500's two
  # seeds would add about 8 core-minutes), two stretching models (a plate of another seed costs GenGeo 3-4 minutes).
  seeds: [2, 3]
  uniaxial_compression: [d2260_t07, d940_t11]   # a brittle set of each density (macro E, nu, energy shares)
  brazilian: [brazilian_g200, brazilian_g250, brazilian_g333]
  stretching: [A_v5, G_v5]                      # the weakest and the stiffest model at Table 11's first velocity
  calving: [h5_L10]

ladder:
  # Error against run time (`snakemake ladder`, not in the default target): one run per scene,
  # each axis varied alone around the default config (radius scale 1, the scene's dt_fraction, rate 1),
  # plus the finest rung of all three axes at once, which is the reference of the errors.
  # radius_scales multiply every radius of the scene's packing(s) (coarser > 1 > finer); rate_factors
  # multiply the loading velocity (compression: velocity_over_c and velocity_per_strength). seeds: the base
  # rung again on packings of other seeds, the scatter between realizations that an error is read against.
  scenes: [uniaxial_compression, brazilian, stretching, calving]
  tolerance: 0.05                 # cheapest rung within 5 % of the reference (error_vs_runtime_cheapest.csv)
  uniaxial_compression: {run: d2260_t07, radius_scales: [1.5, 1.0, 0.7], dt_fractions: [0.25, 0.5, 0.9], rate_factors: [0.5, 1.0, 2.0], seeds: [2, 3]}
  brazilian: {run: brazilian_g200, radius_scales: [1.4, 1.0, 0.7], dt_fractions: [0.25, 0.5, 0.9], rate_factors: [0.5, 1.0, 2.0], seeds: [2, 3]}
  # stretching: model F at 5 mm/s, whose dt is set by stability (not by max_strain_per_step), so dt_fraction acts
  stretching: {run: F_v5, radius_scales: [1.4, 1.0, 0.75], dt_fractions: [0.25, 0.5, 0.9], rate_factors: [0.5, 1.0, 2.0], seeds: [2, 3]}
  # calving is loaded by gravity: no rate axis. R1's peak comes at the impact: 1 s after it is enough.
  # No seed rungs: each would need its own water settling (about a minute) besides the run.
  calving: {run: h5_L10, radius_scales: [1.3, 1.0, 0.8], dt_fractions: [0.25, 0.5, 0.9], rate_factors: [1.0], overrides: {after_impact_s: 1.0}}

radius_ratio:
  # The radius-ratio question (`snakemake radius_ratio`, not in the default target): macro/micro E
  # and macro nu of three sets (one brittle at C/E 1e-3, one at 1e-4, one with tan(phi) = 0) on GenGeo
  # cylinders of the default size at Rmax/Rmin 3, 5 and 10 (the study's 0.3-3.0 mm), Rmax 7.5 mm in each;
  # the default cylinder (ratio 3, 1.6-4.8 mm) is the resolution check of ratio 3.
  packings: [uniaxial_ratio3, uniaxial_cylinder, uniaxial_ratio5, uniaxial_ratio10]
  sets: [d2260_t07, d2260_t13, d940_t11]

engine_comparison:
  # The study's own engine beside YADE (rules/engine_comparison.smk, `snakemake engine_comparison`, not
  # in the default target; docs/engine_comparison.md): ESyS-Particle 2.3.5 (esys_scripts/) runs the compression,
  # Brazilian and stretching scenes on the same GenGeo .geo as the YADE run. The YADE records are those of rules
  # uniaxial_compression_run (the packing of uniaxial_compression), radius_ratio_run (any other cylinder),
  # brazilian_run and stretching_run.
  compression:                      # [packing, set]: breaks (C/E 1e-3); does not (C/E 0.1); tan(phi) = 0
    - [uniaxial_cylinder, d2260_t07]  # GenGeo cylinder at Rmax/Rmin 3
    - [uniaxial_cylinder, d2260_t04]
    - [uniaxial_cylinder, d940_t11]
    - [uniaxial_ratio10, d2260_t07]   # Rmax/Rmin 10 (6,266 particles)
    - [uniaxial_ratio10, d940_t11]
    # [uniaxial_ratio10, d2260_t04] (unbroken, to strain 0.05: 150,705 steps, ESyS 34 min and YADE 22 min on a core
    # each) is left out of the default for time; its row of 15 Dec 2026 is in docs/engine_comparison.md
  brazilian: [brazilian_g200, brazilian_g500]   # the smallest and the largest Rmax/Rmin of brazilian.packings
  stretching:
    models: [A, D, G]
    velocities: [1.0e-3, 5.0e-3]    # m/s: the calibration pull (macro E, Table 10) and Table 11's first velocity
  calving: [h5_L10]                 # calving scenarios: the YADE record of rule calving_run, its ice .geo and settled water
  scatter:                          # ESyS on packings of these GenGeo seeds too (the config's own are seed 1): the scatter
    seeds: [2, 3]                   # between realizations, beside the YADE/ESyS difference; on these packings' cases
    packings: [uniaxial_cylinder, brazilian_g200, brazilian_g500, stretching_plate]   # (ratio 10: 15 min more, left out)
  esys:
    workers: 1                    # ESyS worker processes (mpirun -np workers+1)
    viscosity: 0.002              # BrittleBeam scenes' LinDampingPrms and RotDampingPrms viscosity (1/s), the study's value
    static_mu: 0.6                # FrictionPrms staticMu, the study's (dynamicMu is the scene's friction)
    timeout_minutes: 60           # an ESyS job that has not ended by then is killed (a hung MPI job fails the rule)
    stretching:                   # the stretching scene's ESyS-only settings (its viscosity is stretching.viscosity)
      bond_scaling: true          # NRotBondPrms scaling: k = normalK (R1+R2)/4 (ESyS's default); false: k = normalK
      mass: density               # density: stretching.density_kg_m3; geo: none set (ESyS: unit density in model units, the same here)
      clamp_k_factor: 1.0         # clamp glue NRotBondedWallPrms normalK / bond normalK (Table 9: walls at the same normalK)

stability:
  # Numerical-stability sweep (rules/stability.smk, docs/stability.md): short runs of the compression
  # scene, one per case and dt factor, dt = factor x min(Eq. 21, YADE P-wave estimate) of the case's material
  # and the packing's radius range (the bonded network's bound is recorded, not applied). The other scene
  # keys (ramp, friction, criterion, ...) are those of uniaxial_compression.
  packing: uniaxial_cylinder
  max_steps: 10000                # planned steps of each run: stability, not failure. A blow-up is caught 14-76 steps in
                                  # (docs/stability.md): within the watchdog's 1 % for plans of 7,600+ steps
  records_per_transit: 4          # records per P-wave transit of the sample (energy balance, E_released)
  dt_factors: [0.5, 0.6, 0.7, 0.9, 1.0, 1.2, 2.0]   # x min(Eq. 21, P-wave); 0.6 and 0.7 bracket the network bound (~0.61)
  allow_dt_above_bound: true      # the override: without it factors above 1 are refused before any job starts
  imbalance_tolerance: 0.01       # a run that stays 'ok' but whose energy imbalance exceeds 1 % is flagged
  base:                           # the stiffest set of Tables 2 and 4 (E = 1e6 MPa), undamped
    density: 2260.0
    young_Pa: 1.0e+12
    poisson: 0.25
    cohesion_Pa: 1.0e+10
    tan_angle: 1.0
    damping: 0.0                  # no damping (the default study's value too)
    velocity_over_c: 2.0e-4       # the compression scene's cap ...
    velocity_per_strength: 0.1    # ... and its cohesion/E rule
  cases:                          # overrides of base ({}: base itself); names [A-Za-z0-9.]
    stiff: {}
    nu0.5: {poisson: 0.5}
    nu0.15: {poisson: 0.15}
    C1e6: {cohesion_Pa: 1.0e+6}   # cohesion over five decades (1e6 to 1e11 Pa with base 1e10)
    C1e8: {cohesion_Pa: 1.0e+8}
    C1e11: {cohesion_Pa: 1.0e+11}
    tan0: {tan_angle: 0.0}
    vmax: {velocity_over_c: 2.0e-3, velocity_per_strength: 100.0}   # 10 x the compression cap
  run_cases: all                  # or a list of case names

calibration: {}
  # Named calibrations (`snakemake calibrate`, rules/calibration.smk, docs/calibration.md, README "Calibration"): micro
  # parameters from target macro properties, GrainLearning proposing each iteration's samples and Snakemake running
  # them through the scenes' own rules. None here: the worked examples are config/calibration_identify.yaml and
  # config/calibration_sandstone.yaml (snakemake calibrate --configfile config/calibration_identify.yaml).

sample_size:
  # The headline at the study's resolution (rules/sample_size.smk, `snakemake sample_size`, not in the
  # default target; docs/sample_size.md): one set, elastic only, on GenGeo cylinders of Rmax/Rmin 10 whose radius is
  # `sizes` x Rmax (height 4 x radius, the study's 2:1), in YADE and ESyS; macro E / micro E extrapolated in
  # 1/(radius/Rmax) to the study's 16.7 (radius 50 mm, Rmax 3 mm). Packings: GenGeo at gengeo.defaults.
  set_id: d2260_t04               # E 1e5 MPa, nu 0.25 as d2260_t07 (the same elastic set) but C/E 0.1: no bond breaks
                                  # by strain 1e-3, and v/c 2e-4 (t07: 1e-4 and 1.5 % of its bonds broken at 1e-3)
  overrides: {strain_cap: 1.0e-3, records_per_transit: 4}   # elastic: the fit window (10-50 % of the last stress) is
                                  # strain 1e-4 to 5e-4; t07 capped at 1e-3 gave macro/micro E 2.555 against 2.547 to failure
  radius_range: [7.5e-4, 7.5e-3]  # Rmax/Rmin 10, as uniaxial_ratio10 (its packing is the 3.3333333 one)
  sizes: [3.3333333, 5.0, 6.6666667]   # cylinder radius / Rmax (dims rounded to 1 um: 0.025, 0.0375, 0.05 m)
  height_over_radius: 4.0
  seed: 1
  engines: [yade, esys]
  study_radius_over_rmax: 16.6666667   # the study: radius 50 mm, Rmax 3 mm
  tolerance: 0.15                 # 'reproduced': the study's 4.85 within our extrapolation x (1 +- 0.15) +- its 95 % half-width
  gengeo_counts:                  # GenGeo count density against insert_fails (results/tables/gengeo_count_density.csv)
    size: 3.3333333               # the cylinder packed (radius / Rmax), at radius_range
    insert_fails: [3, 10, 12, 15, 20, 30, 100, 300, 1000]
    old_seeding: [0, 1]           # GenGeo's seeding of the boundary: 0 new (the workflow's pin), 1 old
    study_dims: [0.05, 0.2]
    study_radius_range: [3.0e-4, 3.0e-3]
    study_count: 1.0e+5
    study_insert_fails: [10, 12, 15, 20, 30]   # GenGeo also fills the study's own cylinder (0.05 x 0.2 m, 0.3-3 mm)
  count_test: {insert_fails: [10, 12]}  # YADE at the smallest size on these insert_fails' packings: they bracket the
                                  # study's count density (x 125: 49,250 and 174,000 particles in its cylinder)
