"""Cost of one planned job, per scene: particles, time step, steps to the scene's stop, CPU seconds, memory.

Every simulating job is a YADE script (or GenGeo) whose command line the dry run gives; the estimator is
chosen by the script, so the rules that reuse a scene (ladder, radius ratio, stability, calibration) get the
scene's model. Steps come from the scene's own physics and stop rule (time step bound, loading speed, where
the default study's runs stopped: `model.FinishedRuns`); CPU seconds = set-up + steps x cost of a step at N
particles and the scene's record interval (`model.Throughput`). `cpu_s_upper` takes each run to its cap
(strain or displacement cap, max_time_s, max_steps).

`cpu_s` is the CPU time of one thread. A job with `threads` t (the dry run's; config resources.<rule>.threads) runs
its steps t-fold parallel at the measured speed-up s(t) (`model.ThreadSpeedup`): wall_s = set-up + (cpu_s - set-up)
/ s(t), and it holds t cores for that long: core_s = t x wall_s (likewise wall_s_upper, core_s_upper).
"""
import json
import math
import os
import re
import shlex

import numpy as np

from analysis.cost.model import (LIGHT_RULES, STOP_STRAIN, FinishedRuns, GenGeoModel, ThreadSpeedup, Throughput,
                                 network_over_pwave, packing_count, packing_of, read_csv, settle_time,
                                 settled_water_source, time_step)
from bounds import pwave_bound
from plan import config as plan_config

CHECKPOINTED = {"uniaxial_compression", "brazilian"}  # scene scripts with dem.checkpoint (resume after a timeout)
ESYS_SCENES = {"uniaxial_compression": lambda model, o: model.uniaxial_compression(o),  # esys_scripts/<scene>.py
               "brazilian": lambda model, o: model.brazilian(o), "stretching": lambda model, o: model.stretching(o)}
# docs/stability.md: runs above 1.107-1.139 x the network's Gershgorin bound blew up and the watchdog stopped
# them 14-76 steps in
UNSTABLE_OVER_NETWORK = 1.12
BLOW_UP_STEPS = 100


def shell_options(shell):
    """--option value pairs of a job's command line (up to the first redirection)."""
    words = shlex.split(shell.split(" > ")[0])
    options, key = {}, None
    for w in words:
        if w.startswith("--"):
            key = w[2:]
            options[key] = []
        elif key is not None:
            options[key].append(w)
    return {k: v[0] if len(v) == 1 else v for k, v in options.items()}


def scene_of(job):
    """The scene (or packer) a job runs, from the script on its command line ('esys_<scene>' for an ESyS-Particle
    run); None for the table rules."""
    shell = job.get("shell") or ""
    m = re.search(r"esys_scripts/launch\.py .*?esys_scripts/(\w+)\.py", shell)
    if m:
        return "esys_" + m.group(1)
    m = re.search(r"yade_scripts/(\w+)\.py", shell)
    if m:
        return m.group(1)
    if "packing/gengeo_packing.py" in shell:
        return "packing_gengeo"
    if "packing/make_packing.py" in shell:
        return "packing_grown"
    return None


class CostModel:
    """All measured inputs, loaded once; `job(job)` estimates one planned job."""

    def __init__(self, config_files, use_files=True, exclude_packings=()):
        self.thr = Throughput()
        self.speedup = ThreadSpeedup()
        self.finished = FinishedRuns()
        self.gengeo = GenGeoModel(exclude=exclude_packings)
        self.exclude_packings = list(exclude_packings)
        self.default = plan_config.load()
        self.network = self.finished.network_points(self.default, self.thr.grown_network)
        self.config = plan_config.load(*config_files)
        from plan import packings
        self.specs = packings.specs(self.config)
        self.use_files = use_files  # False: count every packing from its spec, as before any run (the check)
        self._packings = {}
        self.light = {r["rule"]: r for r in read_csv(LIGHT_RULES)}
        stops = read_csv(STOP_STRAIN)
        failed = [r for r in stops if str(r["stop_reason"]).startswith("failure")]
        self.stop_b, log_a = np.polyfit(np.log([r["cohesion_over_young"] for r in failed]),
                                        np.log([r["strain_stop"] for r in failed]), 1)
        self.stop_a = math.exp(log_a)

    def job(self, job):
        """The estimate of one planned job (None: no model), with its wall and core seconds at its threads."""
        scene = scene_of(job)
        est = self.light_rule(job) if scene is None else self.scene_job(scene, job)
        if est is not None:
            self.add_wall_time(est, int(job.get("threads", 1)))
        return est

    def add_wall_time(self, est, threads):
        """wall_s, core_s (and their upper bounds) of a job at `threads` threads. An ESyS-Particle run's cpu_s is
        core-seconds of all its workers already (`esys`); its wall time is taken as that sum (no speed-up counted,
        as before threads were priced)."""
        scene = est.get("scene") or ""
        speedup = 1.0 if scene.startswith("esys_") else self.speedup(scene, est["particles"], threads)
        setup = min(est.get("setup_s", 0.0), est["cpu_s"])
        est["threads"], est["speedup"] = threads, speedup
        for suffix in ("", "_upper"):
            cpu = est["cpu_s" + suffix]
            est["wall_s" + suffix] = cpu if scene.startswith("esys_") else setup + (cpu - setup) / speedup
            est["core_s" + suffix] = cpu if scene.startswith("esys_") else threads * est["wall_s" + suffix]
        return est

    def wall_at(self, est, threads):
        """Wall seconds of an estimated job if it ran at `threads` threads (what the resources suggestion weighs)."""
        return self.add_wall_time(dict(est), threads)["wall_s"]

    def scene_job(self, scene, job):
        estimator = {"uniaxial_compression": self.uniaxial_compression, "brazilian": self.brazilian,
                     "stretching": self.stretching, "calving": self.calving, "calving_settle": self.calving_settle,
                     "packing_gengeo": self.packing_gengeo, "packing_grown": self.packing_grown}.get(scene)
        if scene.startswith("esys_") and scene[5:] in ESYS_SCENES:
            est = self.esys(scene, job)
        elif estimator is None:  # a script with no model: named in the estimate, never guessed
            return None
        else:
            est = estimator(shell_options(job["shell"]))
        est["scene"] = scene
        est["checkpointed"] = scene in CHECKPOINTED
        return est

    def packing(self, path):
        """model.packing_of, once per packing: the paper plan runs about 100 jobs on one cylinder of 600,000 spheres."""
        if path not in self._packings:
            self._packings[path] = packing_of(path, self.gengeo, self.specs, self.use_files)
        return self._packings[path]

    def net(self, ratio):
        return network_over_pwave(self.network, ratio)

    def _cost(self, scene, n, steps, steps_upper, records_per_step, dt, **extra):
        step = self.thr.step_cpu(scene, n, records_per_step)
        setup = self.thr.setup(n, scene)
        return {"particles": n, "dt": dt, "steps": steps, "steps_upper": steps_upper, "cpu_s": setup + steps * step,
                "cpu_s_upper": setup + steps_upper * step, "setup_s": setup, "mem_mb": self.thr.memory_mb(n, scene),
                "records_per_step": records_per_step, **extra}

    def esys(self, scene, job):
        """An ESyS-Particle run of a scene: the YADE scene's steps (same params, stop rule and dt rule) times ESyS's
        steps / YADE's on the engine comparison's cases of the scene (`FinishedRuns.esys_step_ratio`: its bonds
        break sooner), at ESyS's own measured cost per step and record (kind esys_<scene> in throughput.csv), in
        core-seconds: the job holds `threads` cores (its workers; the master shares the first), assumed to scale
        perfectly. The upper bound: every run to the YADE scene's cap."""
        o = shell_options(job["shell"])
        yade = ESYS_SCENES[scene[5:]](self, o)
        records = yade.get("records_per_step") or self._compression_records_per_step(o, yade["dt"])
        steps = yade["steps"] * self.finished.esys_step_ratio(scene[5:])
        est = self._cost(scene, yade["particles"], steps, yade["steps_upper"], records, yade["dt"],
                         capped=yade.get("capped", False))
        est["mem_mb"] *= 1 + job.get("threads", 1)  # RSS of one rank (measured); the master and each worker hold one
        return est

    def _compression_records_per_step(self, o, dt):
        p = json.loads(o["params"])
        _, _, _, dims, _ = self.packing(o["packing"])
        transit = dims[-1] / math.sqrt(p["young_Pa"] / p["density"])
        return 1.0 / max(1, int(round(transit / dt / p["records_per_transit"])))

    # --- scenes ------------------------------------------------------------------------------------------

    def uniaxial_compression(self, o):
        """Platens at +-v: steps = (failure strain + ramp strain) H / (2 v dt); failure strain a (C/E)^b. A run of
        the stability sweep above the network's bound blows up and is stopped within BLOW_UP_STEPS."""
        p = json.loads(o["params"])
        n, rmin, rmax, dims, _ = self.packing(o["packing"])
        height = dims[-1]
        E, rho = p["young_Pa"], p["density"]
        c = math.sqrt(E / rho)
        network = self.net(rmax / rmin) * pwave_bound(rho, E, rmin)
        dt = time_step(rho, E, rmin, rmax, p["dt_fraction"], self.net(rmax / rmin))
        unstable = False
        if not p.get("network_bound", True):  # the stability sweep: dt from Eq. 21 / P-wave alone
            dt = time_step(rho, E, rmin, rmax, p["dt_fraction"])
            unstable = dt > UNSTABLE_OVER_NETWORK * network
        v_over_c = p["velocity_over_c"]
        if "velocity_per_strength" in p:  # as yade_scripts/uniaxial_compression.py computes it
            v_over_c = min(v_over_c, p["velocity_per_strength"] * p["cohesion_Pa"] / E)
        strain_per_step = 2.0 * v_over_c * c * dt / height
        ramp_steps = p.get("ramp_transits", 0) * (height / c) / dt
        failure = min(p["strain_cap"], self.stop_a * (p["cohesion_Pa"] / E) ** self.stop_b)

        def steps(strain):  # the ramp moves the platens half as far as full speed would
            return min(p["max_steps"], ramp_steps / 2.0 + strain / strain_per_step)

        expected, upper = steps(failure), steps(p["strain_cap"])
        if unstable:
            expected = min(expected, BLOW_UP_STEPS)
        per_step = n / self.thr.compression_rate(n)
        return {"particles": n, "dt": dt, "steps": expected, "steps_upper": upper,
                "cpu_s": self.thr.setup(n) + expected * per_step, "cpu_s_upper": self.thr.setup(n) + upper * per_step,
                "setup_s": self.thr.setup(n),
                "mem_mb": self.thr.memory_mb(n), "capped": expected >= p["max_steps"]}

    def brazilian(self, o):
        """Upper plate at v: steps = (ramp / 2 + plate travel at the stop / v) / dt; the travel at the stop
        (load fallen below stop_drop_fraction of Pmax) as a fraction of D from the default study's discs."""
        p = json.loads(o["params"])
        n, rmin, rmax, dims, _ = self.packing(o["packing"])
        diameter = 2.0 * dims[0]
        E, rho = p["young_Pa"], p["density"]
        c = math.sqrt(E / rho)
        dt = time_step(rho, E, rmin, rmax, p["dt_fraction"], self.net(rmax / rmin))
        speed, transit = p["velocity_over_c"] * c, diameter / c
        ramp_time = p["ramp_transits"] * transit
        travel = self.brazilian_stop_over_diameter(rmax / rmin) * diameter

        def steps(travel):
            return min(p["max_steps"], (ramp_time / 2.0 + travel / speed) / dt)

        record_every = max(1, int(round(transit / dt / p["records_per_transit"])))
        expected = steps(travel)
        return self._cost("brazilian", n, expected, steps(p["displacement_cap"] * diameter), 1.0 / record_every, dt,
                          capped=expected >= p["max_steps"])

    def brazilian_stop_over_diameter(self, ratio):
        """Plate travel at the stop / D of the default study's discs (brazilian_scaling.csv), at rmax/rmin."""
        b = self.default["brazilian"]
        diameter = 2.0 * self.default["packings"][b["packings"][0]]["dims"][0]  # config.yaml's discs, all alike
        c = math.sqrt(b["young"] * b["units"]["young_to_Pa"] / b["density"])
        points = []
        for r in self.finished.brazilian:
            ramp_time = b["ramp_transits"] * diameter / c
            travel = b["velocity_over_c"] * c * (r["steps"] * r["dt_s"] - ramp_time / 2.0)
            points.append((r["rmax_over_rmin"], travel / diameter))
        xs, ys = zip(*sorted(points))
        return float(np.interp(math.log(ratio), np.log(xs), ys))

    def stretching(self, o):
        """Clamps at +-v: steps = (ramp / 2 + strain at the stop ly / (2 v)) / dt, dt = min(stable, strain
        resolution); the strain at the stop per model and velocity from the default study's runs."""
        p = json.loads(o["params"])
        n, rmin, rmax, dims, _ = self.packing(o["packing"])
        ly = dims[1]
        speed = p["velocity"]
        dt_stable = p["dt_fraction"] * self.stretching_bound_over_pwave() * rmin * math.sqrt(p["density"] / p["normalK_Pa"])
        dt = min(dt_stable, p["max_strain_per_step"] * ly / (2.0 * speed))
        strain = self.stretching_stop_strain(p["normalK_Pa"], speed, p["calibration"])

        def steps(strain):
            return min(p["max_steps"], (p["ramp_time_s"] / 2.0 + strain * ly / (2.0 * speed)) / dt)

        record_every = max(1, int(round(p["record_strain"] * ly / (2.0 * speed) / dt)))
        expected = steps(strain)
        return self._cost("stretching", n, expected, steps(p["strain_cap"]), 1.0 / record_every, dt,
                          capped=expected >= p["max_steps"])

    def _stretching_runs(self):
        s = self.default["stretching"]
        ly, rmin = self.default["packings"][s["packing"]]["dims"][1], self.default["packings"][s["packing"]]["radius_range"][0]
        for r in self.finished.stretching:
            normal_k = r["normalK"] * s["units"]["modulus_to_Pa"]
            speed = r["velocity_mm_s"] * 1e-3
            yield r, normal_k, speed, ly, rmin

    def stretching_bound_over_pwave(self):
        """Stable step / (dt_fraction rmin sqrt(rho/normalK)) of the default runs not limited by resolution."""
        s = self.default["stretching"]
        ratios = []
        for r, normal_k, speed, ly, rmin in self._stretching_runs():
            if r["dt_s"] < 0.999 * s["max_strain_per_step"] * ly / (2.0 * speed):
                ratios.append(r["dt_s"] / s["dt_fraction"] / (rmin * math.sqrt(s["density_kg_m3"] / normal_k)))
        return float(np.median(ratios))

    def stretching_stop_strain(self, normal_k, speed, calibration):
        """Clamp strain at the stop of the default runs: same velocity (calibration pulls apart), interpolated
        in log normalK; the nearest velocity in log where none ran at this one."""
        s = self.default["stretching"]
        rows = []
        for r, k, v, ly, _ in self._stretching_runs():
            if str(r["stop_reason"]).startswith("calibration") != bool(calibration):
                continue
            strain = (r["steps"] * r["dt_s"] - s["ramp_time_s"] / 2.0) * 2.0 * v / ly
            rows.append((v, k, strain))
        velocities = sorted({v for v, _, _ in rows})
        nearest = min(velocities, key=lambda v: abs(math.log(v / speed)))
        ks, strains = zip(*sorted((k, e) for v, k, e in rows if v == nearest))
        return float(np.interp(math.log(normal_k), np.log(ks), strains))

    def calving(self, o):
        """Preload (the default runs' share of preload.max_time_s: they all ran to it, 1 s; at the study's radii the ice
        came to rest after 0.21 s), then the fall: release to impact (free fall of the ledge height plus the default
        runs' break-off delay, scaled as sqrt(overhang)), then after_impact_s."""
        p = json.loads(o["params"])
        n_ice, rmin_i, rmax_i, dims_i, _ = self.packing(o["ice"])
        water = o["water"]
        source = water if self.use_files and os.path.exists(water) else settled_water_source(water)
        n_water, rmin_w, rmax_w, _, _ = self.packing(source)
        geo = p["geometry"]
        kept = min(1.0, (geo["right_wall_x"] - geo["ledge_edge_x"] + p["overhang_m"]) / dims_i[0])
        n = int(round(n_ice * kept)) + n_water
        frac = p["dt_fraction"]
        dt = min(time_step(p["ice"]["density"], p["ice"]["young_Pa"], rmin_i, rmax_i, frac, self.net(rmax_i / rmin_i)),
                 time_step(p["water"]["density"], p["water"]["young_Pa"], rmin_w, rmax_w, frac))
        preload = p["preload"]["max_time_s"] * self.calving_preload_fraction()
        delay, overhang = self.calving_impact_delay()
        t_impact = math.sqrt(2.0 * p["height_m"] / p["gravity"]) + delay * math.sqrt(p["overhang_m"] / overhang)
        t_end = min(p["max_time_s"], t_impact + p["after_impact_s"])
        sample_steps = max(1, int(round(1.0 / (p["sample_rate_hz"] * dt))))
        expected = min(p["max_steps"], (preload + t_end) / dt)
        upper = min(p["max_steps"], (p["preload"]["max_time_s"] + p["max_time_s"]) / dt)
        return self._cost("calving", n, expected, upper, 1.0 / sample_steps, dt, capped=expected >= p["max_steps"])

    def calving_preload_fraction(self):
        """Preload time / preload.max_time_s of the default calving runs (leave_out_steps.csv)."""
        limit = self.default["calving"]["preload"]["max_time_s"]
        times = [(r["steps"] - r["post_release_steps"]) * r["dt_s"] for r in self.finished.steps
                 if r["scene"] == "calving" and r["post_release_steps"] == r["post_release_steps"]]
        return min(1.0, float(np.median(times)) / limit)

    def calving_impact_delay(self):
        """Median (impact - free fall of the ledge height) of the default calving runs, and their mean overhang."""
        rows = self.finished.calving
        overhangs = self.default["calving"]["overhangs_m"]
        return float(np.median([r["impact_minus_free_fall_s"] for r in rows])), float(np.mean(overhangs))

    def calving_settle(self, o):
        """Water under gravity until at rest: steps = settling time / dt, the settling time that of the settled
        waters made so far (`model.settle_time`: no law found; off by 4.5 x and 5.8 x on the two checked in
        results/tables/yade_model/estimate_check.md), within the config's [min_time_s, max_time_s]."""
        p = json.loads(o["params"])
        n, rmin, rmax, _, _ = self.packing(o["packing"])
        dt = time_step(p["density"], p["young_Pa"], rmin, rmax, p["dt_fraction"])
        settle = settle_time(self.exclude_packings)
        if settle != settle:  # none collected: the default tank's, as --measure found it
            settle = self.thr.scene_row("calving_settle")["settle_time_s"]
        settle = min(p["max_time_s"], max(p["min_time_s"], settle))
        check_every = max(1, int(round(p["check_interval_s"] / dt)))
        return self._cost("calving_settle", n, settle / dt, p["max_time_s"] / dt, 1.0 / check_every, dt)

    # --- packers and tables ------------------------------------------------------------------------------

    def packing_gengeo(self, o):
        dims = [float(d) for d in (o["dims"] if isinstance(o["dims"], list) else [o["dims"]])]
        rmin, rmax = (float(r) for r in o["radius-range"])
        n = self.gengeo.count(o["shape"], dims, rmin, rmax, int(o["insert-fails"]))
        cpu = self.gengeo.seconds(n, int(o["insert-fails"]), o["shape"])  # GenGeo runs one thread: wall = CPU
        row = self.thr.scene_row("packing_gengeo")
        mem = row["max_rss_mb"] + row["rss_mb_per_particle"] * (n - row["particles"])
        return {"particles": n, "cpu_s": cpu, "cpu_s_upper": cpu, "mem_mb": mem, "steps": float("nan")}

    def packing_grown(self, o):
        dims = [float(d) for d in (o["dims"] if isinstance(o["dims"], list) else [o["dims"]])]
        rmin, rmax = (float(r) for r in o["radius-range"])
        n = packing_count(o["shape"], dims, rmin, rmax)
        rows = self.thr.packing_rows
        ratio = np.mean([r["particle_steps_per_cpu_s"] / self.thr.compression_rate(r["particles"]) for r in rows])
        sizes, steps = [r["particles"] for r in rows], [r["steps"] for r in rows]
        exponent = np.clip(np.polyfit(np.log(sizes), np.log(steps), 1)[0], 0.0, 1.0) if len(set(sizes)) > 1 else 0.0
        steps_n = steps[int(np.argmax(sizes))] * (n / max(sizes)) ** exponent  # growth steps rise slowly with n
        cpu = steps_n * n / (ratio * self.thr.compression_rate(n))
        return {"particles": n, "cpu_s": cpu, "cpu_s_upper": cpu, "mem_mb": self.thr.memory_mb(n), "steps": steps_n}

    def light_rule(self, job):
        """A rule that simulates nothing (tables, figures, audits): its measured CPU seconds (light_rules.csv), or
        for a table rule not measured the largest of them. A rule that runs YADE or ESyS itself without a
        scene script of its own (leave_out_savings, the ESyS runs) has no model: None."""
        if re.search(r"analysis\.cost\.|esys_scripts/", job.get("shell") or ""):
            return None
        row = self.light.get(job["rule"])
        if row is None:
            row = max(self.light.values(), key=lambda r: r["cpu_s"])
        return {"particles": float("nan"), "cpu_s": row["cpu_s"], "cpu_s_upper": row["cpu_s"],
                "mem_mb": row["max_rss_mb"], "steps": float("nan"), "scene": None, "checkpointed": False}
