"""A stdlib HTML reader for the report tests: images, resource references, table rows."""

from html.parser import HTMLParser


class ReportParser(HTMLParser):
    """Collect ``<img>`` attributes, every src/href, section ids and table rows.

    ``rows`` holds ``(section id, heading, [cell texts])`` for every ``<tr>`` with ``<td>``.
    """

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.imgs, self.refs, self.sections, self.rows, self.tags = [], [], [], [], []
        self.errors = {}
        self.generated = None
        self._section = self._heading = None
        self._cells = self._text = None
        self._in = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.append(tag)
        for name in ("src", "href"):
            if name in a:
                self.refs.append(a[name])
        if tag == "img":
            self.imgs.append({**a, "section": self._section})
        if tag == "section":
            self._section = a.get("id")
            self.sections.append(self._section)
        if tag in ("h2", "h3"):
            self._in, self._text = "heading", []
        if tag == "tr":
            self._cells = []
        if tag in ("td", "th"):
            self._in, self._text = tag, []
        if tag == "div" and "error" in (a.get("class") or "").split():
            self._in, self._text = "error", []
        if a.get("id") == "generated":
            self._in, self._text = "generated", []

    def handle_data(self, data):
        if self._text is not None:
            self._text.append(data)

    def handle_endtag(self, tag):
        text = "".join(self._text or [])
        if tag in ("h2", "h3") and self._in == "heading":
            self._heading = text
        elif tag == "td" and self._in == "td" and self._cells is not None:
            self._cells.append(text)
        elif tag == "th":
            pass
        elif tag == "div" and self._in == "error":
            self.errors[self._section] = text
        elif tag == "td" and self._in == "generated":
            self.generated = text
        elif tag == "tr" and self._cells:
            self.rows.append((self._section, self._heading, self._cells))
            self._cells = None
        else:
            return
        if tag != "tr":
            self._in, self._text = None, None

    def table(self, section, heading=None) -> dict:
        """Rows of a section (and heading) as ``{first cell: other cells}``."""
        return {c[0]: c[1:] for s, h, c in self.rows
                if s == section and (heading is None or h == heading)}


def parse(text: str) -> ReportParser:
    parser = ReportParser()
    parser.feed(text)
    parser.close()
    return parser
