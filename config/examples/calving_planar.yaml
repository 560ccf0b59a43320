# The cheap planar calving scene (docs/calving.md "Planar option"): one layer of GenGeo 2-D discs in the mid-plane of
# the 2 m deep model instead of Appendix B's 3-D blocks; about 3,300 particles against 7,300, and each scenario a
# few times faster. Its results are the planar model's, not the study's (the main body of the planar layer cracks
# at the study's cohesion: docs/calving.md). Merged over config/config.yaml:
#   .venv/bin/snakemake results_planar/tables/calving_claims.csv --profile profiles/default --configfile config/examples/calving_planar.yaml
results_dir: results_planar         # a results dir of its own: the default's calving tables stay as they are

scenes: [calving]

calving:
  ice_packing: calving_ice_planar
  water_packing: calving_water_planar
  receivers:
    radius_m: 1.0                   # in the plane: about 6-8 discs per receiver

uncertainty:
  calving: []
