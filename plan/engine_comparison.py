"""The study's own engine beside YADE (rules/engine_comparison.smk, `snakemake engine_comparison`): ESyS-Particle
2.3.5 runs of the compression, Brazilian and stretching scenes on the same GenGeo .geo and parameters as the YADE
runs of the same case.
"""
from plan import brazilian, radius_ratio, stretching, uniaxial_compression
from plan.config import results, table

# What the ESyS scenes import besides their own folder: plain-Python modules of yade_scripts/ and packing/.
SHARED_MODULES = ("yade_scripts/bounds.py", "yade_scripts/dem/records.py", "yade_scripts/dem/stops.py",
                  "yade_scripts/dem/packing_input.py", "yade_scripts/dem/provenance.py", "packing/gengeo_packing.py")


def section(config):
    return config.get("engine_comparison") or {}


def esys(config):
    return section(config)["esys"]


def esys_settings(config):
    e = esys(config)
    return {"esys_workers": e["workers"], "esys_viscosity": e["viscosity"], "esys_static_mu": e["static_mu"]}


def compression_params(config, packing, set_id):
    """The YADE compression run's own parameters (SI) on the packing, plus ESyS's settings."""
    params = uniaxial_compression.run_params(config, set_id, packing=packing)
    params.update({"packing": packing, **esys_settings(config)})
    return params


def brazilian_params(config, packing):
    """The YADE Brazilian run's own parameters (SI) of the disc, plus ESyS's settings."""
    params = brazilian.run_params(config, packing)
    params.update({"packing": packing, **esys_settings(config)})
    return params


def stretching_params(config, run_id):
    """The YADE stretching run's own parameters (SI), plus ESyS's."""
    params = stretching.run_params(config, run_id)
    s = esys(config)["stretching"]
    params.update({"esys_workers": esys(config)["workers"], "esys_bond_scaling": s["bond_scaling"],
                   "esys_mass": s["mass"], "esys_clamp_k_factor": s["clamp_k_factor"],
                   "esys_bond_tolerance": s.get("bond_tolerance")})
    return params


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


def compression_records(config, engine):
    if engine == "esys":
        return [results(config, "runs", "esys", "uniaxial_compression", p, f"{s}.h5") for p, s in cases(config)]
    return [yade_record(config, p, s) for p, s in cases(config)]


def brazilian_records(config, engine):
    folder = "runs/esys/brazilian" if engine == "esys" else "runs/brazilian"
    return [brazilian.record(config, name, folder) for name in section(config).get("brazilian", [])]


def stretching_runs(config):
    s = section(config).get("stretching") or {}
    return [stretching.run_id(m, v) for m in s.get("models", []) for v in s.get("velocities", [])]


def stretching_records(config, engine):
    folder = "runs/esys/stretching" if engine == "esys" else "runs/stretching"
    return [stretching.record(config, r, folder) for r in stretching_runs(config)]


def outputs(config):
    any_case = cases(config) or section(config).get("brazilian") or stretching_runs(config)
    return [table(config, "engine_comparison", ext) for ext in ("csv", "md")] if any_case else []
