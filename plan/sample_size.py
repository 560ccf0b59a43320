"""The headline at the study's resolution (rules/sample_size.smk, `snakemake sample_size`): one
compression parameter set, elastic only (a small strain cap), on GenGeo cylinders of Rmax/Rmin 10 whose radius is
`sizes` x Rmax (height `height_over_radius` x radius, the study's 2:1), in YADE and in ESyS-Particle, so that macro E /
micro E can be read against cylinder radius / Rmax and extrapolated to the study's 16.7 (radius 50 mm, Rmax 3 mm).

A run is (engine, packing id, set_id); its packing is made by the packing rule like every other (packings.specs
collects `packing_specs`). `count_test`: the same YADE run at the smallest size on packings of other GenGeo
insert_fails (the setting that gives the study's count density, `gengeo_counts`).
"""
from plan import engine_comparison, uniaxial_compression
from plan.config import figure, results, table
from plan.packings import packing_id, resolved, spec_file

NAME = "sample_size"
ENGINES = ("yade", "esys")
DIMS_DIGITS = 6  # cylinder dims rounded to 1 um: sizes 3.3333333 x 7.5 mm give the 0.025 x 0.1 m of uniaxial_ratio10


def section(config):
    return config.get(NAME) or {}


def size_spec(config, size, insert_fails=None):
    """The resolved GenGeo spec of the cylinder of radius `size` x Rmax (and GenGeo's insert_fails if given)."""
    s = section(config)
    rmin, rmax = s["radius_range"]
    radius = round(size * rmax, DIMS_DIGITS)
    spec = {"packer": "gengeo", "shape": "cylinder", "dims": [radius, round(s["height_over_radius"] * radius, DIMS_DIGITS)],
            "radius_range": [rmin, rmax], "seed": s["seed"]}
    if insert_fails is not None:
        spec["gengeo"] = {"insert_fails": int(insert_fails)}
    return resolved(config, spec)


def sizes(config, engine):
    """The sizes (cylinder radius / Rmax) an engine runs: `sizes`, or `esys_sizes` for ESyS when given."""
    s = section(config)
    if engine not in s.get("engines", []):
        return []
    return list(s.get(f"{engine}_sizes") or s.get("sizes", []))


def count_test_specs(config):
    s = section(config)
    smallest = min(s.get("sizes", [0]) or [0])
    return [size_spec(config, smallest, f) for f in (s.get("count_test") or {}).get("insert_fails", [])]


def packing_specs(config):
    """Every packing the study runs on (rule packing_gengeo makes them)."""
    if not section(config):
        return []
    out = [size_spec(config, x) for e in ENGINES for x in sizes(config, e)]
    return out + count_test_specs(config)


def specs_by_id(config):
    return {packing_id(config, spec): spec for spec in packing_specs(config)}


def packing_file(config, pid, ext="h5"):
    return spec_file(config, specs_by_id(config)[pid], ext)


def radius_over_rmax(spec):
    return spec["dims"][0] / spec["radius_range"][1]


def run_params(config, engine, pid, set_id):
    """The compression set's own parameters with the study's overrides (strain cap), on packing `pid`."""
    spec = specs_by_id(config)[pid]
    params = uniaxial_compression.run_params(config, set_id)
    params.update(section(config).get("overrides") or {})
    params.update({"packing": pid, "seed": spec["seed"], "radius_over_rmax": radius_over_rmax(spec),
                   "radius_ratio": spec["radius_range"][1] / spec["radius_range"][0],
                   "insert_fails": spec["gengeo"]["insert_fails"], "sample_size_engine": engine})
    if engine == "esys":
        params.update(engine_comparison.esys_settings(config))
    return params


def runs(config):
    """[(engine, packing id)] of every run (the set is `set_id`)."""
    out = [(e, packing_id(config, size_spec(config, x))) for e in ENGINES for x in sizes(config, e)]
    if section(config).get("engines") and "yade" in section(config)["engines"]:
        out += [("yade", packing_id(config, spec)) for spec in count_test_specs(config)]
    return out


def record(config, engine, pid):
    return results(config, "runs", NAME, engine, pid, f"{section(config)['set_id']}.h5")


def records(config, engine=None):
    return [record(config, e, pid) for e, pid in runs(config) if engine in (None, e)]


def benchmark(config, engine, pid):
    return results(config, "benchmarks", NAME, engine, pid, f"{section(config)['set_id']}.tsv")


def benchmarks(config, engine=None):
    """The runs' benchmark files, in the order of records(config, engine)."""
    return [benchmark(config, e, pid) for e, pid in runs(config) if engine in (None, e)]


def analysis_params(config):
    """What analysis/sample_size.py needs besides the records."""
    s = section(config)
    return {"study_radius_over_rmax": s["study_radius_over_rmax"], "tolerance": s["tolerance"],
            "insert_fails_default": config["gengeo"]["defaults"]["insert_fails"],
            "height_over_radius": s["height_over_radius"],
            "study_count": (s.get("gengeo_counts") or {}).get("study_count", 1e5)}


def count_args(config):
    """Command-line arguments of packing/gengeo_count_density.py (the GenGeo count-density table)."""
    c = section(config)["gengeo_counts"]
    spec = size_spec(config, c["size"])
    g = spec["gengeo"]
    return (f"--dims {' '.join(str(d) for d in spec['dims'])} --radius-range {' '.join(str(r) for r in spec['radius_range'])}"
            f" --seed {spec['seed']} --insert-fails {' '.join(str(f) for f in c['insert_fails'])}"
            f" --old-seeding {' '.join(str(int(o)) for o in c['old_seeding'])} --max-iter {g['max_iter']}"
            f" --tolerance {g['tolerance']} --length-unit {g['length_unit']}"
            f" --study-dims {' '.join(str(d) for d in c['study_dims'])}"
            f" --study-radius-range {' '.join(str(r) for r in c['study_radius_range'])} --study-count {c['study_count']}"
            + (f" --study-insert-fails {' '.join(str(f) for f in c['study_insert_fails'])}"
               if c.get("study_insert_fails") else ""))


def count_outputs(config):
    if not section(config).get("gengeo_counts"):
        return []
    return [table(config, "gengeo_count_density", ext) for ext in ("csv", "md")]


def outputs(config):
    if not runs(config):
        return count_outputs(config)
    return ([table(config, f"uniaxial_sample_size{part}", ext) for part in ("", "_fit") for ext in ("csv", "md")]
            + [figure(config, "uniaxial_sample_size")] + count_outputs(config))
