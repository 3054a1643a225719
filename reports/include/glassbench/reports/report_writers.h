#pragma once
// Writers that turn one ReportDocument (report_document.h) into files: Markdown, LaTeX, CSV, JSON
// and one self-contained HTML page with inline SVG plots. Every writer is a pure function of the
// document (no dates, no paths, no locale), so the same document gives the same bytes on every run
// and machine.
//
// Number formatting, shared by all text formats: a value prints with its Cell::decimals digits
// after the point ("0.970"), an interval follows it in brackets ("0.970 [0.910, 0.990]"), NaN
// prints "n/a". Published cells (numbers from a paper) are marked in every format: italics plus a
// table note in Markdown, \textit in LaTeX, a distinct style in HTML, "published": true in JSON.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "glassbench/reports/report_document.h"

namespace glassbench::reports {

enum class ReportFormat { kMarkdown, kLatex, kCsv, kJson, kHtml };

// "md", "tex", "csv", "json", "html": the names the CLI takes and the file extensions written.
std::string ToString(ReportFormat format);
// The inverse of ToString. Throws Error naming the unknown format and the valid ones.
ReportFormat ParseReportFormat(std::string_view name);
// A comma-separated list, e.g. "md,tex,csv,json,html" (spaces around names are ignored, duplicates
// are dropped, order is kept). Throws Error on an unknown or empty name.
std::vector<ReportFormat> ParseReportFormats(std::string_view list);
// Every format, in enum order.
std::vector<ReportFormat> AllReportFormats();

// `value` with exactly `decimals` digits after the point, locale-independent; "-0.00" prints
// "0.00", NaN "n/a", infinities "inf" / "-inf". decimals is clamped to [0, 17].
std::string FormatNumber(double value, int decimals);
// A cell as plain text: its text, or its number with the interval ("0.97 [0.91, 0.99]").
std::string FormatCell(const Cell& cell);

// The data behind a plot as a table, for the formats that cannot draw (Markdown, LaTeX):
//  - a line plot: one row per distinct x (sorted), a column per series (empty where a series has no
//  point);
//  - a heat map: one row per row label, a column per column label;
//  - a bar chart: one row per category, a column per series (with its interval).
// The table's id, title and caption come from the plot.
Table LinePlotAsTable(const LinePlot& plot);
Table HeatmapAsTable(const Heatmap& heatmap);
Table BarChartAsTable(const BarChart& chart);

// Checks what every writer needs; throws Error naming the table, plot or figure and the rule broken
// (see the renderers below). The renderers call it themselves.
void ValidateReportDocument(const ReportDocument& document);
// `text` (e.g. a method name) with every character an id may not hold ([A-Za-z0-9_.-]: ids name
// files) replaced by '-', to build ids from.
std::string IdSafe(std::string text);

// Renderers, one string per file. Figures are referenced as "figures/<id>.png" (Markdown, LaTeX,
// JSON) or embedded as PNG data URIs downscaled to at most 640 px wide (HTML). Throw Error on a
// document that cannot be written: an id that is not file-name safe ([A-Za-z0-9_.-], not starting
// with '.') or used twice among tables, plots or figures, a row whose length differs from its
// columns, a plot whose data arrays disagree in size, a figure that is empty or not 8-bit.
std::string RenderMarkdown(const ReportDocument& document);
// A fragment ready to \input into a document that loads booktabs and graphicx: one \section per
// Section, one table environment (label tab:<id>) per Table and per plot, one figure environment
// per Figure.
std::string RenderLatex(const ReportDocument& document);
// RFC 4180 (CRLF line ends, fields quoted when they hold a comma, quote or line break). Numbers
// print with enough digits to read back exactly; a column with any interval gains "<col> lo" and
// "<col> hi" after it.
std::string RenderCsv(const Table& table);
// {"format": "glassbench-report", "schema_version": 1, "title", "subtitle", "sections": [...]},
// with typed cells: {"value", "decimals", "published"[, "interval": {"lo", "hi"}]} or {"text"}; NaN
// is null.
std::string RenderJson(const ReportDocument& document);
// One HTML5 page with everything inline (CSS, SVG, PNG data URIs, one small script that writes the
// number of <svg> elements into <span id="gb-svg-count">): no network access is needed to show it.
std::string RenderHtml(const ReportDocument& document);

// Writes `document` in `formats` into `dir` (created if needed): report.md, report.tex,
// tables/<id>.csv, report.json, report.html, and figures/<id>.png when Markdown, LaTeX or JSON is
// asked for. Every file is written atomically. The document is validated before anything is
// written.
void WriteReport(const ReportDocument& document, const std::filesystem::path& dir,
                 const std::vector<ReportFormat>& formats);

}  // namespace glassbench::reports
