"""Screenshot the top of a runlab report: ``python tools/screenshot_report.py INDEX OUT.png``.

Uses Debian's ``chromium`` through Playwright (``executable_path``), as the browser test does.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path


def main(index: str, out: str, height: int = 1420) -> None:
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=shutil.which("chromium"),
                                     args=["--no-sandbox", "--disable-gpu"])  # fmt: skip
        page = browser.new_page(viewport={"width": 1100, "height": height})
        page.goto(Path(index).resolve().as_uri(), wait_until="load")
        page.screenshot(path=out)
        browser.close()


if __name__ == "__main__":
    main(*sys.argv[1:3])
