// The `boneless bench` report (pipeline/bench.h) as stable JSON (format "boneless-bench",
// version kBenchReportVersion; the fields are documented in README "The bench report"), read back
// for comparing two machines or two versions, as a few lines of text, and as a PNG plot.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "offline/preview/preview.h"
#include "pipeline/bench.h"

namespace boneless::pipeline {

// JSON text of a report (2-space indented). Per-frame figures are columns: one array per field
// under each configuration's "per_frame". An infinite squash (an edge collapsed to a point) is
// written as null.
std::string bench_report_json(const BenchReport& report);

// Reads what bench_report_json wrote. Throws InputError(file, field, reason) for text that is not
// JSON, another format, a version this build does not read, or a missing or mistyped field.
BenchReport parse_bench_report(std::string_view json, const std::string& file = "");

// A short human-readable summary: the machine and load, then one line per configuration (median,
// p95, p99, max, the stage split, memory, shape) and the thread scaling.
std::string bench_report_text(const BenchReport& report);

// The plot: one panel per configuration, stacked, each on its own time axis; in each, every
// frame's time as a bar stacked by stage (render on top with --render), the p95 as a red line and
// the median as a dark one, so a spike is seen at a glance. Frames beyond the axis (over twice the
// panel's p99) are drawn to the top with a red tip. `width` >= 400, `panel_height` >= 120 (BONELESS_ASSERT).
preview::RgbImage plot_bench(const BenchReport& report, int width = 1400, int panel_height = 260);

// Colour of stage s in [0, kStageCount], kStageCount being render (the plot's legend).
preview::Rgb stage_colour(int stage);

}  // namespace boneless::pipeline
