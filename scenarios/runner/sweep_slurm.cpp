#include "sweep_slurm.hpp"

#include <nlohmann/json.hpp>

#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

extern char** environ;

namespace cddr::runner {
namespace fs = std::filesystem;

namespace {

struct CommandResult {
  int status = -1;  ///< exit status, or 128 + signal
  std::string out, err;
};

std::string joinWords(const std::vector<std::string>& words) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : " ") + w;
  return s;
}

/// Runs argv (looked up on PATH, no shell) and returns its exit status and
/// output. Throws SlurmError if it cannot be started at all.
CommandResult runCommand(const std::vector<std::string>& argv) {
  int outPipe[2], errPipe[2];
  if (pipe(outPipe) != 0 || pipe(errPipe) != 0)
    throw SlurmError(std::string("cannot create a pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, outPipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, errPipe[1], 2);
  for (int fd : {outPipe[0], outPipe[1], errPipe[0], errPipe[1]})
    posix_spawn_file_actions_addclose(&actions, fd);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(outPipe[1]);
  close(errPipe[1]);
  if (rc != 0) {
    close(outPipe[0]);
    close(errPipe[0]);
    throw SlurmError("`" + joinWords(argv) + "` could not be started: " + std::strerror(rc) +
                     (rc == ENOENT ? " (" + argv[0] + " is not on PATH: is this a Slurm login node?)"
                                   : std::string()));
  }
  CommandResult r;
  pollfd fds[2] = {{outPipe[0], POLLIN, 0}, {errPipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open = 2;
  while (open > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      const ssize_t n = read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[i]->append(buf, static_cast<size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open;
      }
    }
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

SlurmError commandFailed(const std::vector<std::string>& argv, const CommandResult& r,
                         const std::string& what) {
  return SlurmError("`" + joinWords(argv) + "` " + what + " (exit status " +
                    std::to_string(r.status) + "): " +
                    (trimmed(r.err).empty() ? trimmed(r.out) : trimmed(r.err)));
}

/// Splits like a POSIX shell's words: blanks separate, '...' and "..." quote,
/// a backslash escapes the next character (outside single quotes).
std::vector<std::string> splitWords(const std::string& s) {
  std::vector<std::string> words;
  std::string w;
  bool inWord = false;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '\'' || c == '"') {
      const size_t end = s.find(c, i + 1);
      if (end == std::string::npos)
        throw std::invalid_argument("--slurm-opt: unclosed " + std::string(1, c) + " in \"" + s + "\"");
      for (size_t k = i + 1; k < end; ++k) {
        if (c == '"' && s[k] == '\\' && k + 1 < end) ++k;
        w += s[k];
      }
      i = end;
      inWord = true;
    } else if (c == '\\' && i + 1 < s.size()) {
      w += s[++i];
      inWord = true;
    } else if (c == ' ' || c == '\t' || c == '\n') {
      if (inWord) words.push_back(w);
      w.clear();
      inWord = false;
    } else {
      w += c;
      inWord = true;
    }
  }
  if (inWord) words.push_back(w);
  return words;
}

/// One word for bash, quoted only when it needs to be.
std::string shellQuote(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                        "0123456789_-+=./:,@%") == std::string::npos)
    return w;
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Writes `text` to `path` through a temporary file renamed over it.
void writeFileAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp." + std::to_string(getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    if (!f.flush()) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

int arrayTasks(int cases, int chunk) { return (cases + chunk - 1) / chunk; }

TaskState stateFromSlurm(const std::string& word) {
  // Slurm's job state codes (squeue(1) "JOB STATE CODES"); sacct writes
  // "CANCELLED by <uid>", of which the first word counts.
  static const std::map<std::string, TaskState> kStates = {
      {"PENDING", TaskState::Pending},       {"REQUEUED", TaskState::Pending},
      {"REQUEUE_HOLD", TaskState::Pending},  {"REQUEUE_FED", TaskState::Pending},
      {"RESV_DEL_HOLD", TaskState::Pending}, {"CONFIGURING", TaskState::Running},
      {"RUNNING", TaskState::Running},       {"COMPLETING", TaskState::Running},
      {"SUSPENDED", TaskState::Running},     {"STOPPED", TaskState::Running},
      {"SIGNALING", TaskState::Running},     {"STAGE_OUT", TaskState::Running},
      {"RESIZING", TaskState::Running},      {"COMPLETED", TaskState::Completed},
      {"FAILED", TaskState::Failed},         {"SPECIAL_EXIT", TaskState::Failed},
      {"TIMEOUT", TaskState::TimedOut},      {"DEADLINE", TaskState::TimedOut},
      {"CANCELLED", TaskState::Cancelled},   {"PREEMPTED", TaskState::Cancelled},
      {"REVOKED", TaskState::Cancelled},     {"NODE_FAIL", TaskState::NodeFail},
      {"BOOT_FAIL", TaskState::NodeFail},    {"OUT_OF_MEMORY", TaskState::OutOfMemory},
  };
  const std::string first = word.substr(0, word.find(' '));
  const auto it = kStates.find(first);
  return it == kStates.end() ? TaskState::Unknown : it->second;
}

/// The task ids of an ArrayTaskId / sacct task field: "3", "2-5", "0-9:2",
/// "1,4-6", each optionally followed by "%K".
std::vector<int> expandTaskIds(std::string field) {
  field = field.substr(0, field.find('%'));
  std::vector<int> ids;
  std::stringstream parts(field);
  std::string part;
  while (std::getline(parts, part, ',')) {
    int first = 0, last = 0, step = 1;
    const auto dash = part.find('-'), colon = part.find(':');
    try {
      first = std::stoi(part);
      last = dash == std::string::npos ? first : std::stoi(part.substr(dash + 1));
      if (colon != std::string::npos) step = std::max(1, std::stoi(part.substr(colon + 1)));
    } catch (const std::exception&) {
      continue;
    }
    for (int t = first; t <= last; t += step) ids.push_back(t);
  }
  return ids;
}

void setExitCode(TaskStatus& s, const std::string& exitField) {
  if (!finished(s.state)) return;
  const auto colon = exitField.find(':');
  try {
    s.exit_code = std::stoi(exitField);
    s.signal = colon == std::string::npos ? 0 : std::stoi(exitField.substr(colon + 1));
  } catch (const std::exception&) {
  }
}

void record(std::map<int, TaskStatus>& states, const std::string& taskField,
            const std::string& stateField, const std::string& exitField) {
  for (int t : expandTaskIds(taskField)) {
    TaskStatus s;
    s.task = t;
    s.slurm_state = stateField.substr(0, stateField.find(' '));
    s.state = stateFromSlurm(stateField);
    setExitCode(s, exitField);
    states[t] = s;
  }
}

/// The controller's records of the array (`scontrol show job --oneliner`):
/// one line per split-off task, one for the pending remainder. False when
/// the controller no longer knows the job; throws when it cannot be reached.
bool controllerStates(const std::string& job_id, std::map<int, TaskStatus>& states) {
  const std::vector<std::string> argv = {"scontrol", "show", "job", "--oneliner", job_id};
  const CommandResult r = runCommand(argv);
  if (r.status != 0) {
    if (r.err.find("Invalid job id") != std::string::npos) return false;
    throw commandFailed(argv, r, "failed: the Slurm controller could not be asked");
  }
  std::stringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) {
    std::map<std::string, std::string> kv;
    std::stringstream words(line);
    std::string w;
    while (words >> w) {
      const auto eq = w.find('=');
      if (eq != std::string::npos) kv.emplace(w.substr(0, eq), w.substr(eq + 1));
    }
    if (kv["ArrayJobId"] != job_id || kv["ArrayTaskId"].empty()) continue;
    record(states, kv["ArrayTaskId"], kv["JobState"], kv["ExitCode"]);
  }
  return true;
}

/// Accounting's records (`sacct`, one line per task's allocation). Nothing
/// when this cluster has no accounting storage.
void accountingStates(const std::string& job_id, std::map<int, TaskStatus>& states) {
  const std::vector<std::string> argv = {"sacct", "--jobs", job_id, "--allocations",
                                         "--noheader", "--parsable2",
                                         "--format=JobID,State,ExitCode"};
  const CommandResult r = runCommand(argv);
  if (r.status != 0) {
    if (r.err.find("accounting storage is disabled") != std::string::npos) return;
    throw commandFailed(argv, r, "failed");
  }
  std::stringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) {
    std::stringstream fields(line);
    std::string id, state, exitCode;
    std::getline(fields, id, '|');
    std::getline(fields, state, '|');
    std::getline(fields, exitCode, '|');
    const auto under = id.find('_');
    if (under == std::string::npos || id.substr(0, under) != job_id) continue;
    std::string tasks = id.substr(under + 1);
    tasks.erase(std::remove_if(tasks.begin(), tasks.end(),
                               [](char c) { return c == '[' || c == ']'; }),
                tasks.end());
    record(states, tasks, state, exitCode);
  }
}

}  // namespace

std::vector<std::string> runCaseCommand(const fs::path& dir) {
  return {fs::read_symlink("/proc/self/exe").string(), "sweep", "run-case",
          fs::absolute(dir).lexically_normal().string()};
}

fs::path writeSlurmScript(const fs::path& dir, int cases, const SlurmOptions& options,
                          const std::vector<std::string>& task_command) {
  if (cases < 1) throw std::invalid_argument("a Slurm sweep needs at least one case, got " + std::to_string(cases));
  if (options.chunk < 1) throw std::invalid_argument("--chunk must be >= 1, got " + std::to_string(options.chunk));
  if (options.max_parallel < 0)
    throw std::invalid_argument("--max-parallel must be >= 0, got " + std::to_string(options.max_parallel));
  if (task_command.empty()) throw std::invalid_argument("the Slurm task command is empty");
  const fs::path slurmDir = fs::absolute(dir).lexically_normal() / "slurm";
  fs::create_directories(slurmDir);
  const int tasks = arrayTasks(cases, options.chunk);
  for (int t : options.tasks)
    if (t < 0 || t >= tasks)
      throw std::invalid_argument("array task " + std::to_string(t) + " is outside 0.." + std::to_string(tasks - 1));
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "#SBATCH --job-name=cddr-sweep\n"
    << "#SBATCH --array=";
  if (options.tasks.empty()) {
    s << "0-" << tasks - 1;
  } else {
    for (std::size_t i = 0; i < options.tasks.size(); ++i) s << (i ? "," : "") << options.tasks[i];
  }
  if (options.max_parallel > 0) s << "%" << options.max_parallel;
  s << "\n#SBATCH --output=" << (slurmDir / "task_%A_%a.out").string() << "\n\n";
  for (const auto& line : options.setup_lines) s << line << "\n";
  if (!options.setup_lines.empty()) s << "\n";
  s << "cases=" << cases << "\n"
    << "chunk=" << options.chunk << "\n"
    << "first=$((SLURM_ARRAY_TASK_ID * chunk))\n"
    << "count=$((cases - first < chunk ? cases - first : chunk))\n\n"
    << "exec";
  for (const auto& w : task_command) s << " " << shellQuote(w);
  s << " --index \"$first\" --count \"$count\"\n";

  const fs::path script = slurmDir / "sweep.sbatch";
  writeFileAtomically(script, s.str());
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
  return script;
}

std::string submitSlurmArray(const fs::path& dir, int cases, const SlurmOptions& options,
                             const std::vector<std::string>& task_command) {
  const fs::path script = writeSlurmScript(dir, cases, options, task_command);
  const fs::path slurmDir = script.parent_path();
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  for (auto& w : splitWords(options.sbatch_options)) argv.push_back(w);
  argv.push_back(script.string());
  std::string commandLine;
  for (const auto& w : argv) commandLine += (commandLine.empty() ? "" : " ") + shellQuote(w);
  writeFileAtomically(slurmDir / "submit_command", commandLine + "\n");

  const CommandResult r = runCommand(argv);
  if (r.status != 0) throw commandFailed(argv, r, "refused the job array");
  // --parsable prints "<job id>[;<cluster>]".
  const std::string out = trimmed(r.out);
  const std::string jobId = out.substr(0, out.find(';'));
  if (jobId.empty() || jobId.find_first_not_of("0123456789") != std::string::npos)
    throw commandFailed(argv, r, "printed no job id (\"" + out + "\")");
  writeFileAtomically(slurmDir / "job_id", jobId + "\n");
  nlohmann::json job = {{"job_id", jobId}, {"tasks", arrayTasks(cases, options.chunk)},
                        {"cases", cases}, {"chunk", options.chunk}};
  if (!options.tasks.empty()) job["array"] = options.tasks;
  writeFileAtomically(slurmDir / "job.json", job.dump(2) + "\n");
  return jobId;
}

const char* taskStateName(TaskState s) {
  switch (s) {
    case TaskState::Pending: return "pending";
    case TaskState::Running: return "running";
    case TaskState::Completed: return "completed";
    case TaskState::Failed: return "failed";
    case TaskState::TimedOut: return "timed_out";
    case TaskState::Cancelled: return "cancelled";
    case TaskState::NodeFail: return "node_fail";
    case TaskState::OutOfMemory: return "out_of_memory";
    case TaskState::Unknown: break;
  }
  return "unknown";
}

bool finished(TaskState s) { return s != TaskState::Pending && s != TaskState::Running; }

std::vector<TaskStatus> slurmTaskStates(const std::string& job_id, int tasks) {
  std::map<int, TaskStatus> states;
  const bool known = controllerStates(job_id, states);
  if (!known || static_cast<int>(states.size()) < tasks) {
    std::map<int, TaskStatus> accounted;
    accountingStates(job_id, accounted);
    for (auto& [t, s] : accounted) states.emplace(t, s);  // the controller's word first
  }
  std::vector<TaskStatus> out(static_cast<size_t>(std::max(tasks, 0)));
  for (int t = 0; t < tasks; ++t) {
    const auto it = states.find(t);
    out[t] = it != states.end() ? it->second : TaskStatus{};
    out[t].task = t;
  }
  return out;
}

bool isSlurmSweep(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(dir / "slurm" / "job.json", ec);
}

SlurmJob loadSlurmJob(const fs::path& dir) {
  const fs::path file = dir / "slurm" / "job.json";
  std::ifstream f(file);
  if (!f) throw SlurmError("no Slurm job recorded: " + file.string() + " is missing (was the sweep submitted with --backend slurm?)");
  try {
    const nlohmann::json job = nlohmann::json::parse(f);
    SlurmJob j;
    j.job_id = job.at("job_id").get<std::string>();
    j.tasks = job.at("tasks").get<int>();
    j.cases = job.at("cases").get<int>();
    j.chunk = job.at("chunk").get<int>();
    if (job.contains("array")) {
      j.array = job.at("array").get<std::vector<int>>();
    } else {
      for (int t = 0; t < j.tasks; ++t) j.array.push_back(t);
    }
    return j;
  } catch (const nlohmann::json::exception& e) {
    throw SlurmError(file.string() + ": " + e.what());
  }
}

std::vector<TaskStatus> slurmTaskStates(const fs::path& dir) {
  const SlurmJob job = loadSlurmJob(dir);
  std::vector<TaskStatus> all = slurmTaskStates(job.job_id, job.tasks);
  if (job.array.size() == static_cast<size_t>(job.tasks)) return all;
  std::vector<TaskStatus> submitted;  // a list given at submission: only its tasks exist
  for (int t : job.array)
    if (t >= 0 && t < job.tasks) submitted.push_back(all[static_cast<size_t>(t)]);
  return submitted;
}

std::string slurmFailureKind(TaskState s) {
  switch (s) {
    case TaskState::Failed: return "task_failed";
    case TaskState::TimedOut: return "timeout";
    case TaskState::Cancelled: return "cancelled";
    case TaskState::NodeFail: return "node_fail";
    case TaskState::OutOfMemory: return "out_of_memory";
    default: return "";
  }
}

int markFailedTasks(sweep::SweepTable& t, const std::vector<TaskStatus>& states, int chunk) {
  if (chunk < 1) throw std::invalid_argument("chunk must be >= 1, got " + std::to_string(chunk));
  std::map<int, TaskState> byTask;
  for (const TaskStatus& s : states) byTask[s.task] = s.state;
  int marked = 0;
  for (sweep::SweepTable::Row& r : t.rows) {
    if (r.status != "missing") continue;
    const auto it = byTask.find(r.index / chunk);
    if (it == byTask.end()) continue;
    const std::string kind = slurmFailureKind(it->second);
    if (kind.empty()) continue;
    r.status = "failed";
    r.failure_kind = kind;
    r.exit_status = -1;  // as the local pool records a case it saw end without an exit status
    --t.missing;
    ++t.failed;
    ++marked;
  }
  return marked;
}

std::vector<TaskStatus> waitForSlurmArray(
    const fs::path& dir, std::chrono::milliseconds poll,
    const std::function<void(const std::vector<TaskStatus>&)>& on_poll) {
  int failures = 0;
  for (;;) {
    std::vector<TaskStatus> states;
    try {
      states = slurmTaskStates(dir);
      failures = 0;
    } catch (const SlurmError& e) {
      // A busy controller may miss one poll; three in a row is an outage.
      if (++failures >= 3)
        throw SlurmError(std::string("Slurm unreachable for 3 polls in a row: ") + e.what());
      std::this_thread::sleep_for(poll);
      continue;
    }
    if (on_poll) on_poll(states);
    if (std::all_of(states.begin(), states.end(), [](const TaskStatus& s) { return finished(s.state); }))
      return states;
    std::this_thread::sleep_for(poll);
  }
}

}  // namespace cddr::runner
