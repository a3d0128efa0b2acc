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

/// out_dir/index.html comparing runs: the summary figures side by side, each
/// of the paper's statements (Section 5) beside what the runs show, and
/// overlay plots of the tracking error across runs (out_dir/plots/). Plots a
/// run's own figures first if its DIR/plots is missing. Returns the files
/// written (index.html first).
std::vector<std::string> writeComparisonReport(const std::string& out_dir,
                                               const std::vector<std::string>& run_dirs);

}  // namespace cddr::render
