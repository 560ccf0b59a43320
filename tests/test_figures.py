"""The figures read as their verdicts do: one stress-strain figure per density the parameter sets have, each set
told from the others and the study's numbers drawn beside ours; the Brazilian scaling with the curvature test's fit,
its alternatives and the seed scatter as error bars; calving scenarios that never look alike, seismograms in m/s^2
on one scale; snapshots with labelled axes. Synthetic records and tables, no YADE; each figure is caught before it
is saved (save_figure patched) and its artists are checked."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from analysis import brazilian_tables, calving_tables, uniaxial_tables  # noqa: E402
from analysis.claim_stats import _linear_lstsq, curvature  # noqa: E402
from analysis.records import Record  # noqa: E402
from analysis.uncertainty import SeedScatter  # noqa: E402
from plan import uniaxial_compression  # noqa: E402
from plan.config import load  # noqa: E402

pytestmark = []  # needs neither an engine nor Snakemake

HEADER = "set_id,density_kg_m3,micro_young,micro_poisson,micro_cohesion,tan_angle\n"


@pytest.fixture
def caught(monkeypatch):
    """The figures the modules would save, {file name: Figure}, kept open."""
    figures = {}
    for module in (uniaxial_tables, brazilian_tables, calving_tables):
        monkeypatch.setattr(module, "save_figure", lambda fig, path: figures.__setitem__(path.split("/")[-1], fig))
    yield figures
    for fig in figures.values():
        plt.close(fig)


def own_sets(tmp_path, rows):
    csv = tmp_path / "sets.csv"
    csv.write_text(HEADER + "".join(f"{r}\n" for r in rows))
    return load(overrides={"uniaxial_compression": {"parameter_sets": str(csv), "sets": "all"},
                           "scenes": ["uniaxial_compression"]})


def test_one_stress_strain_figure_per_density_of_the_sets(tmp_path):
    config = own_sets(tmp_path, ["a,2500,1000.0,0.25,100.0,1.0", "b,1500.5,1000.0,0.25,100.0,1.0",
                                 "c,2500,10000.0,0.25,100.0,1.0"])
    names = [p.split("/")[-1] for p in uniaxial_compression.stress_strain_figures(config)]
    assert names == ["uniaxial_stress_strain_1500.5.png", "uniaxial_stress_strain_2500.png"]
    assert names == [uniaxial_tables.stress_strain_name(d) for d in (1500.5, 2500.0)]  # the names the script writes
    assert set(uniaxial_compression.stress_strain_figures(config)) <= set(uniaxial_compression.outputs(config))
    default = load()
    assert [p.split("/")[-1] for p in uniaxial_compression.stress_strain_figures(default)] == [
        "uniaxial_stress_strain_940.png", "uniaxial_stress_strain_2260.png"]
    assert uniaxial_compression.stress_strain_figures(load(overrides={"scenes": ["brazilian"]})) == []


def compression_record(set_id, density, young_pa, broke, peak_pa):
    strain = np.linspace(0.0, 0.01, 50)
    stress = np.minimum(young_pa * strain, peak_pa)
    if broke:
        stress[-5:] = 0.1 * peak_pa
    params = {"set_id": set_id, "density": density, "young_Pa": young_pa, "poisson": 0.25, "cohesion_Pa": 1e8,
              "tan_angle": 1.0}
    return Record(path="", series=pd.DataFrame({"strain_axial": strain, "stress_axial": stress}),
                  attrs={"params": params, "status": "ok",
                         "stop_reason": "failure: stress fell" if broke else "strain cap"})


def micro_macro_rows(records, study):
    return pd.DataFrame([{"set_id": r.params["set_id"], "density_kg_m3": r.params["density"], "status": "ok",
                          "macro_young_GPa": r.params["young_Pa"] / 2e9, "study_macro_young_GPa": s}
                         for r, s in zip(records, study)])


def test_stress_strain_sets_are_told_apart_and_the_study_is_drawn(caught):
    records = [compression_record(f"d2260_t{k:02d}", 2260.0, 1e9 * 10 ** (k % 4), True, 1e7 * 10 ** (k % 4))
               for k in range(1, 20)] + [compression_record("d2260_t20", 2260.0, 1e9, False, 1e9)]
    micro_macro = micro_macro_rows(records, [100.0] * 20)
    uniaxial_tables.plot_stress_strain(records, micro_macro, 2260.0, "x/uniaxial_stress_strain_2260.png")
    fig = caught["uniaxial_stress_strain_2260.png"]
    curves, young, bar = fig.axes[:3]
    looks = {(tuple(line.get_color()), line.get_linestyle()) for line in curves.lines}
    assert len(curves.lines) == len(looks) == 19  # the broken sets only, no two alike
    assert [t.get_text().split(":")[0] for t in bar.get_yticklabels()] == [r.params["set_id"] for r in records[:19]]
    assert curves.get_yscale() == "log"  # the peaks span three decades
    study = [c for c in young.collections if "study" in str(c.get_label())]
    assert study and "Table 4" in study[0].get_label()
    assert np.allclose(study[0].get_offsets()[:, 1], 100.0)
    assert all("Table 5" not in ax.get_title() for ax in fig.axes)


def test_a_density_without_study_sets_or_breaks_still_draws_its_runs(caught):
    records = [compression_record("own_a", 2500.0, 1e10, False, 1e9), compression_record("own_b", 2500.0, 2e10,
                                                                                          False, 1e9)]
    uniaxial_tables.plot_stress_strain(records, micro_macro_rows(records, [np.nan, np.nan]), 2500.0,
                                       "x/uniaxial_stress_strain_2500.png")
    curves, young = caught["uniaxial_stress_strain_2500.png"].axes[:2]
    assert len(curves.lines) == 2 and "no sample broke" in curves.get_title()
    assert "no set of the study's" in young.get_title()
    assert not [c for c in young.collections if "study" in str(c.get_label())]


def test_energy_legend_stands_beside_the_bars(caught):
    energy = pd.DataFrame({"set_id": ["a", "b"], **{f"{p}{k}_pct": [50.0, 60.0] for k in uniaxial_tables.ENERGY_KINDS
                                                       for p in ("", "study_")}})
    uniaxial_tables.plot_energy(energy, "x/uniaxial_energy_shares.png")
    fig = caught["uniaxial_energy_shares.png"]
    fig.canvas.draw()
    for ax in fig.axes:
        assert ax.get_legend().get_window_extent().x0 >= ax.get_window_extent().x1


def scaling_table(x_over, pmax, epot, d_c):
    rmax = 5e-4
    return pd.DataFrame({"run_id": [f"brazilian_g{int(100 * g)}" for g in x_over], "status": "ok",
                         "rmax_over_rmin": x_over, "rmin_m": [rmax / g for g in x_over], "rmax_m": rmax,
                         "Pmax_N": pmax, "Epot_dc_J": epot, "d_c_m": d_c})


def seed_scatter(table, rel):
    rows = [["brazilian", run, q, "1 2 3", "", 3, v, rel * v, rel] for run in table.run_id
            for q, v in (("Pmax_N", table.set_index("run_id").Pmax_N[run]),
                         ("Epot_dc_J", table.set_index("run_id").Epot_dc_J[run]),
                         ("d_c_m", table.set_index("run_id").d_c_m[run]))]
    return SeedScatter.from_rows(rows)


def test_curvature_curves_are_the_tests_fits():
    x = np.array([2.0, 2.5, 3.3, 5.0, 7.4])
    y = 3.0 + 2.0 * x ** 2
    xs = np.linspace(2, 7.4, 7)
    sigma = np.array([0.5, 1.0, 0.2, 2.0, 1.0])
    curves = brazilian_tables.curvature_curves(x, y, sigma, xs)
    assert set(curves) == {"quadratic", 0.5, 2.0}
    assert np.allclose(curves[2.0], 3.0 + 2.0 * xs ** 2)  # y = a + b x^2 recovered exactly
    assert not np.allclose(curves[0.5], 3.0 + 2.0 * xs ** 2)
    noisy = y + np.array([3.0, -2.0, 4.0, -1.0, 2.0])
    u = 2.0 * (x - x.min()) / np.ptp(x) - 1.0
    quad = np.column_stack([np.ones_like(u), u, u * u])
    coef, _ = _linear_lstsq(quad, noisy, 1.0 / sigma)  # the curvature test's own weighted fit
    assert np.allclose(brazilian_tables.curvature_curves(x, noisy, sigma, x)["quadratic"], quad @ coef)
    assert brazilian_tables.curvature_curves(x[:3], y[:3], None, xs) == {}  # the test needs 4 points


def test_scaling_panels_show_the_curvature_test_and_the_seed_scatter(caught):
    g = np.array([2.0, 2.5, 10 / 3, 5.0])
    table = scaling_table(g, 1e3 * (1.0 + 2.0 * g), 0.1 * g, 1.2e-4 + 1e-6 * g)
    brazilian_tables.plot_scaling(table, seed_scatter(table, 0.1), "x/brazilian_scaling.png")
    fig = caught["brazilian_scaling.png"]
    panels = [ax for ax in fig.axes if ax.get_ylabel()]
    assert len(panels) == 3 and all(ax.get_title() for ax in panels)
    pmax = panels[0]
    assert f"{curvature(1.0 / table.rmin_m, table.Pmax_N, 0.1 * table.Pmax_N).c:+.3f}" in pmax.get_title()
    bars = [c for c in pmax.containers if hasattr(c, "has_yerr")]
    assert bars and bars[0].has_yerr
    segments = bars[0].lines[2][0].get_segments()
    assert np.allclose([s[1, 1] - s[0, 1] for s in segments], 2 * 0.1 * table.Pmax_N * 1e-3)  # +-1 sd, kN
    labels = [line.get_label() for line in pmax.lines]
    assert any("the test's fit" in s for s in labels) and any("^0.5" in s for s in labels) \
        and any("^2" in s for s in labels)
    assert not any("R^2" in s for ax in panels for s in [ax.get_title()] + [t.get_text() for t in
                                                                             ax.get_legend().get_texts()])
    assert "0.25" in panels[1].get_title()  # d_c: its spread against the 'weak' bound


def test_scaling_without_seed_scatter_says_so(caught):
    g = np.array([2.0, 2.5, 10 / 3, 5.0])
    brazilian_tables.plot_scaling(scaling_table(g, 1e3 * g, 0.1 * g, 1e-4 * np.ones(4)), SeedScatter(),
                                  "x/brazilian_scaling.png")
    pmax = caught["brazilian_scaling.png"].axes[0]
    assert any("no seed scatter" in t.get_text() for t in pmax.get_legend().get_texts())


def test_calving_scenarios_never_look_alike_and_deep_receivers_are_shown(caught):
    rows = []
    for h in (3, 5, 10):
        for v in (180, 200, 220):
            for k, rc in enumerate(calving_tables.SURFACE + calving_tables.DEEP):
                rows.append({"scenario": f"h{h}_V{v}", "height_m": h, "volume_m3": v, "receiver": rc,
                             "medium": "water", "status": "ok", "distance_m": 5.0 * (k % 3 + 1),
                             "peak_abs": 100.0 * h / (k + 1)})
    water = pd.DataFrame(rows)
    style = calving_tables.scenario_styles(water)
    assert len(style) == 9 and len(set(style.values())) == 9
    calving_tables.attenuation_figure(water, style, "x/calving_surface_attenuation.png")
    surface, deep = caught["calving_surface_attenuation.png"].axes
    assert "deep" in deep.get_title() and "surface" in surface.get_title()
    assert len(deep.lines) == len(surface.lines) == 9
    assert surface.get_ylim() == deep.get_ylim() and "m/s$^2$" in surface.get_ylabel()
    assert np.isclose(max(line.get_ydata().max() for line in surface.lines), 1000.0)  # m/s^2, not mm/s^2
    legend = [t.get_text() for t in deep.get_legend().get_texts()]
    assert legend == ["h = 3 m", "h = 5 m", "h = 10 m", "V = 180 m3", "V = 200 m3", "V = 220 m3"]


def calving_record():
    receivers = [{"medium": m, "name": n, "x0": -1.0 * k, "y0": 1.0} for m, names in
                 (("water", calving_tables.SURFACE + calving_tables.DEEP), ("ice", ("R1", "R2", "R3", "R4")))
                 for k, n in enumerate(names)]
    t = np.linspace(0, 1, 200)
    series = {"time": t}
    for k, r in enumerate(receivers):
        for c in "xyz":
            series[f"{r['medium']}_{r['name']}_a{c}"] = (k + 1) * np.sin(40 * t)
    geometry = {"left_wall_x": -8.0, "right_wall_x": 6.0, "ledge_edge_x": -1.0, "tank_bottom_y": -4.0}
    snap = np.array([[0.0, 0.0, 0.2, 0.0], [1.0, 1.0, 0.2, 1.0]])
    return Record(path="", series=pd.DataFrame(series), datasets={"snapshot_release": snap, "snapshot_end": snap},
                  attrs={"receivers": receivers, "params": {"geometry": geometry}, "ledge_y": 0.8, "tip_x": -3.0})


def test_seismograms_in_si_on_one_scale_and_snapshots_labelled(caught):
    rec = calving_record()
    summary = {"t_crack": 0.1, "t_impact": 0.5, "height_m": 1.0, "volume_m3": 1.6}
    calving_tables.seismogram_figure(rec, summary, "x/calving_seismograms_h1_L2.png")
    panels = [ax for ax in caught["calving_seismograms_h1_L2.png"].axes if ax.get_visible() and ax.lines]
    assert len(panels) == 10
    assert len({ax.get_ylim() for ax in panels}) == 1  # one scale
    assert all(ax.get_ylabel() == "a (m/s$^2$)" for ax in panels)
    assert np.isclose(max(np.abs(line.get_ydata()).max() for ax in panels for line in ax.lines), 10.0, rtol=1e-3)
    calving_tables.snapshot_figure(rec, summary, "x/calving_snapshots_h1_L2.png")
    for ax in caught["calving_snapshots_h1_L2.png"].axes:
        assert "(m)" in ax.get_xlabel() and "(m)" in ax.get_ylabel()
