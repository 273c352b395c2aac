# copvk_report: `copvk report`'s self-contained HTML page (docs/report.md): a run's segments,
# per-frame metrics, every start's energy and its overlays, drawn as inline SVG by copvk.
copvk_app_library(report SOURCES svg_chart.cpp run_record.cpp report_page.cpp report_sections.cpp
  thumbnail.cpp
  PUBLIC copvk::eval copvk::results copvk::hit copvk::io)
