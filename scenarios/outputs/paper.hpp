// The paper's four cases of Section 5 as data, in one place
// (scenarios/paper/paper.json and the four scenario files it names, built
// into the program): which runs are the paper's cases, what the paper says
// of each, and the tolerances of those claims. The classifier
// (scenario::paperCase), the comparison report, test_paper and
// tools/paper_table.py all read them from there.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

namespace cddr::runfiles {

struct PaperCase {
  std::string scenario;    ///< its file in scenarios/paper/ ("three_cable_feedforward.yaml")
  std::string yaml;        ///< that file's text
  int cables = 3;
  bool feedforward = true;
  std::string figure;      ///< "Fig. 9"
  std::string paper;       ///< what the paper says of it, in words
  /// The peak tracking error the paper reads off its figure, m (NaN: it
  /// gives none).
  double peak_error_m = std::numeric_limits<double>::quiet_NaN();
};

struct PaperData {
  std::string source;      ///< the paper and section
  std::vector<PaperCase> cases;
  /// A peak error agrees with the paper's within this fraction of it
  /// (its "approximately ±4 cm", read off a plot).
  double peak_error_band = 0;
  /// "Feedforward cuts the error nearly in half": the peak error ratio
  /// without / with feedforward is at least this.
  double feedforward_ratio_min = 0;
  /// A number of a run's scenario is the paper's within this relative
  /// distance, or this absolute one where the paper's value is 0.
  double same_relative = 0, same_absolute = 0;
  /// The keys a run may change and still be a paper case, and why.
  std::vector<std::string> may_differ;
  std::map<std::string, std::string> why;

  /// The case of `cables` cables with or without feedforward, or nullptr.
  const PaperCase* find(int cables, bool feedforward) const;
  bool mayDiffer(const std::string& key) const;
  /// The rule that makes a run one of the paper's cases, in words.
  std::string rule() const;
};

/// The data, read once from what the build took in (throws std::logic_error
/// if it does not parse: a broken build).
const PaperData& paperData();

}  // namespace cddr::runfiles
