// The parts the run report and the comparison page share (report.hpp's
// two pages). Internal to render/src/.
#pragma once

#include "cddr/render/report.hpp"
#include "cddr/render/timeseries.hpp"

#include "scene_file.hpp"
#include "shared.hpp"

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace cddr::render {

/// A run folder as the reports read it: scene.json, summary.json and the
/// time series.
struct Run {
  std::string dir, label;
  runfiles::SceneFile sc;   ///< scene.json: what the run says of its model
  RunSummary sum;
  TimeSeries ts;
  bool has_ts = true;            ///< false: an incomplete run whose timeseries.csv cannot be read
  std::string ts_error;          ///< why, when !has_ts
  std::string failure;           ///< summary.json's failure_kind and failure, when !sum.completed
  int cables() const { return static_cast<int>(sc.anchors_m.size()); }
  bool ff() const { return sc.feedforward; }
  std::string plant() const { return sum.plant.empty() ? sc.plant : sum.plant; }
  bool torqueReading() const { return sc.torque_reading; }
  double peak_m() const { return std::max(sum.peak_error_x_m, sum.peak_error_y_m); }
};

/// The run folder's files. With `allow_partial`, a run that did not
/// complete is kept even when its time series cannot be read (too few rows).
Run loadRun(const std::string& dir, bool allow_partial = false);

/// A row of the summary table: a number of summary.json (by its key in the
/// run-output contract), shown scaled.
struct SummaryRow {
  std::string label, unit, key;
  double scale;
  const char* fmt;
};
const std::vector<SummaryRow>& summaryRows();
/// The row's number of `s` as the table shows it.
std::string scaled(const RunSummary& s, const SummaryRow& r);

/// `target` relative to `base` (for links between pages).
std::string relativePath(const std::filesystem::path& target, const std::filesystem::path& base);

/// The scenario keys that differ between runs (scenario.yaml of each run
/// folder, walked with yaml-cpp; scenario_diff.cpp).
struct ParamDiff {
  std::vector<std::string> keys;                 ///< differing key paths, in document order
  std::vector<std::vector<std::string>> values;  ///< [key][run]: YAML text, or "" if absent
  std::size_t identical = 0;                     ///< keys with one value in every run
};
ParamDiff differingKeys(const std::vector<std::string>& run_dirs);

}  // namespace cddr::render
