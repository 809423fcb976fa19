"""MkDocs hook: drop the Sphinx role prefixes (``:class:``, ``:func:``, ...) of the docstrings.

The docstrings are numpydoc with Sphinx cross-reference roles; mkdocstrings renders
``:func:`run_lp``` as ``:func:<code>run_lp</code>``. The role adds nothing on this site, so
only the code span stays.
"""

from __future__ import annotations

import re

ROLE = re.compile(r":(?:py:)?(?:class|func|meth|mod|data|attr|exc|obj):(?=<code>)")


def on_page_content(html: str, page, config, files) -> str:
    """Return the page's HTML without role prefixes in front of code spans."""
    return ROLE.sub("", html)
