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
        page = browser.new_page(viewport={"width": 1400, "height": 1000})
        errors = []
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(report.as_uri())
        # the findings summary is the first screen: visible without scrolling, and every claim link resolves
        box = page.locator("#summary").bounding_box()
        assert box is not None and box["y"] + box["height"] <= 1000, box
        assert page.locator("#summary .causes li").count() >= 1
        links = page.eval_on_selector_all("#summary a[href^='#claim-']", "as => as.map(a => a.getAttribute('href'))")
        assert links
        for href in set(links):
            assert page.locator(f"[id='{href[1:]}']").count() == 1, href
        # no raw nan, inf, overflowed number or internal identifier in any table cell
        cells = page.eval_on_selector_all("td, th", "cs => cs.map(c => c.innerText)")
        raw = [c for c in cells if re.search(r"\b(nan|NaN|inf)\b|\de\+(1[3-9]|[2-9]\d|\d{3})|^\s*∞\s*$", c)]
        assert raw == [], raw[:5]
        ids = ("dk_box", "rs_mu_complex", "mc_spec_fraction", "realbox.split_max_mu", "np_achievable")
        named = [c for c in cells if any(i in c for i in ids) or c.strip() == "W_a"]
        assert named == [], named[:5]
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
