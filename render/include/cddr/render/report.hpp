// HTML reports, self-contained for offline reading (inline CSS, no scripts,
// no external fonts; images and video by relative path).
#pragma once

#include <string>
#include <vector>

namespace cddr::render {

/// DIR/report.html for one run: scenario name, description and parameters,
/// the summary table, DIR/plots/*.png and DIR/video.mp4 if they exist, and the
/// cable events. Returns the path. Throws naming the file on bad input.
std::string writeRunReport(const std::string& run_dir);

/// out_dir/index.html comparing runs of any robot: the summary figures side
/// by side (with a "completed" and a "paper case" row), the scenario keys
/// whose values differ between the runs (scenario.yaml walked with yaml-cpp;
/// identical keys are counted, not listed), and overlay plots of the tracking
/// error across runs (out_dir/plots/). The paper's Section 5 statements, each
/// beside what the runs show, appear only when some completed run is one of
/// the paper's cases; whether it is the run decided from its model against
/// the paper's setup and wrote in scene.json (scenario::paperCase). Runs whose summary.json says `completed: false`
/// are marked with their failure_kind and failure in their column headers,
/// legends and captions, and left out of the paper's verdicts; such a run is
/// kept even if its time series is too short to read. Plots a run's own
/// figures first if its DIR/plots is missing. Returns the files written
/// (index.html first).
std::vector<std::string> writeComparisonReport(const std::string& out_dir,
                                               const std::vector<std::string>& run_dirs);

}  // namespace cddr::render
