"""The pages users read: each FMU's documentation/index.html and model.png, and the main
job's report.html. (scripts/check-docs.sh renders them in Chromium; these check what they
say.)"""

import base64
import html
import re
import struct
import zipfile

import numpy as np
import pytest

import reference
import report
from conftest import packaged
from crane_master import CASES, METHODS

# The page names the methods as crane's Method::name does.
PAGE_METHODS = {"proposed (eps=0.1)": "proposed_eps0.1", "proposed (eps=4)": "proposed_eps4",
                "Wu et al.": "wu", "Lei et al.": "lei"}


def page_rows(text):
    """(case, method, [ours t_s, M_p, θ_max, E_ss]) of the reproduction table."""
    start = text.index('id="reproduction"')
    section = text[start:text.index("</table>", start)]
    rows = []
    for row in re.findall(r"<tr><td>([a-z-]+)</td><td>([^<]+)</td>(.*?)</tr>", section):
        cells = re.findall(r"<td class=\"num[^\"]*\">([^<]*)</td>", row[2])
        rows.append((row[0], PAGE_METHODS[html.unescape(row[1])], cells[0::2]))
    return rows


@pytest.mark.parametrize("fmu", ["fmu_plant", "fmu_controller"])
def test_the_pages_reproduction_table_is_the_reference_runners(fmu):
    with zipfile.ZipFile(packaged(fmu)) as z:
        text = z.read("documentation/index.html").decode()
    rows = page_rows(text)
    assert [(c, m) for c, m, _ in rows] == [(c, m) for c in CASES for m in METHODS]
    for case, method, cells in rows:
        ours = reference.metrics(case, method, "gs")
        expected = [("N/A" if ours[k] is None else f"{ours[k]:.{d}f}")
                    for k, d in (("t_s", 2), ("M_p", 2), ("theta_max", 2), ("E_ss", 3))]
        assert cells == expected, (case, method)


@pytest.mark.parametrize("fmu", ["fmu_plant", "fmu_controller"])
def test_model_png_is_the_pages_icon_and_a_real_png(fmu):
    with zipfile.ZipFile(packaged(fmu)) as z:
        png = z.read("model.png")
        text = z.read("documentation/index.html").decode()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", png[16:24])
    assert (width, height) == (128, 128)
    assert f'src="data:image/png;base64,{base64.b64encode(png).decode()}"' in text


def test_the_report_is_one_self_contained_file(tmp_path):
    with zipfile.ZipFile(packaged("fmu_plant")) as z:
        png = z.read("model.png")
    (tmp_path / "nominal.png").write_bytes(png)
    rows = [("nominal", "Wu et al.", [("7.30", "7.23"), ("0.29", "0.23"), ("2.96", "2.93"), ("0.000", "–")])]
    page = report.write(tmp_path, rows, [("nominal: a figure", tmp_path / "nominal.png")], ["run_cases.py", "out"])
    text = page.read_text()
    assert "<td class=\"num\">7.30</td><td class=\"num\">7.23</td>" in text
    images = re.findall(r'<img src="([^"]+)"', text)
    assert len(images) == 1 and images[0].startswith("data:image/png;base64,")
    assert not re.search(r'(src|href)="(https?:|//)', text) and "<script" not in text
    for tool in ("fmpy", "numpy", "matplotlib", "rustc", "commit", "fmu_plant.fmu"):
        assert f"<th>{tool}</th>" in text, tool
    assert text.count("<math") >= 2


def test_the_main_jobs_force_panels_fit_the_transient_not_the_kick():
    """The force axes fit what follows the first 0.1 s: the printed preset's kick (kN)
    would squash the transient of the others to a line."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from run_cases import force_panels

    runs = {("nominal", m): reference.trace("nominal", m, "gs") for m in METHODS}
    fig, (mean_ax, range_ax) = plt.subplots(2, 1)
    force_panels(mean_ax, range_ax, runs, "nominal")
    kick = np.nanmax(np.abs(runs["nominal", "proposed_eps0.1"]["F"]))
    low, high = mean_ax.get_ylim()
    assert kick > 1000 and high < kick / 5 and low > -kick / 5
    # The rest chatter of the TDE-SMC is inside the range panel, Wu's nearly zero.
    rest = runs["nominal", "proposed_eps4"]["F"][-5000:-1]
    assert range_ax.get_ylim()[1] >= np.ptp(rest) > 10 * np.ptp(runs["nominal", "wu"]["F"][-5000:-1])
    assert any("off scale" in t.get_text() for t in mean_ax.texts)
    plt.close(fig)
