// The sweep-output contract: the files of a sweep folder, defined once. The
// runner writes them (scenarios/runner/sweep*.cpp), both backends read them,
// and the rendering module reads sweep.json for the plots and report.html.
//
//   DIR/sweep_plan.json       the expanded cases (written before anything runs)
//   DIR/cases/NNNN/           one `cddr run` output folder per case, plus
//   DIR/cases/NNNN/case.json  {index, exit_status, failure_kind, wall_time_s, host}
//   DIR/cases/NNNN/cddr.log   the case's own stdout and stderr
//   DIR/sweep.csv, sweep.json one row per case (collect)
//   DIR/plots/, report.html   the sweep's plots and page (collect)
//
// A case is written into DIR/cases/.NNNN.tmp.<host>.<pid> and renamed to
// DIR/cases/NNNN when done (rename(2) is atomic on one file system, shared
// storage included), so a case folder is either whole or absent.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace cddr::sweep {

inline const std::string kPlanFile = "sweep_plan.json";
inline const std::string kCasesDir = "cases";
inline const std::string kCaseFile = "case.json";
inline const std::string kCaseLog = "cddr.log";
inline const std::string kSweepCsv = "sweep.csv";
inline const std::string kSweepJson = "sweep.json";
inline const std::string kSweepReport = "report.html";
inline const std::string kSweepPlots = "plots";
inline const std::string kSlurmDir = "slurm";  ///< a Slurm submission's script, job record and task logs
/// The sweep's manifest: {"kind": "sweep", "files": [...]} (runner/out_folder.hpp).
inline const std::string kSweepManifest = ".cddr-sweep.json";
/// Every file and folder a sweep may write into its folder.
inline std::vector<std::string> sweepOutputs() {
  return {kPlanFile, kCasesDir, kSweepCsv, kSweepJson, kSweepPlots, kSweepReport, kSlurmDir};
}

/// DIR/sweep_plan.json.
struct Plan {
  int format = 1;
  std::string name, description;
  std::string sweep_file;  ///< absolute
  std::string base;        ///< the base scenario, absolute
  std::vector<std::string> set;
  struct AxisInfo {
    std::string key;
    std::string kind;      ///< "grid", "zip" or "random"
  };
  std::vector<AxisInfo> axes;
  struct PlanCase {
    int index = 0;
    std::string id;                      ///< the folder name: "0007"
    std::vector<std::string> overrides;  ///< what `cddr run BASE --set ...` gets
    std::vector<std::string> values;     ///< one text per axis
    bool render = false;
  };
  std::vector<PlanCase> cases;
  /// `render:` ("none", "all", "best", "worst"), its count and figure.
  std::string render_mode = "none";
  int render_count = 0;
  std::string render_by;
  bool render_higher_is_better = false;
  std::vector<std::string> plots;  ///< summary figures plotted
  std::vector<std::vector<std::string>> scatter;  ///< [x, y] figure pairs plotted
  /// The files the cases were resolved from (the sweep file, the base, the
  /// path files its cases read), absolute, each with fileHash() of its
  /// bytes: `--resume` refuses a sweep whose inputs changed since.
  struct Input {
    std::string file, hash;
  };
  std::vector<Input> inputs;
};
/// The FNV-1a 64-bit hash of a file's bytes, as 16 hex digits; throws
/// std::runtime_error naming a file that cannot be read.
std::string fileHash(const std::string& path);
/// The inputs of `files` with their hashes (Plan::inputs), duplicates once.
std::vector<Plan::Input> hashInputs(const std::vector<std::string>& files);
/// The first input of `before` whose file now differs from `now` (changed,
/// added or gone), as "`FILE` changed"; "" when they are the same.
std::string changedInput(const std::vector<Plan::Input>& before, const std::vector<Plan::Input>& now);
std::string planJson(const Plan& plan);
Plan parsePlan(const std::string& json_text, const std::string& origin);
/// DIR/sweep_plan.json; throws std::runtime_error naming the file.
Plan loadPlan(const std::string& sweep_dir);

/// How a case ended, as the exit status of `cddr run` says (0 completed,
/// 1 failed part-way, 2 rejected, 3 rendering failed) or what the worker
/// saw (crash, timeout, interrupted).
struct CaseRecord {
  int index = 0;
  int exit_status = 0;      ///< `cddr run`'s; -1 when the worker never returned one
  /// "" when completed; else the run's failure_kind (summary.json: "integrator",
  /// "non_finite", "interrupted", ...), or "rejected" (exit 2), "rendering"
  /// (exit 3), "crash" (the worker died by a signal), "timeout"
  /// (--case-timeout), "interrupted" (the sweep was stopped).
  std::string failure_kind;
  double wall_time_s = 0;   ///< the case's, as the worker measured it
  std::string host;
  bool completed() const { return exit_status == 0; }
};
std::string caseRecordJson(const CaseRecord& r);
CaseRecord parseCaseRecord(const std::string& json_text, const std::string& origin);
/// DIR/cases/NNNN/case.json when the folder is there, else nullopt; throws
/// on a case.json that cannot be read.
std::optional<CaseRecord> loadCaseRecord(const std::string& case_dir);

std::string casesDir(const std::string& sweep_dir);
std::string caseDir(const std::string& sweep_dir, const std::string& id);
/// DIR/cases/.NNNN.tmp.<host>.<pid>
std::string caseTempDir(const std::string& sweep_dir, const std::string& id, const std::string& host, long pid);
/// This machine's name (gethostname), "localhost" when it has none.
std::string hostName();

/// sweep.csv and sweep.json: one row per case of the plan.
struct SweepTable {
  std::string name, sweep_file, base;
  std::vector<Plan::AxisInfo> axes;
  std::vector<std::string> figures;  ///< runfiles::summaryNumbers() keys, file order
  std::vector<std::string> units;    ///< their units
  std::vector<std::string> plots;    ///< figures to plot (the plan's)
  std::vector<std::vector<std::string>> scatter;  ///< [x, y] figure pairs (the plan's)
  std::string render_mode, render_by;
  struct Row {
    int index = 0;
    std::string id;
    /// "completed", "failed" (a case.json saying so) or "missing" (no case folder).
    std::string status;
    std::string failure_kind;  ///< case.json's ("" when completed or missing)
    int exit_status = -1;
    double case_wall_time_s = 0;
    std::string host;
    std::vector<std::string> values;  ///< one per axis
    /// One per figure: the case's summary.json (runfiles::loadSummary), NaN
    /// when the case has none.
    std::vector<double> figures;
    bool rendered = false;  ///< the case folder has report.html
    std::string dir;        ///< "cases/0007", relative to the sweep folder
  };
  std::vector<Row> rows;
  /// Over the completed cases, per figure (NaN when none completed).
  std::vector<double> min, max;
  int completed = 0, failed = 0, missing = 0;
};
/// Reads every case folder of the plan (summaries through runfiles::loadSummary).
SweepTable buildTable(const std::string& sweep_dir, const Plan& plan);
std::string sweepCsv(const SweepTable& t);
std::string sweepJson(const SweepTable& t);
SweepTable parseSweepJson(const std::string& json_text, const std::string& origin);
SweepTable loadSweepJson(const std::string& path);

/// A swept value as a number, NaN when it is not one ("true", "[0, 1]").
double valueNumber(const std::string& text);

/// Writes `text` to `path` through a temporary file and a rename.
void writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace cddr::sweep
