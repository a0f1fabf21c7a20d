"""The report of each example in a real browser: headless Chromium through Selenium.

Checks: no console error; no request leaves the file (Chrome's performance log, CDP
Network events); every figure rendered with a non-zero size; the screenshot is not blank;
the numbers in the report's tables equal those of ``torvib modal --json`` and
``torvib resonance --json``. Skipped with a reason where Chromium, its driver or Selenium
is missing, except in CI (``CI=true``), where that fails.
"""

from __future__ import annotations

import io
import json
import os
import shutil

import pytest

from tests.conftest import EXAMPLES
from torvib.cli.main import main
from torvib.report._pdf import HEADLESS_FLAGS

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"
IN_CI = os.environ.get("CI", "").lower() == "true"


def _missing() -> str | None:
    if not os.path.exists(CHROMIUM):
        return "Chromium is not installed (Debian: apt-get install chromium chromium-driver)"
    if not os.path.exists(CHROMEDRIVER):
        return "chromedriver is not installed (Debian: apt-get install chromium-driver)"
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "selenium is not installed (pip install -e '.[test]')"
    return None


def _require_browser() -> None:
    """Skip with the reason where the browser cannot run; fail instead under CI=true."""
    reason = _missing()
    if reason:
        if IN_CI:
            pytest.fail(f"CI=true and the browser test cannot run: {reason}")
        pytest.skip(reason)


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    _require_browser()
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    options = Options()
    options.binary_location = CHROMIUM
    for flag in HEADLESS_FLAGS:
        options.add_argument(flag)
    options.add_argument(f"--user-data-dir={tmp_path_factory.mktemp('chromium-profile')}")
    options.add_argument("--window-size=1280,1600")
    options.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(120)
    yield driver
    driver.quit()


_TABLE_JS = """
const rows = (id) => Array.from(document.querySelectorAll(`#${id} tr[data-mode]`)).map(tr => {
  const cells = {};
  tr.querySelectorAll('[data-key]').forEach(td => {
    cells[td.dataset.key] = [td.dataset.value === undefined ? null : td.dataset.value,
                             td.textContent.trim()];
  });
  return [Number(tr.dataset.mode), cells];
});
return {frequencies: rows('frequencies-table'), margins: rows('margins-table')};
"""

_FIGURES_JS = """
return Array.from(document.querySelectorAll('figure svg')).map(svg => {
  const r = svg.getBoundingClientRect();
  return [r.width, r.height];
});
"""


def _outgoing(performance_log, page_url: str) -> list[str]:
    """URLs the page requested beyond itself (CDP Network.requestWillBeSent events; a
    request that the page's Content-Security-Policy blocks is still announced there)."""
    urls = []
    for entry in performance_log:
        message = json.loads(entry["message"])["message"]
        if message.get("method") != "Network.requestWillBeSent":
            continue
        params = message["params"]
        # the page's own requests (the browser's start page may still log its own)
        if params.get("documentURL") != page_url:
            continue
        url = params["request"]["url"]
        if url != page_url and not url.startswith(("data:", "about:")):
            urls.append(url)
    return urls


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.*")), ids=lambda p: p.name)
def test_report_in_chromium(path, browser, example_report, tmp_path, capsys):
    import matplotlib.image

    report = example_report(path)
    page = tmp_path / "report.html"
    page.write_text(report.html, encoding="utf-8")
    url = page.resolve().as_uri()
    browser.get_log("browser")  # drop what earlier pages logged
    browser.get_log("performance")
    browser.get(url)
    assert browser.execute_script("return document.readyState") == "complete"
    errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert errors == []
    assert _outgoing(browser.get_log("performance"), url) == []
    sizes = browser.execute_script(_FIGURES_JS)
    assert len(sizes) == len(report.figures)
    assert all(w > 100 and h > 100 for w, h in sizes), sizes
    image = matplotlib.image.imread(io.BytesIO(browser.get_screenshot_as_png()), format="png")
    gray = image[..., :3].mean(axis=2)
    assert gray.std() > 0.05 and (gray < 0.9).mean() > 0.01  # text and figures drawn
    # the tables' numbers against the JSON outputs of the CLI
    tables = browser.execute_script(_TABLE_JS)
    modal_json, resonance_json = tmp_path / "modal.json", tmp_path / "resonance.json"
    assert main(["modal", str(path), "--json", str(modal_json)]) == 0
    assert main(["resonance", str(path), "--json", str(resonance_json)]) == 0
    capsys.readouterr()
    modal = json.loads(modal_json.read_text())
    resonance = json.loads(resonance_json.read_text())
    assert tables["frequencies"]
    for mode, cells in tables["frequencies"]:
        value, text = cells["frequency_hz"]
        assert float(value) == modal["frequencies_hz"][mode - 1]
        assert text == f"{modal['frequencies_hz'][mode - 1]:.3f}"
    assert [m for m, _ in tables["margins"]] == [c["mode"] for c in resonance["checks"]]
    for (_, cells), check in zip(tables["margins"], resonance["checks"], strict=True):
        for key in ("frequency_hz", "excitation_hz", "margin"):
            assert float(cells[key][0]) == check[key]
        assert cells["nearest_excitation"][1] == check["nearest_excitation"]
        assert cells["ok"][1] == ("ok" if check["ok"] else "FAIL")


def test_pdf_through_chromium(browser, tmp_path, capsys):
    # the browser fixture stands for "Chromium is here" (and fails in CI when it is not)
    target = tmp_path / "report.html"
    assert main(["report", str(EXAMPLES / "compressor-train.toml"), "-o", str(target),
                 "--pdf", "--max-mode-shapes", "2"]) == 0
    pdf = tmp_path / "report.pdf"
    assert pdf.read_bytes().startswith(b"%PDF") and pdf.stat().st_size > 20_000
    assert "PDF written to" in capsys.readouterr().out


def test_a_missing_browser_is_a_skip_locally_and_a_failure_in_ci(monkeypatch):
    import tests.test_report_browser as here

    monkeypatch.setattr(here, "CHROMIUM", "/nonexistent/chromium")
    reason = here._missing()
    assert reason is not None and "Chromium is not installed" in reason
    # the fixture's decision: skip with that reason, unless CI=true
    monkeypatch.setattr(here, "IN_CI", True)
    with pytest.raises(pytest.fail.Exception, match="CI=true"):
        here._require_browser()
    monkeypatch.setattr(here, "IN_CI", False)
    with pytest.raises(pytest.skip.Exception, match="Chromium is not installed"):
        here._require_browser()
