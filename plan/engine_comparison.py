"""The study's own engine beside YADE (rules/engine_comparison.smk, `snakemake engine_comparison`): ESyS-Particle
2.3.5 runs of the compression, Brazilian, stretching and calving scenes on the same GenGeo .geo and parameters as the
YADE runs of the same case, and on packings of other GenGeo seeds (`scatter.seeds`: ESyS's scatter between
realizations, beside the YADE/ESyS difference). Calving (`calving`: scenarios of the calving section) runs on the
YADE scene's ice packing and settled water (rule calving_settle).

A packing of another seed is named `<packing>@s<seed>` (the config's packing with only its seed changed).
"""
from plan import brazilian, calving, radius_ratio, stretching, uniaxial_compression
from plan.config import results, table
from plan.packings import resolved, spec_file

SEED_MARK = "@s"

# What the ESyS scenes import besides their own folder: plain-Python modules of yade_scripts/ and packing/.
SHARED_MODULES = ("yade_scripts/bounds.py", "yade_scripts/dem/records.py", "yade_scripts/dem/stops.py",
                  "yade_scripts/dem/packing_input.py", "yade_scripts/dem/provenance.py", "packing/gengeo_packing.py",
                  "yade_scripts/calving_scene.py")


def section(config):
    return config.get("engine_comparison") or {}


def esys(config):
    return section(config)["esys"]


def esys_settings(config):
    e = esys(config)
    return {"esys_workers": e["workers"], "esys_viscosity": e["viscosity"], "esys_static_mu": e["static_mu"]}


def split_seed(packing):
    """'<name>@s<seed>' -> (name, seed); a config packing name -> (name, None)."""
    if SEED_MARK in packing:
        name, seed = packing.rsplit(SEED_MARK, 1)
        return name, int(seed)
    return packing, None


def with_seed(packing, seed):
    return f"{packing}{SEED_MARK}{seed}"


def scatter_seeds(config, packing=None):
    """The other seeds ESyS runs on (those of `scatter.seeds`; none for a packing `scatter.packings` leaves out)."""
    scatter = section(config).get("scatter") or {}
    if packing is not None and packing not in scatter.get("packings", []):
        return []
    return list(scatter.get("seeds", []))


def packing_spec(config, packing):
    """The resolved spec of a config packing or of its `@s<seed>` twin."""
    name, seed = split_seed(packing)
    spec = resolved(config, config["packings"][name])
    if seed is not None:
        spec["seed"] = seed
    return spec


def packing_file(config, packing, ext="h5"):
    return spec_file(config, packing_spec(config, packing), ext)


def plate_file(config, seed_tag="", ext="h5"):
    """The stretching plate's packing file, or its twin of another seed (`seed_tag` '@s<seed>')."""
    return packing_file(config, config[stretching.NAME]["packing"] + seed_tag, ext)


def packing_specs(config):
    """The other seeds' packings of every packing the comparison runs ESyS on (rule `packing` makes them)."""
    names = {p for p, _ in cases(config)} | set(section(config).get("brazilian", []))
    if stretching_runs(config):
        names.add(config[stretching.NAME]["packing"])
    return [packing_spec(config, with_seed(n, seed)) for n in sorted(names) for seed in scatter_seeds(config, n)]


def _seeded(params, config, packing):
    """Params of a run on `packing` (a config packing or its seed twin): the seed of the packing it runs on."""
    params["seed"] = packing_spec(config, packing)["seed"]
    return params


def compression_params(config, packing, set_id):
    """The YADE compression run's own parameters (SI) on the packing, plus ESyS's settings."""
    params = uniaxial_compression.run_params(config, set_id, packing=split_seed(packing)[0])
    params.update({"packing": packing, **esys_settings(config)})
    return _seeded(params, config, packing)


def brazilian_params(config, packing):
    """The YADE Brazilian run's own parameters (SI) of the disc, plus ESyS's settings."""
    params = brazilian.run_params(config, split_seed(packing)[0])
    params.update({"packing": packing, **esys_settings(config)})
    return _seeded(params, config, packing)


def stretching_params(config, run_id, seed_tag=""):
    """The YADE stretching run's own parameters (SI), plus ESyS's; `seed_tag` '' or '@s<seed>' (the plate's seed)."""
    params = stretching.run_params(config, run_id)
    s = esys(config)["stretching"]
    params.update({"esys_workers": esys(config)["workers"], "esys_bond_scaling": s["bond_scaling"],
                   "esys_mass": s["mass"], "esys_clamp_k_factor": s["clamp_k_factor"],
                   "esys_bond_tolerance": s.get("bond_tolerance")})
    return _seeded(params, config, config[stretching.NAME]["packing"] + seed_tag)


def cases(config):
    """The compression cases [(packing, set_id), ...]."""
    return [tuple(case) for case in section(config).get("compression", [])]


def case_table(config):
    """[packing, Rmax/Rmin, set_id] of every compression case (analysis/engine_comparison.py)."""
    return [[p, radius_ratio.ratio_of(config, p), s] for p, s in cases(config)]


def yade_record(config, packing, set_id):
    """The YADE record of the same case: rule uniaxial_compression_run's on its packing, else radius_ratio_run's."""
    if packing == config[uniaxial_compression.NAME]["packing"]:
        return uniaxial_compression.record(config, set_id)
    return radius_ratio.record(config, packing, set_id)


def esys_compression_record(config, packing, set_id):
    return results(config, "runs", "esys", "uniaxial_compression", packing, f"{set_id}.h5")


def compression_records(config, engine):
    if engine == "esys":
        return [esys_compression_record(config, p, s) for p, s in cases(config)]
    return [yade_record(config, p, s) for p, s in cases(config)]


def brazilian_records(config, engine):
    folder = "runs/esys/brazilian" if engine == "esys" else "runs/brazilian"
    return [brazilian.record(config, name, folder) for name in section(config).get("brazilian", [])]


def esys_stretching_record(config, run_id, seed_tag=""):
    return stretching.record(config, run_id + seed_tag, "runs/esys/stretching")


def scatter_records(config):
    """{kind: [[the other seeds' ESyS records of case 1], ...]} in the order of the cases (kinds: compression,
    brazilian, stretching); the seed-1 record is the case's own (compression_records etc.)."""
    plate = config[stretching.NAME]["packing"]
    return {
        "compression": [[esys_compression_record(config, with_seed(p, seed), s) for seed in scatter_seeds(config, p)]
                        for p, s in cases(config)],
        "brazilian": [[brazilian.record(config, with_seed(n, seed), "runs/esys/brazilian")
                       for seed in scatter_seeds(config, n)] for n in section(config).get("brazilian", [])],
        "stretching": [[esys_stretching_record(config, r, SEED_MARK + str(seed)) for seed in scatter_seeds(config, plate)]
                       for r in stretching_runs(config)],
    }


def scatter_files(config):
    return [path for runs in scatter_records(config).values() for case in runs for path in case]


def stretching_runs(config):
    s = section(config).get("stretching") or {}
    return [stretching.run_id(m, v) for m in s.get("models", []) for v in s.get("velocities", [])]


def stretching_records(config, engine):
    folder = "runs/esys/stretching" if engine == "esys" else "runs/stretching"
    return [stretching.record(config, r, folder) for r in stretching_runs(config)]


def calving_cases(config):
    """The calving scenarios ESyS runs (`engine_comparison.calving`, run ids of the calving section)."""
    return list(section(config).get("calving") or [])


def calving_params(config, scenario):
    """The YADE calving run's own parameters (SI) of the scenario, plus ESyS's settings."""
    params = calving.run_params(config, scenario)
    params.update(esys_settings(config))
    return params


def calving_ice_file(config, ext="h5"):
    return packing_file(config, config[calving.NAME]["ice_packing"], ext)


def esys_calving_record(config, scenario):
    return results(config, "runs", "esys", "calving", f"{scenario}.h5")


def calving_records(config, engine):
    if engine == "esys":
        return [esys_calving_record(config, s) for s in calving_cases(config)]
    return [calving.record(config, s) for s in calving_cases(config)]


def outputs(config):
    any_case = cases(config) or section(config).get("brazilian") or stretching_runs(config) or calving_cases(config)
    return [table(config, "engine_comparison", ext) for ext in ("csv", "md")] if any_case else []
