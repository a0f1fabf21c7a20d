"""Result objects in notebooks: a short ``repr``, an HTML table, plain records, DataFrames.

Every result of an analysis (modes, resonance, sensitivity, tuning...) describes itself as a
table: ``records()`` gives one dict a row (plain Python, no pandas needed), ``to_frame()`` the
same as a pandas DataFrame (``pip install 'torvib[pandas]'``), and Jupyter shows
``_repr_html_``, the first rows as an HTML table. ``repr()`` stays one line.
"""

from __future__ import annotations

from typing import Any

HTML_ROWS = 30
"""Rows an HTML table shows (the rest are counted)."""


class Tabular:
    """Mixin: ``records()`` (defined by the class) to ``to_frame()`` and ``_repr_html_()``."""

    def records(self) -> list[dict]:  # pragma: no cover - every subclass defines it
        raise NotImplementedError

    def summary(self) -> str:
        """One line: what the result holds."""
        return f"{len(self.records())} rows"

    def short_repr(self) -> str:
        return f"<{type(self).__name__}: {self.summary()}>"

    def to_frame(self) -> Any:
        """The records as a pandas DataFrame (pandas is an optional extra)."""
        try:
            import pandas
        except ImportError:
            raise ImportError("to_frame() needs pandas: pip install 'torvib[pandas]' (or use "
                              ".records(), plain dicts)") from None
        return pandas.DataFrame.from_records(self.records())

    def _repr_html_(self) -> str:
        import html  # for notebooks only

        rows = self.records()
        head = list(rows[0]) if rows else []

        def cell(value) -> str:
            if isinstance(value, float):
                return f"{value:.6g}"
            return html.escape(str(value))

        out = [f"<p>{html.escape(self.short_repr())}</p>", "<table>",
               "<tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>"]
        for row in rows[:HTML_ROWS]:
            out.append("<tr>" + "".join(f"<td>{cell(row[h])}</td>" for h in head) + "</tr>")
        out.append("</table>")
        if len(rows) > HTML_ROWS:
            out.append(f"<p>{len(rows) - HTML_ROWS} more rows: .records() or .to_frame()</p>")
        return "\n".join(out)
