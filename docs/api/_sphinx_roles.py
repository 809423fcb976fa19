"""MkDocs hook: drop the Sphinx role prefixes (``:class:``, ``:func:``, ...) of the docstrings.

The docstrings are numpydoc with Sphinx cross-reference roles; mkdocstrings renders
``:func:`run_lp``` as ``:func:<code>run_lp</code>``. The role adds nothing on this site, so
only the code span stays. The ``:math:`` role becomes inline math that the site's MathJax
typesets (the markup of ``pymdownx.arithmatex``, generic mode).
"""

from __future__ import annotations

import re

ROLE = re.compile(r":(?:py:)?(?:class|func|meth|mod|data|attr|exc|obj):(?=<code>)")
MATH = re.compile(r":math:<code>(.*?)</code>", re.DOTALL)


def on_page_content(html: str, page, config, files) -> str:
    """Return the page's HTML without role prefixes, ``:math:`` spans as inline math."""
    html = MATH.sub(lambda m: f'<span class="arithmatex">\\({m[1]}\\)</span>', html)
    return ROLE.sub("", html)
