"""Packings: one file per (packer and its settings, shape, dims, radius range, seed), shared by every run on it.

GenGeo (packing/gengeo_packing.py, the study's packer, the default) also writes its .geo file and the bond list;
`grown` is packing/make_packing.py (YADE). A packing is named in config `packings:`; its file is named by its spec.
"""
from plan.config import enabled, results, table


def resolved(config, spec):
    """The spec with its packer and, for GenGeo, every setting (config gengeo.defaults under its own)."""
    spec = dict(spec)
    spec.setdefault("packer", "gengeo")
    if spec["packer"] == "gengeo":
        spec["gengeo"] = {**config["gengeo"]["defaults"], **spec.get("gengeo", {})}
    else:
        spec.pop("gengeo", None)
    return spec


def packing_id(config, spec):
    """File name of a packing; a grown packing keeps the name it had before GenGeo became the default."""
    spec = resolved(config, spec)
    dims = "x".join(f"{d:g}" for d in spec["dims"])
    rmin, rmax = spec["radius_range"]
    name = f"{spec['shape']}_{dims}_r{rmin:g}-{rmax:g}_s{spec['seed']}"
    if spec["packer"] == "grown":
        return name
    g = spec["gengeo"]
    return (f"gengeo_{name}_f{g['insert_fails']}_i{g['max_iter']}_t{g['tolerance']:g}_b{g['bond_tolerance']:g}"
            f"_u{g['length_unit']:g}")


def spec_file(config, spec, ext="h5"):
    return results(config, "packings", f"{packing_id(config, spec)}.{ext}")


def packing_file(config, name, ext="h5"):
    """Path of the packing named `name` in config['packings'] (ext 'geo': GenGeo's own file beside it)."""
    return spec_file(config, config["packings"][name], ext)


def specs(config):
    """packing id -> resolved spec of every packing a rule may make: the config's, the ladder rungs', the engine
    comparison's and the seed scatter's other seeds, and the sample-size study's cylinders."""
    from plan import engine_comparison, ladder, sample_size, uncertainty

    out = {packing_id(config, spec): resolved(config, spec) for spec in config["packings"].values()}
    for study in (ladder, engine_comparison, uncertainty, sample_size):
        for spec in study.packing_specs(config):
            out.setdefault(packing_id(config, spec), spec)
    return out


def packer_args(spec):
    """Command-line arguments both packers take."""
    return (f"--shape {spec['shape']} --dims {' '.join(str(d) for d in spec['dims'])}"
            f" --radius-range {' '.join(str(r) for r in spec['radius_range'])} --seed {spec['seed']}")


def gengeo_args(spec):
    g = spec["gengeo"]
    return (f"--insert-fails {g['insert_fails']} --max-iter {g['max_iter']} --tolerance {g['tolerance']}"
            f" --bond-tolerance {g['bond_tolerance']} --length-unit {g['length_unit']}")


def scene_of(config, name):
    """The scene whose section names packing `name` ('' if none): the table puts the study's count beside it."""
    from plan.scenes import SCENES

    for scene, module in SCENES.items():
        if name in module.packings(config):
            return scene
    return ""


def tabled(config):
    """The packings the enabled scenes run on (others in `packings:`, e.g. the radius-ratio cylinders or the
    defaults a smaller config leaves in place, are not built for the table)."""
    return [name for name in config["packings"] if scene_of(config, name) and enabled(config, scene_of(config, name))]


def table_names(config):
    """[config name, scene] of every packing the table lists, in the order of its inputs."""
    return [[name, scene_of(config, name)] for name in tabled(config)]


def table_outputs(config):
    return [table(config, "packings", ext) for ext in ("csv", "md")]
