"""The metrics panel of the app's page: this run's metrics, the change from the previous run and
the chosen baselines' metrics, in one table."""

from __future__ import annotations

import math

from bokeh.models import ColumnDataSource, CustomJS, DataTable, Div, TableColumn

from ..metrics import KEYS as METRIC_KEYS
from .session import BASELINES, Run
from .widgets import css, fmt, set_data

__all__ = ["MetricsPanel"]

#: Rewrites the cells of a DataTable (``table``) whose value changed, when its source's data
#: change keeps the number of rows; else redraws the grid as BokehJS does.
_TABLE_CELLS_JS = """
const view = Bokeh.index.find_one(table);
if (view == null) return;
const grid = view.grid;
const rows = grid.getDataLength();
view.data.init(table.source, table.view);
if (grid.getDataLength() !== rows || view._af_cells == null) {
    view.updateGrid();
    view._af_cells = [];
}
const columns = grid.getColumns();
const seen = view._af_cells;
for (let r = 0; r < grid.getDataLength(); r++) {
    const item = view.data.getItem(r);
    const was = seen[r] ?? (seen[r] = []);
    for (let c = 0; c < columns.length; c++) {
        const v = item[columns[c].field];
        if (was[c] !== v) {
            if (c in was) grid.updateCell(r, c);
            was[c] = v;
        }
    }
}
"""


class MetricsPanel:
    """The metrics table and its note."""

    def __init__(self):
        self.metrics_src = ColumnDataSource({c: [] for c in ["metric", "current", "change", "previous", *BASELINES]},
                                            name="metrics-table")
        # the columns keep these widths (the table does not fit them to its width: that rewrote its style
        # sheet on every redraw); a baseline's column holds a value of 4 significant digits
        cols = [TableColumn(field="metric", title="metric", width=136), TableColumn(field="current", title="this run", width=66),
                TableColumn(field="change", title="vs previous", width=66), TableColumn(field="previous", title="previous", width=66)]
        cols += [TableColumn(field=n, title={"feedback-linearization": "fb-lin.", "sliding-mode": "sliding"}.get(n, n), width=62)
                 for n in BASELINES]
        self.metrics_cols = {c.field: c for c in cols}
        self.metrics = DataTable(source=self.metrics_src, columns=cols, width=sum(c.width for c in cols) + 4,
                                 height=25 * (len(METRIC_KEYS) + 3) + 4,
                                 index_position=None, sortable=False, reorderable=False, name="metrics", autosize_mode="none",
                                 css_classes=css("metrics"))
        # new data of the same length leave the table's row indices as they were, so BokehJS does not
        # redraw its rows; the cells whose text changed are rewritten in place, which costs far less
        # than re-rendering the table (or its rows, whose new elements all need their styles)
        self.metrics_src.js_on_change("data", CustomJS(args={"table": self.metrics}, code=_TABLE_CELLS_JS))
        self.metrics_note = Div(text="<b>metrics</b> (steady: t ≥ steady_from; lower is better for each; baselines when chosen)",
                                width=sum(c.width for c in cols),
                                styles={"color": "#555", "font-size": "11px"})

    def draw(self, run: Run, prev) -> None:
        """Fill the table: this run's metrics, the change from the previous run's, and the baselines'.

        Parameters
        ----------
        run : Run
            The run.
        prev : Traces or None
            The previous run's traces, when it is shown.
        """
        data = {"metric": ["status", *METRIC_KEYS, "build + core [ms]"],
                "current": [run.traces.status] + [fmt(run.traces.metrics.get(k)) for k in METRIC_KEYS]
                + [f"{run.build_ms:.0f} + {run.sim_ms:.0f}"]}
        change = [""]
        for k in METRIC_KEYS:
            now, was = run.traces.metrics.get(k), (prev.metrics.get(k) if prev is not None else None)
            if now is None or was is None or not (math.isfinite(now) and math.isfinite(was)) or was == 0 or now == was:
                change.append("")
            else:
                change.append(f"{'▼' if now < was else '▲'} {abs(now / was - 1) * 100:.3g} %")
        data["change"] = change + [""]
        data["previous"] = ([prev.status] + [fmt(prev.metrics.get(k)) for k in METRIC_KEYS] + [""]) if prev is not None else [""] * (len(METRIC_KEYS) + 2)
        for n in BASELINES:
            tr = run.baselines.get(n)
            if hasattr(tr, "curves"):
                data[n] = [tr.status] + [fmt(tr.metrics.get(k)) for k in METRIC_KEYS] + [""]
            else:
                data[n] = (["error"] if isinstance(tr, str) else [""]) + [""] * (len(METRIC_KEYS) + 1)
        set_data(self.metrics_src, data)
