"""The HTML report (`make report`) in a real browser: Snakemake's report of the smoke study, opened in Debian's
chromium (headless), shows the claims summary first and a section per scene that lists every table and figure of
the scene, every result has a caption, and the page logs no script error.

A reader's walk through the report (click each section in the menu, then each of its subsections) is done by a probe
script added to a copy of the report; it writes what the sidebar showed into the page, which chromium's --dump-dom
prints. Script errors are read from chromium's console log (--enable-logging=stderr) and from the probe, which
records every uncaught error and console.error from the report's first script on.
"""
import glob
import html
import json
import os
import re
import subprocess

import pytest

from conftest import ROOT, snakemake
from plan import audit, claims, packings, stability, uncertainty
from plan.config import load
from plan.scenes import SCENES

CHROMIUM = "/usr/bin/chromium"

pytestmark = []  # the tests on the smoke study's report carry theirs (Snakemake running YADE)

needs_chromium = pytest.mark.skipif(
    not os.path.exists(CHROMIUM),
    reason="Debian's chromium is not installed (/usr/bin/chromium), the browser this test opens the report in: "
           "`sudo apt-get install chromium`")

# the report's sections (Snakemake's categories) in reading order: the menu sorts them by name
SCENE_SECTIONS = {"uniaxial_compression": "2 Uniaxial compression", "brazilian": "3 Brazilian test",
                  "stretching": "4 Uniaxial stretching", "calving": "5 Glacier calving"}
SUMMARY = "1 Claims summary"


def sections(config):
    """{section: the tables (CSV) and figures it must list} for the study of `config`, from plan/ (what the default
    target builds): every scene's, the claims summary, the uncertainty behind the verdicts, the audits."""
    outputs = {SUMMARY: [p for p in claims.outputs(config) if p.endswith("claims_summary.csv")]}
    for scene, module in SCENES.items():
        if scene in config["scenes"]:
            outputs[SCENE_SECTIONS[scene]] = module.outputs(config)
    outputs["6 Seed scatter and power"] = uncertainty.outputs(config) + [p for p in claims.outputs(config)
                                                                          if p.endswith("claims_power.csv")]
    outputs["7 Audits"] = packings.table_outputs(config) + audit.outputs(config) + stability.outputs(config)
    shown = {section: sorted(os.path.basename(p) for p in paths
                             if p.endswith((".csv", ".png")) and not p.endswith("_designs.csv"))
             for section, paths in outputs.items()}
    return {section: names for section, names in shown.items() if names}


# Added before the report's first script: keeps every uncaught error and console.error.
CAPTURE = """<script>
window.reportErrors = [];
window.addEventListener("error", function (event) { reportErrors.push("uncaught: " + event.message); });
window.addEventListener("unhandledrejection", function (event) {
    reportErrors.push("unhandled rejection: " + event.reason);
});
(function (original) {
    console.error = function () {
        reportErrors.push("console.error: " + Array.from(arguments).join(" "));
        original.apply(console, arguments);
    };
})(console.error);
</script>"""

# Added after the report's last script: clicks through the menu as a reader would and writes what the sidebar showed
# (per section, per subsection) and the errors kept into <pre id="report-probe">.
PROBE = """<script>
setTimeout(function () {
    var wanted = %s, shown = {}, steps = [];
    function sidebar() { return document.querySelector("#app nav"); }
    function click(text) {
        var link = Array.from(sidebar().querySelectorAll("a")).find(function (a) {
            return a.innerText.trim() === text;
        });
        if (link) { link.click(); }
        return Boolean(link);
    }
    function home() { app.setView({navbarMode: "menu"}); }
    wanted.forEach(function (section) {
        var subsections = categories[section] ? Object.keys(categories[section]) : [null];
        subsections.forEach(function (subsection) {
            steps.push(home);
            steps.push(function () { shown[section] = shown[section] || {}; shown[section].clicked = click(section); });
            if (subsection !== null && subsections.length > 1) {
                steps.push(function () { click(subsection); });
            }
            steps.push(function () { (shown[section].text = shown[section].text || []).push(sidebar().innerText); });
        });
    });
    steps.push(home);
    steps.push(function () {
        var pre = document.createElement("pre");
        pre.id = "report-probe";
        pre.textContent = JSON.stringify({shown: shown, errors: reportErrors});
        document.body.appendChild(pre);
    });
    (function next(k) { if (k < steps.length) { steps[k](); setTimeout(function () { next(k + 1); }, 100); } })(0);
}, 2000);
</script>"""

# a script error in chromium's console log: an uncaught exception, or any message naming an error type
SCRIPT_ERROR = re.compile(r':CONSOLE[^\]]*\] "(Uncaught|[^"]*\b[A-Z][A-Za-z]*Error\b)')


@pytest.fixture(scope="module")
def smoke_report(smoke_results, tmp_path_factory):
    """`make report` for the smoke study: Snakemake's report of the finished smoke results (nothing is rerun)."""
    report = tmp_path_factory.mktemp("report") / "report.html"
    snakemake("--profile", "profiles/default", "--configfile", "config/smoke.yaml",
              "--config", f"results_dir={smoke_results}", "--report", str(report),
              "--report-stylesheet", "report/report.css")
    return report


def open_in_chromium(report, wanted, workdir):
    """Open a copy of `report` with the probe in headless chromium; return (probe's JSON, rendered page without its
    scripts, chromium's console-log lines)."""
    page = report.read_text()
    head, body = page.index("<head>") + len("<head>"), page.rindex("</body>")
    probed = workdir / "probed_report.html"
    probed.write_text(page[:head] + CAPTURE + page[head:body] + PROBE % json.dumps(wanted) + page[body:])
    # virtual time: the page's timers (the probe's steps) run as fast as the page can render
    proc = subprocess.run([CHROMIUM, "--headless", "--disable-gpu", "--no-sandbox",
                           f"--user-data-dir={workdir / 'profile'}", "--virtual-time-budget=60000",
                           "--enable-logging=stderr", "--v=0", "--dump-dom", probed.as_uri()],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=600)
    assert proc.returncode == 0, f"chromium failed ({proc.returncode}):\n{proc.stderr[-3000:]}"
    probe = re.search(r'<pre id="report-probe">(.*?)</pre>', proc.stdout, re.S)
    assert probe, f"the probe never finished: the report's scripts did not run through\n{proc.stderr[-3000:]}"
    rendered = re.sub(r"<(script|style)\b[^>]*>.*?</\1>", "", proc.stdout, flags=re.S)
    console = [line for line in proc.stderr.splitlines() if ":CONSOLE" in line]
    return json.loads(html.unescape(probe.group(1))), rendered, console


@pytest.mark.engine
@pytest.mark.workflow
@needs_chromium
def test_report_shows_every_section_in_a_browser(smoke_report, tmp_path):
    expected = sections(load("config/smoke.yaml"))
    probe, rendered, console = open_in_chromium(smoke_report, sorted(expected), tmp_path)

    errors = [line for line in console if SCRIPT_ERROR.search(line)] + probe["errors"]
    assert not errors, "the report's page logs script errors:\n" + "\n".join(errors)
    # the menu as rendered (React builds it: nothing of it is in the HTML file), the claims summary first
    menu = re.findall(r"<li><a [^>]*>(?:<svg.*?</svg>)?<span>([^<]*)</span></a></li>", rendered, re.S)
    menu_sections = [item for item in menu if item not in ("Workflow", "Statistics", "About")]
    assert menu_sections == sorted(expected), f"the report's sections: {menu_sections}, expected {sorted(expected)}"
    assert menu_sections[0] == SUMMARY
    for section, names in expected.items():
        shown = probe["shown"].get(section, {})
        assert shown.get("clicked"), f"section {section!r} is not in the menu"
        listed = sorted(os.path.basename(line.strip()) for text in shown.get("text", []) for line in text.splitlines()
                        if "/tables/" in line or "/figures/" in line)  # each result by its path
        assert listed == names, f"section {section!r} lists {listed}, expected {names}"
    # the front text (report/workflow.rst): what the study is, the verdict counts of the claims summary, how to read
    assert "Klejment" in rendered and "How to read this report" in rendered
    counts = re.search(r"Where the reproduction stands.*?<table.*?</table>", rendered, re.S)
    assert counts and "all scenes" in counts.group(0), "the front text lacks the claims summary's verdict counts"


@pytest.mark.engine
@pytest.mark.workflow
def test_every_result_has_a_caption_and_no_markup_error(smoke_report):
    page = smoke_report.read_text()
    results = json.loads(re.search(r"var results = (\{.*?\});\s*</script>", page, re.S).group(1))
    uncaptioned = sorted(r["name"] for r in results.values() if not r["caption"].strip())
    assert not uncaptioned, f"results without a caption: {uncaptioned}"
    # RST that docutils cannot parse (a caption's, report/workflow.rst's) shows in the page as a 'System Message'
    assert "system-message" not in page, ("a caption's or report/workflow.rst's RST has an error "
                                          "(search the page for 'System Message')")


def test_every_caption_renders_for_the_default_study():
    """Each caption and the front text under report/ renders (Jinja, then docutils) for the default config, also
    those of results the smoke study does not make (the ladder's, the calibration's); every caption a rule names
    exists."""
    from docutils.core import publish_parts
    from jinja2 import Environment

    class Snakemake:
        config = load()

    report = os.path.join(ROOT, "report")
    captions = [os.path.join(folder, name) for folder, _, names in os.walk(report) for name in names
                if name.endswith(".rst")]
    problems = []
    for path in captions:
        with open(path) as f:
            text = Environment(trim_blocks=True, lstrip_blocks=True).from_string(f.read()).render(
                snakemake=Snakemake, categories={}, files=[])
        page = publish_parts(text, writer="html")["body"]  # as Snakemake's report renders them
        if "system-message" in page or not page.strip():
            problems.append(os.path.relpath(path, ROOT))
    assert not problems, f"captions that do not render: {problems}"
    named = set()
    for rules in glob.glob(os.path.join(ROOT, "rules", "*.smk")):
        with open(rules) as f:
            named |= {os.path.normpath(os.path.join(ROOT, "rules", caption))
                      for caption in re.findall(r'caption="([^"{]+)"', f.read())}  # the f-strings: the smoke report
    assert named, "no rule names a caption"
    assert not named - set(captions), f"captions named by the rules but missing: {sorted(named - set(captions))}"
