// A sweep file: many runs of one base scenario, each with a few keys
// changed (the `--set` overrides of `cddr run`). Loaded as strictly as a
// scenario (unknown keys with suggestions, types, ranges; every message
// "<file>:<line>: <key>: <problem> (found `<value>`)"), and every case's
// scenario is loaded and validated before anything runs.
//
//   name: kp_kd_grid                    # optional; default: the file's stem
//   description: "..."                  # optional
//   base: ../paper/three_cable_feedforward.yaml   # relative to this file
//   set: {simulation.duration: 0.5}     # optional: the same override in every case
//   axes:
//     grid:                             # the cartesian product of these
//       controller.kp: [500, 1000, 2000]            # a list of values
//       controller.kd: {linspace: [5, 40, 8]}       # a, b, n (a, b included)
//       robot.pulley.damping: {logspace: [1e-3, 1e-1, 3]}  # a, b > 0: geometric steps
//       (the points between a and b rounded to 12 significant digits, so
//       that 250..8000 gives 500, not 499.99999999999983)
//     zip:                              # these vary together (lists of one length)
//       robot.mass: [1, 2]
//       robot.pulley.inertia: [0.0008, 0.0016]
//     random:                           # a seeded Monte Carlo draw
//       samples: 200
//       seed: 1
//       robot.mass: {relative: 20}                   # uniform within +-20 % of the base value
//       robot.pulley.inertia: {uniform: [0.0006, 0.001]}
//       robot.pulley.damping: {normal: {mean: 0.01, std: 0.002}}
//   render: {best: 3, by: peak_error_m}  # none (default) | all | {best|worst: N, by: FIGURE}
//   plots: [peak_error_m, min_tension_N] # summary figures plotted (default: a few)
//   scatter: [[peak_error_m, max_torque_Nm]]  # optional: y against x, figure pairs [x, y]
//
// Expansion: the cases are every combination of the grid axes (the first
// axis varies slowest, the last fastest), times each position of the zip
// group, times each random sample: index = ((g * Z) + z) * S + s. Random
// sample s draws the same values in every grid/zip combination (common
// random numbers, so "feedforward on" and "off" see the same robots). The
// draws come from a 64-bit Mersenne Twister seeded with `seed`, sample by
// sample, keys in file order, through distributions written here (not the
// standard library's, whose algorithms vary between implementations), so a
// seed gives the same cases on every platform.
#pragma once

#include "scenario.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace cddr::sweep {

/// Thrown for a rejected sweep file, or for cases whose scenario is
/// rejected; what() has one problem per line.
class SweepError : public scenario::ScenarioError {
 public:
  using scenario::ScenarioError::ScenarioError;
};

enum class AxisKind { Grid, Zip, Random };
enum class Distribution { Uniform, Normal, Relative };

/// One swept key.
struct Axis {
  std::string key;          ///< a `--set` key path: "controller.kp"
  AxisKind kind = AxisKind::Grid;
  int line = 0;             ///< 1-based line of the key in the sweep file
  /// Grid and zip: the values, as override text ("100", "true", "[0, 1]").
  std::vector<std::string> values;
  /// Random: the distribution. Uniform [a, b]; Normal mean a, std b;
  /// Relative: uniform in base (1 -+ a / 100), with base the base scenario's
  /// value of the key (b).
  Distribution distribution = Distribution::Uniform;
  double a = 0, b = 0;
};

/// Which cases get a video, plots and report (`render:`).
struct RenderSelection {
  enum class Mode { None, All, Best, Worst } mode = Mode::None;
  int count = 0;             ///< Best/Worst: how many cases
  std::string by;            ///< Best/Worst: the summary figure ranked (summaryNumbers())
  /// Best/Worst: which end is best: lower values (errors, torques) unless
  /// `better: higher` (a minimum tension).
  bool higher_is_better = false;
};

struct SweepFile {
  std::string name;          ///< `name:` or the file's stem
  std::string description;
  std::string source_file;   ///< the sweep file, absolute
  std::string base;          ///< the base scenario, absolute
  std::vector<std::string> set;  ///< "key=value" overrides of every case (`set:`)
  std::vector<Axis> axes;    ///< file order: grid, zip, random
  int samples = 0;           ///< random: draws (0 without `random:`)
  std::uint64_t seed = 0;
  RenderSelection render;
  std::vector<std::string> plots;  ///< summary figures to plot
  /// Figure against figure: [x, y] pairs (`scatter:`).
  std::vector<std::vector<std::string>> scatter;
};

/// One run of the sweep.
struct Case {
  int index = 0;
  std::string id;                       ///< index as 4 digits (more when needed): "0007"
  std::vector<std::string> values;      ///< one override text per axis, in axis order
  std::vector<std::string> overrides;   ///< `set:` then "key=value" per axis
  bool render = false;                  ///< render: all
};

/// The case folder's name of `index` among `count` cases: at least 4 digits.
std::string caseId(int index, int count);

/// Load and check a sweep file (the base scenario too, with `set:`: the
/// relative draws need its values). Throws SweepError.
SweepFile loadSweepFile(const std::string& path);
/// Same from text; `origin` names it in messages and relative paths start
/// at its folder.
SweepFile parseSweepFile(const std::string& yaml_text, const std::string& origin);

/// Every case, in index order (see the expansion above).
std::vector<Case> expand(const SweepFile& sweep);

/// Loads and builds every case's scenario (base + overrides: every check the
/// run makes before simulating); throws SweepError naming each rejected case
/// by index with its overrides and the loader's message (the first few
/// cases in full, then a count). Returns the files the cases read: the
/// sweep file, the base and every path file (absolute, each once).
std::vector<std::string> validateCases(const SweepFile& sweep, const std::vector<Case>& cases);

/// A number as override text: the shortest that reads back exactly,
/// integral values without a fraction ("100", "0.0008").
std::string numberText(double v);

}  // namespace cddr::sweep
