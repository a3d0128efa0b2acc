// The program's subcommands (build/cddr), one file each: command_run.cpp,
// command_check.cpp (check and report), command_workspace.cpp,
// command_sweep.cpp; cli.cpp parses the command line and runs the one
// given. Exit status: 0 done; 1 a run failed part-way (its outputs up to
// the failure are written); 2 the input was rejected (a scenario, the
// arguments, an unusable --out), before anything ran; 3 a run completed but
// rendering failed (summary.json says so under `rendering`).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace cddr::cli {

/// A subcommand of the program: its CLI11 app, and what it does when parsed.
struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

/// `cddr run`'s options.
struct RunArgs {
  std::string file, out_dir;
  std::vector<std::string> overrides;
  bool quiet = false;
  double progress_every = -1;  ///< s; < 0: 0.1 on a terminal, else 5
  bool keep_frames = false, no_video = false, no_render = false;
  bool strict_preflight = false;
  bool force = false;      ///< --force: write beside a non-empty folder's files (runner::OutputFolder)
  bool out_given = false;  ///< --out was given (an empty one is refused, not replaced by out/<name>)
};

/// `cddr run`: load, simulate (streaming the outputs), summarise, render.
/// A sweep's worker runs each case through it, in its own process.
int runScenarioCommand(RunArgs a);

Subcommand addRun(CLI::App& app);
Subcommand addCheck(CLI::App& app);
Subcommand addReport(CLI::App& app);
Subcommand addWorkspace(CLI::App& app);
/// `cddr sweep` and its subcommands run-case, collect and status, the
/// nested ones first (the first one parsed is the one run).
std::vector<Subcommand> addSweep(CLI::App& app);

/// Checks of a numeric option, as CLI11's NonNegativeNumber and
/// PositiveNumber but with short messages ("--index: -1 must be >= 0";
/// CLI11's print the range's upper end, 1.8e308, in all its digits).
const CLI::Validator& nonNegativeNumber();
const CLI::Validator& positiveNumber();

/// The whole program: parses the command line and runs the subcommand
/// given; returns the exit status (bad arguments: 2; --help: 0).
int main(int argc, char** argv);

}  // namespace cddr::cli
