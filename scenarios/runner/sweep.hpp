// `cddr sweep`: the plan, the running of cases by index, and the collection
// of their results, for every backend (the local pool in sweep_local.hpp,
// Slurm in sweep_slurm.hpp). The files are those of sweep_table.hpp.
#pragma once

#include "out_folder.hpp"
#include "sweep_file.hpp"
#include "sweep_table.hpp"

#include <functional>
#include <string>
#include <vector>

namespace cddr::sweep {

/// Where the cases run (`--backend`).
enum class Backend { Local, Slurm };

/// The plan of a loaded, validated sweep.
Plan makePlan(const SweepFile& sweep, const std::vector<Case>& cases);

/// Prepares a claimed sweep folder for a new sweep: removes the outputs the
/// earlier sweep's manifest lists (of sweepOutputs(); nothing else) and
/// writes sweep_plan.json. Throws std::runtime_error naming the folder.
void startSweepFolder(runner::OutputFolder& folder, const Plan& plan);
/// The same for DIR, claimed for the call alone (runner::OutputFolder; throws
/// runner::FolderRefused for a folder that is not a sweep's).
void startSweepFolder(const std::string& dir, const Plan& plan);

/// Runs one case exactly as `cddr run BASE --set OVERRIDES --out OUT_DIR
/// [--no-render] --quiet` would, in this process; returns its exit status.
using RunCaseFn = std::function<int(const std::string& base, const std::vector<std::string>& overrides,
                                    const std::string& out_dir, bool render)>;

/// `cddr sweep run-case DIR --index I --count M`: runs cases I..I+M-1 of
/// DIR's plan one after the other, each into its temporary folder (its
/// stdout and stderr into cddr.log there), writes case.json and renames the
/// folder to DIR/cases/NNNN (replacing an earlier one). `stop` is asked
/// between cases (an interrupted sweep starts no further case). Returns 0
/// when every case completed, else 1; throws std::runtime_error on a bad
/// plan or index range. `skip_completed`: a case that already has a
/// completed folder is left alone (a resumed Slurm chunk).
int runCases(const std::string& dir, int first, int count, const RunCaseFn& run, const std::function<bool()>& stop,
             bool skip_completed = false);

/// The record of how a worker's exit status maps to a case's outcome.
CaseRecord caseRecordFor(int index, int exit_status, const std::string& run_dir, double wall_time_s);

/// Moves a finished temporary case folder to its final name (an earlier
/// folder of the case is replaced).
void publishCase(const std::string& temp_dir, const std::string& final_dir);

/// The indices of the plan's cases that have no completed case folder.
std::vector<int> casesToRun(const std::string& dir, const Plan& plan);

/// `cddr sweep collect DIR` without the plots: DIR/sweep.csv and
/// DIR/sweep.json from every case folder. `amend` (if set) sees the table
/// before it is written (the Slurm backend marks the cases of failed tasks).
/// Returns the table.
SweepTable collectTable(const std::string& dir, const std::function<void(SweepTable&)>& amend = {});

/// The cases `render:` best/worst selects (completed cases ranked by the
/// figure; ties by index), in rank order; empty for none/all.
std::vector<int> selectForRendering(const Plan& plan, const SweepTable& table);

/// `cddr sweep status DIR` for the local backend: the counts of completed,
/// failed, running (a temporary folder) and missing cases.
struct SweepStatus {
  int cases = 0, completed = 0, failed = 0, running = 0, missing = 0;
};
SweepStatus localStatus(const std::string& dir);

}  // namespace cddr::sweep
