"""The whole book as one PDF, printed by Debian's Chromium from the built HTML.

Jupyter Book's ``pdfhtml`` builder prints a single-page HTML build with pyppeteer and
its own downloaded Chromium; this does the same with what the project already has
(Playwright driving ``$CHROMIUM``, /usr/bin/chromium by default, never a download) and
without a second Sphinx run: the article of every page of ``_build/html``, in the order
of _toc.yml, goes into one print page (``book/_print.html``, one level deep like every
page, so that their relative links to ``_static`` and ``_images`` hold), with the style
sheets and scripts of all pages (MathJax, the live figures' BokehJS); Chromium waits for
MathJax and Bokeh to render, prints A4 to ``<html>/piezoavc-book.pdf``, and the print
page is removed. Live figures are printed at their initial slider setting.

Usage: python scripts/build_pdf.py [_build/html]   (after ``jupyter-book build .``)
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import yaml
from bs4 import BeautifulSoup

from piezoavc.live.embed import MARKER, PAINTED

ROOT = Path(__file__).resolve().parent.parent
PRINT_CSS = """
@page { size: A4; margin: 12mm 12mm 14mm 12mm; }
html, body { background: white !important; }
body { font-size: 10pt; line-height: 1.38; }
.pdf-chapter { break-before: page; }
.pdf-chapter:first-of-type { break-before: auto; }
/* The back matter's short pages follow one another (each chapter opens a page). */
#pdf-book-notation, #pdf-book-glossary, #pdf-book-references { break-before: auto; margin-top: 2em; }
/* Figures at a size for reading on paper, not the full column: a tall figure (three
   panels) no longer fills a page, and the text flows beside the page breaks. */
.pdf-chapter img { max-width: 100% !important; width: auto !important; height: auto !important;
  max-height: 115mm !important; object-fit: contain; }
.pdf-chapter figure, .pdf-chapter table, .pdf-chapter .cell_output img { break-inside: avoid; }
.pdf-chapter figure, .pdf-chapter div.figure { margin: 0.4em auto !important; }
/* Code the reader asked to hide, or may show with a click, is not printed (its output is). */
.pdf-chapter details.hide, .pdf-chapter .toggle-details, .pdf-chapter button,
.pdf-chapter .tag_hide-input > .cell_input, .pdf-chapter .tag_remove-input > .cell_input,
.pdf-chapter .tag_hide-cell, .pdf-chapter .tag_remove-cell,
.headerlink, #pst-back-to-top { display: none !important; }
/* ipywidgets need a kernel: on paper they are dead controls. */
.pdf-chapter .jupyter-widgets, .pdf-chapter .widget-subarea,
.pdf-chapter .cell_output .output_widget_view { display: none !important; }
.pdf-chapter .bd-article { padding: 0 !important; }
/* The theme hides the article's h1 in print (it prints the title in its header): the
   chapter titles are wanted here. */
.pdf-chapter h1 { display: block !important; }
.pdf-chapter h1 { font-size: 1.75em !important; }
.pdf-chapter h2 { font-size: 1.35em !important; }
.pdf-chapter h3, .pdf-chapter h4 { font-size: 1.12em !important; }
.pdf-chapter h1, .pdf-chapter h2, .pdf-chapter h3 { break-after: avoid; margin-top: 0.9em; margin-bottom: 0.35em; }
.pdf-chapter p { orphans: 2; widows: 2; margin-bottom: 0.55em; }
.pdf-chapter div.highlight pre, .pdf-chapter .math { overflow: visible !important; white-space: pre-wrap; }
/* Code and printed output in a smaller type than the prose, with less padding. */
.pdf-chapter div.highlight pre, .pdf-chapter div.cell_output pre, .pdf-chapter .output pre {
  font-size: 7.5pt !important; line-height: 1.3; padding: 0.35em 0.6em !important; margin: 0.3em 0 !important; }
.pdf-chapter div.cell, .pdf-chapter div.cell_output, .pdf-chapter div.cell_input { margin: 0.3em 0 !important; }
"""


def toc_pages(toc_file: Path) -> list[str]:
    """Document names in reading order (root first)."""
    toc = yaml.safe_load(toc_file.read_text())
    pages = [toc["root"]]
    for part in toc.get("parts", []):
        for chapter in part.get("chapters", []):
            pages.append(chapter["file"])
    return [p.removesuffix(".md").removesuffix(".ipynb") for p in pages]


def combined_page(html: Path, pages: list[str]) -> Path:
    """Write ``book/_print.html`` holding every page's article; return its path."""
    first = None
    head_items, seen = [], set()
    articles = []
    for name in pages:
        path = html / f"{name}.html"
        if not path.exists():
            raise SystemExit(f"build_pdf: {path} missing (build the HTML book first)")
        if path.parent != html / "book" and path.parent.parent != html:
            # The API reference (book/api/...) is for browsing, one page per topic; the PDF is
            # the book's chapters and back matter, whose pages are one folder deep (their
            # relative links stay right on the combined page in book/).
            print(f"build_pdf: {name} left out of the PDF (the API reference is read in the HTML)")
            continue
        soup = BeautifulSoup(path.read_text(encoding="utf-8"), "html.parser")
        first = first or soup
        for tag in soup.head.find_all(["link", "script", "style"]):
            key = str(tag)
            if key not in seen:
                seen.add(key)
                head_items.append(key)
        article = soup.find("article", class_="bd-article") or soup.find("main")
        # The body's own scripts (Bokeh documents, glue widgets) come with the article.
        articles.append(f'<section class="pdf-chapter" id="pdf-{name.replace("/", "-")}">{article}</section>')
        for script in soup.body.find_all("script", recursive=False):
            articles.append(str(script))
    title = first.title.string if first.title else "piezoavc"
    page = (
        "<!DOCTYPE html><html lang='en' data-theme='light'><head><meta charset='utf-8'>"
        f"<title>{title}</title>" + "".join(head_items) + f"<style>{PRINT_CSS}</style></head>"
        "<body><div class='bd-main'><div class='bd-content'><div class='bd-article-container'>"
        + "".join(articles)
        + "</div></div></div></body></html>"
    )
    out = html / "book" / "_print.html"
    out.write_text(page, encoding="utf-8")
    return out


def print_pdf(page: Path, pdf: Path) -> None:
    from playwright.sync_api import sync_playwright

    chromium = os.environ.get("CHROMIUM", "/usr/bin/chromium")
    if not Path(chromium).exists():
        raise SystemExit(f"build_pdf: {chromium} missing (make chromium, or set CHROMIUM)")
    with sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=chromium, headless=True, args=["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"]
        )
        tab = browser.new_page(viewport={"width": 794, "height": 1123})
        tab.goto(page.as_uri(), wait_until="load", timeout=300_000)
        # MathJax 3 typesets after load; wait for it, then until BokehJS has built and painted
        # every live figure of the page (one document root per figure marker).
        tab.evaluate("async () => { if (window.MathJax && MathJax.startup) await MathJax.startup.promise; }")
        figures = page.read_text(encoding="utf-8").count(f"{MARKER}=")
        tab.wait_for_function(PAINTED, arg=figures, timeout=120_000)
        tab.emulate_media(media="print")
        tab.pdf(
            path=str(pdf),
            format="A4",
            print_background=True,
            prefer_css_page_size=True,
            scale=0.85,
            display_header_footer=True,
            header_template="<span></span>",
            footer_template="<div style='font-size:8px;width:100%;text-align:center'>"
            "<span class='pageNumber'></span> / <span class='totalPages'></span></div>",
        )
        browser.close()


def main(argv: list[str]) -> int:
    html = Path(argv[1] if len(argv) > 1 else ROOT / "_build" / "html").resolve()
    start = time.perf_counter()
    page = combined_page(html, toc_pages(ROOT / "_toc.yml"))
    pdf = html / "piezoavc-book.pdf"
    try:
        print_pdf(page, pdf)
    finally:
        page.unlink(missing_ok=True)
    print(f"build_pdf: {pdf} ({pdf.stat().st_size / 1e6:.1f} MB) in {time.perf_counter() - start:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
