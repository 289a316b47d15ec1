"""The report: its layout (:mod:`drcore.report.table`), its types (:mod:`drcore.report.types`),
and the writers that follow the layout: report dicts (and so JSON) and columns."""
