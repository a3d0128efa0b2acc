// The runner: runs a loaded model (scenario::Model) on its plant, writes
// the run's outputs and summarises the result. Knows nothing of rendering.
#pragma once

#include "out_folder.hpp"
#include "run_files.hpp"
#include "scenario.hpp"
#include "scene_file.hpp"

#include <cddr/plant.hpp>
#include <cddr/preflight.hpp>

#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <string>

namespace cddr::runner {

/// The figures of summary.json (the run-output contract, run_files.hpp).
using Summary = runfiles::Summary;

/// The summary built one row at a time, so that a run need not keep its rows.
class SummaryAccumulator {
 public:
  explicit SummaryAccumulator(const scenario::Model& m);
  void add(const PlantSample& row);
  /// The summary of the rows added, with the run's events and status.
  Summary finish(const SimulationResult& r, double wall_time_s) const;
  /// Signed distance of the last row's X inside the anchors' polygon, m (< 0 outside).
  double lastInsideDistance() const { return m_lastInside; }

 private:
  Summary m_sum;
  std::vector<Vec2> m_polygon;
  double m_sumSq = 0, m_sumSqTheta = 0;
  long m_rows = 0;
  double m_firstT = 0, m_lastT = 0, m_lastInside = 0;
  Vec2 m_lastError = Vec2::Zero();
  double m_lastErrorTheta = 0;
  std::vector<int> m_lastSlack;
  VecN m_radius_m;                        ///< r_i, m
  VecN m_sumSqTorque, m_sumPower, m_lastTension;  ///< per motor: sum tau_i^2, sum tau_i betad_i; last t_i
  double m_slackTimeFromFlags = 0;
  int m_slackEventsFromFlags = 0;
};

/// A run stops (failure_kind "allocator_infeasible") once more than this many
/// consecutive samples have an allocation that is not Optimal.
constexpr int kMaxConsecutiveAllocatorFailures = 100;

struct RunOutput {
  scenario::Scenario scenario;
  runfiles::SceneFile scene;  ///< what the renderer needs of the model (scene.json)
  SimulationResult result;  ///< samples empty when the run streamed them (RunOptions)
  Summary summary;
};

/// A run's output folder, written as the run goes: timeseries.csv row by row
/// (so memory does not grow with the run), then summary.json and
/// scenario.yaml. Each file is written under a temporary name and renamed
/// when complete.
class RunWriter {
 public:
  /// Claims `dir` before anything is simulated (OutputFolder: created if
  /// needed, locked for the writer's lifetime, refused when it is not empty
  /// and no run's manifest is there, unless `force`). The outputs the earlier
  /// run's manifest lists are removed, nothing else. Throws FolderRefused
  /// (an input error) or std::runtime_error naming the folder and the problem.
  RunWriter(const std::string& dir, const scenario::Scenario& s, bool force = false);
  ~RunWriter();
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;
  /// Adds a row (written in whole rows, 64 KiB at a time). A write error
  /// (a full disk, a file size limit, a vanished folder) throws
  /// std::runtime_error naming the file; the file then ends on its last
  /// whole row and later rows are dropped.
  void add(const PlantSample& row);
  /// Writes the rows added so far (throws as add()).
  void flush() { flushRows(); }
  /// The time of the file's last whole row, s (NaN before any).
  double lastWrittenTime() const { return m_lastWrittenT; }
  /// A write failed: the file ends at lastWrittenTime().
  bool failed() const { return m_failed; }
  /// Closes timeseries.csv and writes summary.json, scenario.yaml and scene.json.
  /// Returns the paths written.
  std::vector<std::string> finish(const RunOutput& run);
  const std::string& dir() const { return m_dir; }
  /// The folder, held until the writer is destroyed (rendering writes into
  /// it after finish(); seal() again then).
  OutputFolder& folder() { return *m_folder; }

 private:
  void flushRows();

  std::string m_dir, m_csvPart;
  std::unique_ptr<OutputFolder> m_folder;
  int m_csv = -1;                  ///< timeseries.csv.part
  std::size_t m_written = 0;       ///< bytes of whole rows in the file
  bool m_failed = false;           ///< a write failed: no more rows
  std::vector<runfiles::ColumnRef> m_layout;
  std::string m_buffer;            ///< whole rows not yet written
  std::vector<std::pair<std::size_t, double>> m_rowEnds;  ///< each buffered row's end in m_buffer, and its t_s
  double m_lastWrittenT = std::numeric_limits<double>::quiet_NaN();
};

/// Rewrites DIR/summary.json (after rendering, to record its outcome).
void writeSummary(const std::string& dir, const RunOutput& run);

/// Bytes that timeseries.csv of this scenario will take, estimated from its
/// row count and column count (about 14 bytes a value).
double estimatedCsvBytes(const scenario::Scenario& s);

struct RunOptions {
  /// Sees every row as it is made; returning false stops the run (failure_kind "stopped").
  std::function<bool(const PlantSample&)> on_sample;
  /// When given, every row goes to it as it is made (RunWriter::add) and
  /// RunOutput::result.samples stays empty; the caller then calls finish().
  RunWriter* writer = nullptr;
  /// The pre-flight check already made (preflightScenario); null: made here.
  const PreflightReport* preflight = nullptr;
  /// Asked between the plant's integrator steps (SimulationOptions::
  /// should_stop); true ends the run at once, "stopped", with a last row.
  std::function<bool()> should_stop;
};

/// The pre-flight's step: 1 ms, or finer where the reference's own timing
/// asks for it (40 samples per period of a circle or of a Lissajous
/// figure's highest frequency; a quarter of the shortest time between timed
/// points), with at most kMaxPreflightSamples (never coarser than 1 ms).
/// `coverage` (when given) gets "" when the step follows the reference's
/// timing, else a note that faster features may be missed (`lines` and
/// G-code, whose timing the library makes).
constexpr double kPreflightStep_s = 1e-3;
constexpr double kMaxPreflightSamples = 2e7;
double preflightStep(const scenario::Scenario& s, std::string* coverage = nullptr);

/// The pre-flight check of a model's reference (cddr/preflight.hpp), at
/// preflightStep() over simulation.duration, with the model's controller;
/// `should_stop` is asked at every sample (true: the report says interrupted).
PreflightReport preflightScenario(const scenario::Model& m, const std::function<bool()>& should_stop = {});
/// "wrench at t = 0.123 s, X_R = (0.1, 0.2) m" for the report's first
/// failure ("" when it passes).
std::string preflightText(const PreflightReport& r);
/// The report's results into a summary's preflight fields.
void recordPreflight(const PreflightReport& r, Summary& summary);

/// Run a loaded model (see RunOptions). The run also stops, keeping the
/// samples so far, on a non-finite sample, on more than
/// kMaxConsecutiveAllocatorFailures consecutive non-Optimal allocations, when
/// the end effector leaves the anchors' polygon under simulation.stop_outside,
/// and on an exception thrown while simulating. Throws std::invalid_argument
/// only when the plant cannot be built.
RunOutput runScenario(const scenario::Model& m, const RunOptions& options);
/// The same, keeping every row in memory.
RunOutput runScenario(const scenario::Model& m, std::function<bool(const PlantSample&)> on_sample = {});

/// The summary of a run that kept its rows (SummaryAccumulator over them).
Summary summarize(const scenario::Model& m, const SimulationResult& r, double wall_time_s);

/// Write the outputs of a run that kept its rows into `dir` (RunWriter).
std::vector<std::string> writeOutputs(const std::string& dir, const RunOutput& run);

/// summary.json text (for tests and the report).
std::string summaryJson(const RunOutput& run);

}  // namespace cddr::runner
