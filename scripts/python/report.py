"""`out/report.html` of the main job: one self-contained file (inline CSS, the figures as
`data:` URIs, MathML for the metrics' definitions, no script, no external reference) that
opens from the file system. It holds the table next to the paper's numbers, every figure,
and the commands and versions that produced them. Formatting only: the numbers come from
the runs of `run_cases.py`.
"""

import base64
import html
import platform
import subprocess
import sys
import zipfile
from importlib import metadata
from pathlib import Path

from crane_master import FMU_DIR, ROOT

STYLE = """body{font-family:system-ui,sans-serif;max-width:64rem;margin:0 auto;padding:1rem 1.5rem 3rem;
color:#1d2733;line-height:1.45}h1{border-bottom:2px solid #2b4a6f}h2{border-bottom:1px solid #c9d3de;
margin-top:2rem}table{border-collapse:collapse;font-size:.92rem}th,td{border:1px solid #c9d3de;
padding:.25rem .5rem;text-align:left}th{background:#eef2f6}td.num{text-align:right;
font-variant-numeric:tabular-nums}figure{margin:1.5rem 0}figure img{max-width:100%;height:auto;
border:1px solid #c9d3de}code,pre{background:#eef2f6;border-radius:3px}pre{padding:.6rem;overflow-x:auto}
.eq{text-align:center;margin:.4rem 0}"""

# The metrics' definitions (crane/src/metrics.rs), in MathML.
METRICS = """<div class="eq"><math display="block"><mrow><msub><mi>t</mi><mi>s</mi></msub><mo>=</mo>
<mi>min</mi><mo>{</mo><mi>t</mi><mo>:</mo><mo>|</mo><mi>x</mi><mo>(</mo><mi>τ</mi><mo>)</mo><mo>−</mo>
<msub><mi>P</mi><mi>d</mi></msub><mo>|</mo><mo>≤</mo><mi>b</mi><msub><mi>P</mi><mi>d</mi></msub>
<mtext>&#x2003;for all&#x2003;</mtext><mi>τ</mi><mo>≥</mo><mi>t</mi><mo>}</mo></mrow></math></div>
<div class="eq"><math display="block"><mrow><msub><mi>M</mi><mi>p</mi></msub><mo>=</mo><mi>max</mi>
<mo>(</mo><mn>0</mn><mo>,</mo><mfrac><mrow><mi>max</mi><mi>x</mi><mo>−</mo><msub><mi>P</mi><mi>d</mi>
</msub></mrow><msub><mi>P</mi><mi>d</mi></msub></mfrac><mo>)</mo><mo>·</mo><mn>100</mn><mo>,</mo>
<mspace width="1em"/><msub><mi>θ</mi><mi>max</mi></msub><mo>=</mo><mi>max</mi><mo>|</mo><mi>θ</mi>
<mo>|</mo><mo>,</mo><mspace width="1em"/><msub><mi>E</mi><mi>ss</mi></msub><mo>=</mo><mo>|</mo><mi>x</mi>
<mo>(</mo><mn>20</mn><mtext>&#x2009;s</mtext><mo>)</mo><mo>−</mo><msub><mi>P</mi><mi>d</mi></msub>
<mo>|</mo></mrow></math></div>"""


def _command(*args):
    try:
        return subprocess.run(args, cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError) as e:
        return f"unavailable ({e})"


def _guid(fmu):
    import xml.etree.ElementTree as ET

    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    return root.get("guid"), root.get("version")


def provenance(argv):
    """(what, value) rows: the command, the commit, the tools and the FMUs."""
    dirty = _command("git", "status", "--porcelain", "--untracked-files=no")
    commit = _command("git", "rev-parse", "HEAD")
    rows = [
        ("command", "scripts/run-cases.sh → " + " ".join([Path(sys.executable).name, *argv])),
        ("each run", "crane_master.run_gauss_seidel: fmpy's FMU2Slave on both .fmu files, "
                     "Gauss–Seidel (controller, then plant), h = 1 ms, 20 s"),
        ("commit", commit + (" (with uncommitted changes)" if dirty and not dirty.startswith("unavailable") else "")),
        ("python", sys.version.split()[0] + " on " + platform.platform()),
    ]
    for package in ("fmpy", "numpy", "matplotlib"):
        rows.append((package, metadata.version(package)))
    rows.append(("rustc", _command("rustc", "--version")))
    for fmu in sorted(FMU_DIR.glob("*.fmu")):
        guid, version = _guid(fmu)
        rows.append((fmu.name, f"version {version}, GUID {guid}, {fmu.stat().st_size:,} bytes"))
    return rows


def write(out, table_rows, figures, argv):
    """Writes `out/report.html`. `table_rows`: (case, method label, [(ours, paper)] for t_s,
    M_p, θ_max, E_ss, already formatted); `figures`: (title, PNG path) in order."""
    h = [f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>crane-fmu: the paper's "
         f"load cases through fmpy</title><style>{STYLE}</style></head><body>",
         "<h1>crane-fmu: the paper's load cases through fmpy</h1>",
         "<p>Every load case × method of Lin &amp; Wu (2026) run through the shipped FMUs "
         "(<code>fmu_controller.fmu</code>, <code>fmu_plant.fmu</code>) by fmpy, next to the paper's "
         "Tables 1 and 2. Settling band 2 % (5 % with friction and drag). The project's "
         "<code>docs/reproduction.md</code> explains every gap with a measurement.</p>",
         "<h2 id=\"table\">Results</h2><table><tr><th>case</th><th>method</th>"
         "<th>t<sub>s</sub> (s)</th><th>paper</th><th>M<sub>p</sub> (%)</th><th>paper</th>"
         "<th>θ<sub>max</sub> (°)</th><th>paper</th><th>E<sub>ss</sub> (m)</th><th>paper</th></tr>"]
    for case, label, cells in table_rows:
        tds = "".join(f"<td class=\"num\">{html.escape(o)}</td><td class=\"num\">{html.escape(p)}</td>"
                      for o, p in cells)
        h.append(f"<tr><td>{html.escape(case)}</td><td>{html.escape(label)}</td>{tds}</tr>")
    h.append("</table><h3>Metrics</h3><p>With target <i>P</i><sub>d</sub> = 3 m and band <i>b</i>:</p>"
             + METRICS)
    h.append("<h2 id=\"figures\">Figures</h2><p>Per case: cart position with its reference (dashed), "
             "swing angle, and the force on linear axes in two panels: its 50 ms mean (the transient; "
             "the axis is fitted to the means after the first 0.1 s, and a peak off the scale, the "
             "printed preset's kick at t = 0, is named in the panel) and the range of its samples in "
             "each 50 ms (max − min: the TDE-SMC's force alternates in sign from step to step at "
             "rest, which a plot of the raw samples shows as a solid band).</p>")
    for title, png in figures:
        data = base64.b64encode(Path(png).read_bytes()).decode()
        h.append(f"<figure><img src=\"data:image/png;base64,{data}\" alt=\"{html.escape(title)}\">"
                 f"<figcaption>{html.escape(title)} (<code>{html.escape(Path(png).name)}</code>)</figcaption></figure>")
    h.append("<h2 id=\"provenance\">How this was produced</h2><table>")
    for what, value in provenance(argv):
        h.append(f"<tr><th>{html.escape(what)}</th><td><code>{html.escape(value)}</code></td></tr>")
    h.append("</table><p>The CSV of every run (<code>&lt;case&gt;_&lt;method&gt;.csv</code>) and "
             "<code>table.md</code> are beside this file.</p></body></html>\n")
    path = Path(out) / "report.html"
    path.write_text("\n".join(h))
    return path
