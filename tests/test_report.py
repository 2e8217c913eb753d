"""gearctrl reproduce: every table and figure is written, reproducibly."""

import hashlib
import subprocess
import sys

import pytest

from gearctrl.cli import main
from gearctrl.report import reproduce

# the shared quick reproduction is built once, on the worker that runs all its tests
pytestmark = pytest.mark.xdist_group("quick_report")


EXPECTED_TABLES = [
    "table3_natural_frequencies",
    "table4_peak_picking",
    "itd_frequencies",
    "mesh_stiffness",
    "table5_sensitivity",
    "table6_snr",
    "dwt_levels",
    "record_length",
    "table7_configurations",
    "fault_ranking_crack",
    "fault_ranking_crack_half_face",
    "fault_ranking_spall",
    "fault_ranking_breakage",
]
EXPECTED_FIGURES = [
    "fig_mesh_stiffness",
    "fig2_mode_shapes",
    "fig3_peak_picking",
    "fig4_receptance_phase",
    "fig6_mobility",
    "fig7_accelerance",
    "fig10_free_response",
    "fig_indicator_trends",
    "fig_sensitivity_vs_level",
    "fig_sensitivity_vs_snr",
    "fig_fault_auc",
]


def test_every_table_and_figure_is_written(quick_reproduction):
    out, paths = quick_reproduction
    names = {p.name for p in paths}
    for table in EXPECTED_TABLES:
        assert f"{table}.csv" in names
    for fig in EXPECTED_FIGURES:
        assert f"{fig}.png" in names
    assert sum(n.startswith("fig") and "nyquist" in n for n in names) == 2
    for path in paths:
        assert path.exists() and path.stat().st_size > 0
    html = (out / "report.html").read_text()
    assert html.count("data:image/png;base64,") == sum(n.endswith(".png") for n in names)
    md = (out / "report.md").read_text()
    claims = md.split("The paper's claims in our model")[1].split("\n\n")[1]
    bullets = [line for line in claims.splitlines() if line.startswith("- ")]
    assert len(bullets) >= 8
    verdicts = ("holds", "does not hold", "not resolved")
    assert all(any(v in line for v in verdicts) for line in bullets)
    assert "revolutions averaged" in md  # every study table states its set-up


@pytest.mark.slow  # a second full report (5-15 s); the path runs in the fixture above and
# seed reproducibility of every study is checked fast in tests/test_study.py
def test_same_seed_gives_byte_identical_csvs(quick_reproduction, tmp_path):
    out, paths = quick_reproduction
    again = reproduce(tmp_path, quick=True, progress=False)

    def digests(ps):
        return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in ps
                if p.suffix == ".csv"}

    assert digests(again) == digests(paths)


def test_cli_runs_reproduce_and_info(tmp_path, capsys):
    assert main(["info"]) == 0
    assert "contact ratio" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        main(["reproduce", "--jobs", "0", "--out", str(tmp_path)])


def test_python_dash_m_entry_point():
    proc = subprocess.run([sys.executable, "-m", "gearctrl", "--help"], capture_output=True,
                          text=True, check=True)
    assert "reproduce" in proc.stdout


def _figure():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(3, 2))
    ax.semilogx([1.0, 10.0, 100.0], [0.0, 1.0, 0.5], label="k")
    ax.set_xlabel("f [Hz]")
    ax.legend()
    return fig


def test_figures_drawn_by_workers_are_the_same_bytes(tmp_path):
    """A worker draws the pickled figure to the bytes this process would; the
    document writes a figure once its bytes are there, and write() waits for them."""
    import concurrent.futures as cf

    from gearctrl.report.document import Document, png, png_in

    here = png(_figure())
    with cf.ProcessPoolExecutor(max_workers=1) as pool:
        drawn = png_in(pool)(_figure())
        assert isinstance(drawn, cf.Future) and drawn.result() == here
    doc = Document("t")
    pending = cf.Future()  # a figure still being drawn
    doc.figure("late", pending, "a late figure")
    doc.figure("now", here, "a figure")
    first = doc.flush(tmp_path)
    assert [p.name for p in first] == ["now.png"] and not (tmp_path / "late.png").exists()
    pending.set_result(b"late bytes")
    paths = doc.write(tmp_path)
    assert (tmp_path / "late.png").read_bytes() == b"late bytes"
    assert {p.name for p in paths} >= {"now.png", "late.png", "report.md", "report.html"}
    assert (tmp_path / "report.html").read_text().count("data:image/png;base64,") == 2
