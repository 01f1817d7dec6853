"""The report in a real browser: headless Chromium (Debian's package) driven by Playwright."""

import re
import shutil
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking"]


def _browser_or_skip():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("playwright is not installed (pip install -e '.[test]')")
    if not Path(CHROMIUM).exists():
        pytest.skip(f"no Chromium at {CHROMIUM} (apt-get install chromium)")
    return sync_playwright


@pytest.mark.slow
def test_report_in_chromium(fast_run):
    sync_playwright = _browser_or_skip()
    tmp, _, _, _, run = fast_run
    assert run.returncode == 0, run.stderr[-2000:]
    report = tmp / "report" / "index.html"
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        page = browser.new_page(viewport={"width": 1300, "height": 1000})
        errors = []
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(report.as_uri())
        rows = page.locator("#claims-table tr.claim-row")
        counts = {k: int(v) for k, v in re.findall(r'data-count="([a-z-]+)">(\d+)<', page.content())}
        assert sum(counts.values()) == rows.count()
        for status, n in counts.items():
            page.select_option("#status-filter", status)
            assert page.locator("#claims-table tr.claim-row:visible").count() == n, status
        page.select_option("#status-filter", "")
        page.fill("#location-filter", "Fig. 10")
        visible = page.locator("#claims-table tr.claim-row:visible")
        assert visible.count() > 0 and all("Fig. 10" in visible.nth(i).get_attribute("data-location")
                                           for i in range(visible.count()))
        page.fill("#location-filter", "")
        widths = page.eval_on_selector_all("img", "imgs => imgs.map(i => i.naturalWidth)")
        assert len(widths) >= 13 and all(w > 0 for w in widths)
        (REPO / "artifacts").mkdir(exist_ok=True)
        page.screenshot(path=str(REPO / "artifacts" / "report.png"), full_page=False)
        browser.close()
    assert errors == []
