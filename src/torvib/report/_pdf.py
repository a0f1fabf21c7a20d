"""The report as PDF, printed by headless Chromium (where it is installed)."""

from __future__ import annotations

from pathlib import Path

from ..errors import ModelError

CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")

#: Flags for a headless Chromium that reaches nothing outside the file it is given.
HEADLESS_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                  "--no-first-run", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync")


def find_chromium() -> str | None:
    """The path of a Chromium (or Chrome) executable, None where there is none."""
    import shutil

    for name in CHROMIUM_NAMES:
        path = shutil.which(name)
        if path:
            return path
    return None


def print_pdf(html_path: str | Path, pdf_path: str | Path, *, chromium: str | None = None,
              timeout_s: float = 120.0) -> None:
    """Print an HTML file to PDF (A4, the report's print CSS) with headless Chromium.

    Raises
    ------
    ModelError
        No Chromium is installed, or it failed to write the PDF.
    """
    import subprocess
    import tempfile

    exe = chromium or find_chromium()
    if exe is None:
        raise ModelError("--pdf needs Chromium (Debian: apt-get install chromium); the HTML "
                         "report was written")
    url = Path(html_path).resolve().as_uri()
    target = Path(pdf_path).resolve()
    with tempfile.TemporaryDirectory(prefix="torvib-chromium-") as profile:
        command = [exe, *HEADLESS_FLAGS, f"--user-data-dir={profile}",
                   "--no-pdf-header-footer", f"--print-to-pdf={target}", url]
        try:
            done = subprocess.run(command, capture_output=True, text=True, timeout=timeout_s,
                                  check=False)
        except (OSError, subprocess.TimeoutExpired) as exc:
            raise ModelError(f"Chromium could not print '{html_path}': {exc}") from None
    if done.returncode != 0 or not target.exists() or target.stat().st_size == 0:
        tail = (done.stderr or "").strip().splitlines()[-1:] or ["no message"]
        raise ModelError(f"Chromium could not print '{html_path}' to PDF: {tail[0]}")
