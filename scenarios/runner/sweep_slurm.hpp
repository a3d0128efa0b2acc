// The Slurm backend of `cddr sweep`: a job array whose task t runs the
// sweep's cases t*chunk .. t*chunk+chunk-1 (`cddr sweep run-case DIR --index
// I --count M`), and the tasks' states as Slurm itself reports them.
//
// Files, all under the sweep's folder DIR:
//   DIR/slurm/sweep.sbatch        the array script (resubmittable by hand)
//   DIR/slurm/submit_command      the sbatch command line that submitted it
//   DIR/slurm/job_id              the array's job id
//   DIR/slurm/job.json            {job_id, tasks, cases, chunk}
//   DIR/slurm/task_<job>_<t>.out  each task's stdout and stderr
//
// Task states come from the controller (`scontrol show job`, which keeps a
// finished job for MinJobAge, 300 s by default) and, for the tasks it no
// longer knows, from accounting (`sacct`, where slurmdbd is configured). A
// task found in neither is Unknown: its state is never guessed from the
// files its cases left.
#pragma once

#include "sweep_table.hpp"

#include <chrono>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cddr::runner {

struct SlurmOptions {
  /// Extra sbatch options, split like a shell's words, e.g.
  /// "--partition=short --time=00:10:00 --mem=2G".
  std::string sbatch_options;
  /// At most this many tasks at once (`--array=0-T%K`); 0 = Slurm's limit.
  int max_parallel = 0;
  /// Cases per array task (>= 1).
  int chunk = 1;
  /// Shell lines run at the start of every task, before the case command,
  /// e.g. "module load gcc/12" on a cluster whose nodes need it.
  std::vector<std::string> setup_lines;
  /// Only these array tasks (`--array=1,4,6`), e.g. a resumed sweep's
  /// unfinished chunks; empty = every task 0..T-1.
  std::vector<int> tasks;
};

/// sbatch, sacct or scontrol missing, refusing, or the controller unreachable;
/// the message names the command and quotes its stderr.
struct SlurmError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The command each task runs for the cases of `dir`: this program's absolute
/// path (from /proc/self/exe), "sweep", "run-case", dir's absolute path.
std::vector<std::string> runCaseCommand(const std::filesystem::path& dir);

/// Writes DIR/slurm/sweep.sbatch for `cases` cases in ceil(cases/chunk)
/// array tasks; task t runs `task_command --index <t*chunk> --count <m>`,
/// m = chunk except for a shorter last chunk. Returns the script's path.
/// Throws std::invalid_argument for cases < 1, chunk < 1 or max_parallel < 0.
std::filesystem::path writeSlurmScript(const std::filesystem::path& dir, int cases,
                                       const SlurmOptions& options,
                                       const std::vector<std::string>& task_command);

/// Writes the script, submits it with `sbatch --parsable <sbatch_options>`,
/// records DIR/slurm/job_id and job.json ({job_id, tasks, cases, chunk},
/// and "array": the task ids when options.tasks names them), and returns
/// the job id.
std::string submitSlurmArray(const std::filesystem::path& dir, int cases,
                             const SlurmOptions& options,
                             const std::vector<std::string>& task_command);

enum class TaskState { Pending, Running, Completed, Failed, TimedOut, Cancelled, NodeFail,
                       OutOfMemory, Unknown };
const char* taskStateName(TaskState s);
/// Neither Pending nor Running.
bool finished(TaskState s);

struct TaskStatus {
  int task = 0;             ///< SLURM_ARRAY_TASK_ID; its cases are task*chunk ...
  TaskState state = TaskState::Unknown;
  std::string slurm_state;  ///< Slurm's own word, e.g. "TIMEOUT"; empty if Unknown
  int exit_code = -1;       ///< the task's exit status once finished, else -1
  int signal = 0;           ///< the signal that ended it (ExitCode's second part)
};

/// The states of tasks 0..tasks-1 of array `job_id`, in task order.
std::vector<TaskStatus> slurmTaskStates(const std::string& job_id, int tasks);
/// The same for the array recorded in DIR/slurm/job.json.
std::vector<TaskStatus> slurmTaskStates(const std::filesystem::path& dir);

/// DIR/slurm/job.json.
struct SlurmJob {
  std::string job_id;
  int tasks = 0, cases = 0, chunk = 1;
  std::vector<int> array;  ///< the submitted task ids (all of 0..tasks-1 unless a list was given)
};
/// True when DIR/slurm/job.json exists (a sweep submitted to Slurm).
bool isSlurmSweep(const std::filesystem::path& dir);
/// Reads DIR/slurm/job.json; throws SlurmError naming the file.
SlurmJob loadSlurmJob(const std::filesystem::path& dir);

/// The failure kind a case gets (sweep.csv's failure_kind) when its task
/// ended in `s` and the case left no case folder of its own: "task_failed",
/// "timeout" (the task's --time limit; the local backend's --case-timeout
/// kind), "cancelled", "node_fail", "out_of_memory"; "" for a state that is
/// no failure (pending, running, completed, unknown).
std::string slurmFailureKind(TaskState s);

/// `cddr sweep collect` of a Slurm sweep: every case of the table with no
/// case folder ("missing") whose task (case i is task i / chunk) Slurm
/// reports failed, timed out, cancelled, lost with its node or out of
/// memory becomes "failed" with slurmFailureKind; a case with its own
/// case.json keeps its own kind. Returns how many cases it marked.
int markFailedTasks(sweep::SweepTable& table, const std::vector<TaskStatus>& states, int chunk);

/// Polls slurmTaskStates(dir) every `poll` until no task is Pending or
/// Running, calling `on_poll` (if set) with each poll's states; returns the
/// last. Throws SlurmError when Slurm stays unreachable for three polls.
std::vector<TaskStatus> waitForSlurmArray(
    const std::filesystem::path& dir, std::chrono::milliseconds poll = std::chrono::seconds(10),
    const std::function<void(const std::vector<TaskStatus>&)>& on_poll = {});

}  // namespace cddr::runner
