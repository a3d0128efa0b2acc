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
/// records DIR/slurm/job_id and job.json, and returns the job id.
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

/// Polls slurmTaskStates(dir) every `poll` until no task is Pending or
/// Running, calling `on_poll` (if set) with each poll's states; returns the
/// last. Throws SlurmError when Slurm stays unreachable for three polls.
std::vector<TaskStatus> waitForSlurmArray(
    const std::filesystem::path& dir, std::chrono::milliseconds poll = std::chrono::seconds(10),
    const std::function<void(const std::vector<TaskStatus>&)>& on_poll = {});

}  // namespace cddr::runner
