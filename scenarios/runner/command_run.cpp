// `cddr run`: load a scenario, simulate it (streaming the outputs), write
// the run folder, render it.
#include "commands.hpp"
#include "console.hpp"
#include "render_module.hpp"
#include "run.hpp"
#include "scenario_keys.hpp"

#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace cddr::cli {

/// `cddr run`: load, simulate (streaming the outputs), summarise, render.
int runScenarioCommand(RunArgs a) {
  // A signal from here on stops the run and keeps what it has: in every
  // phase (loading, pre-flight, integration) it is asked for often enough
  // to end the run at once.
  installStopHandlers();
  const auto stopRequested = [] { return stopSignal() != 0; };
  scenario::Model model;
  scenario::setLoadInterrupt(stopRequested);
  try {
    model = scenario::load(a.file, a.overrides);
  } catch (const scenario::LoadInterrupted& e) {
    // Nothing ran and no folder was claimed yet: nothing is written.
    std::cerr << "cddr: interrupted by " << signalName(stopSignal()) << " while loading " << a.file
              << " (nothing was run or written): " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "cddr: " << e.what() << "\n";
    return 2;
  }
  const scenario::Scenario& s = model.scenario;
  for (const std::string& note : s.notes) std::cerr << "cddr: note: " << note << "\n";
  std::string& outDir = a.out_dir;
  if (outDir.empty() && !a.out_given) outDir = "out/" + s.name;
  const double csvBytes = runner::estimatedCsvBytes(s);
  if (csvBytes > 1e9)
    std::fprintf(stderr,
                 "cddr: warning: timeseries.csv will take about %.1f GB (%.0f s at %g samples/s); "
                 "lower %s to shrink it\n",
                 csvBytes / 1e9, s.simulation.duration_s, s.simulation.sample_hz,
                 scenario::keys::output::sample_hz.c_str());

  // The output folder is claimed (runner::OutputFolder: refused when it is
  // not ours, locked, the earlier run's listed outputs removed) before
  // anything is simulated, so an unusable --out loses no work.
  std::unique_ptr<runner::RunWriter> writer;
  try {
    writer = std::make_unique<runner::RunWriter>(outDir, s, a.force);
  } catch (const std::exception& e) {
    std::cerr << "cddr: " << e.what() << "\n";
    return 2;
  }

  Progress progress(s.name, s.simulation.duration_s, a.quiet, a.progress_every);
  const bool tty = progress.terminal();
  // The pre-flight check of the reference, before anything is simulated
  // (a signal ends it, and the run then stops at its first row).
  PreflightReport pre;
  try {
    pre = runner::preflightScenario(model, stopRequested);
  } catch (const std::exception& e) {
    std::cerr << "cddr: " << a.file << ": cannot set up the run: " << e.what() << "\n";
    return 2;
  }
  if (a.strict_preflight && !pre.ok()) {
    printPreflight(pre, "cddr: ", " (--strict-preflight)");
    return 2;
  }
  printPreflight(pre, "cddr: warning: ", "; the run goes on (--strict-preflight stops it)");

  runner::RunOutput out;
  runner::RunOptions options;
  options.preflight = &pre;
  options.on_sample = [&progress](const PlantSample& row) {
    progress.at(row.t_s);
    return stopSignal() == 0;
  };
  options.writer = writer.get();
  options.should_stop = stopRequested;
  try {
    out = runner::runScenario(model, options);
  } catch (const std::invalid_argument& e) {
    std::cerr << "cddr: " << a.file << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cddr: " << a.file << ": cannot set up the run: " << e.what() << "\n";
    return 2;
  }
  const bool interrupted = stopSignal() != 0;
  if (interrupted && !out.summary.completed) {
    const int sig = stopSignal();
    char buf[96];
    std::snprintf(buf, sizeof buf, "interrupted by %s at t = %.6g s", signalName(sig), out.summary.failure_time_s);
    out.summary.failure = buf;
    out.summary.failure_kind = "interrupted";
  }
  progress.clear();
  try {
    writer->finish(out);
  } catch (const std::exception& e) {
    std::cerr << "cddr: cannot write outputs to " << outDir << ": " << e.what() << "\n";
    return 1;
  }
  const auto& m = out.summary;
  std::printf("%s (%s plant): peak error %.2f mm at t = %.3f s, rms %.2f mm, final %.2f mm\n", s.name.c_str(),
              m.plant.c_str(), 1e3 * m.peak_error_m, m.t_peak_s, 1e3 * m.rms_error_m,
              1e3 * m.final_error_m);
  if (s.robot.platform)
    std::printf("  orientation: peak error %.3f deg, rms %.3f deg, final %.3f deg\n", m.peak_error_theta_rad * 180 / M_PI,
                m.rms_error_theta_rad * 180 / M_PI, m.final_error_theta_rad * 180 / M_PI);
  std::printf("  tensions %.2f .. %.2f N, torques %.3f .. %.3f N m, slack events %d (%.1f ms), allocator failures %d\n",
              m.min_tension_N, m.max_tension_N, m.min_torque_Nm, m.max_torque_Nm, m.slack_events,
              1e3 * m.slack_time_s, m.allocator_failures);
  if (m.preflight == "ok") std::printf("  pre-flight ok\n");
  else if (!m.preflight.empty()) std::printf("  pre-flight failed: %s\n", m.preflight_failure.c_str());
  if (m.saturated_samples > 0 || m.limited_samples > 0)
    std::printf("  motor torque at a limit in %d samples; acceleration cut back by the limits in %d samples "
                "(up to %.3g m/s^2)\n",
                m.saturated_samples, m.limited_samples, m.max_acceleration_shortfall_mps2);
  if (m.max_outside_m > 0)
    std::fprintf(stderr,
                 "cddr: warning: the end effector left the anchors' polygon: %.3f s outside, up to %.2f mm beyond "
                 "an edge (outside_time_s, max_outside_m in summary.json)\n",
                 m.outside_time_s, 1e3 * m.max_outside_m);
  std::printf("  wall time %.3f s (%.1fx real time)\n", m.wall_time_s, m.realtime_factor);
  std::printf("  results in %s/ (timeseries.csv, summary.json, scenario.yaml)\n", outDir.c_str());
  // An interrupted run writes its data but does not start rendering.
  if (!a.no_render && !interrupted && out.summary.end_time_s > 0) {
    cddr::render::RenderOptions ro;
    ro.video = !a.no_video;
    ro.keep_frames = a.keep_frames;
    // Called at every frame and stage: a stop signal ends the rendering
    // there (the simulation's outputs stand).
    ro.progress = [tty](const std::string& stage, double f) {
      if (stopSignal() != 0) throw std::runtime_error(std::string("interrupted by ") + signalName(stopSignal()));
      if (tty) std::fprintf(stderr, "\r  rendering %s: %3.0f %%", stage.c_str(), 100 * f);
    };
    try {
      const auto r = runner::renderModule().render_run(outDir, ro);
      if (tty) std::fprintf(stderr, "\r%60s\r", "");
      if (!r.video_path.empty())
        std::printf("  video %s (%d frames, %.2f s to render)\n", r.video_path.c_str(), r.frames_written,
                    r.video_seconds_wall);
      if (!r.report_path.empty()) std::printf("  report %s (plots in %s/plots/)\n", r.report_path.c_str(), outDir.c_str());
    } catch (const std::exception& e) {
      if (stopSignal() != 0) {
        // A video cut short is no video: it goes (it is this run's own).
        std::error_code ec;
        std::filesystem::remove(std::filesystem::path(outDir) / runfiles::kVideo, ec);
        std::cerr << "\ncddr: rendering " << e.what() << "; the run's outputs are in " << outDir << "/\n";
        out.summary.rendering = e.what();
        try {
          runner::writeSummary(outDir, out);
          writer->folder().seal();
        } catch (const std::exception& w) {
          std::cerr << "cddr: cannot record the interruption in " << outDir << "/summary.json: " << w.what() << "\n";
        }
        return 1;
      }
      std::cerr << "\ncddr: rendering failed: " << e.what() << "\n";
      out.summary.rendering = std::string("failed: ") + e.what();
      try {
        runner::writeSummary(outDir, out);
      } catch (const std::exception& w) {
        std::cerr << "cddr: cannot record the rendering failure in " << outDir << "/summary.json: " << w.what() << "\n";
      }
      if (m.completed) return 3;
    }
  }
  try {
    writer->folder().seal();  // what rendering wrote, in the manifest
  } catch (const std::exception& e) {
    std::cerr << "cddr: " << e.what() << "\n";
  }
  if (!m.completed) {
    // "outputs up to" is the last row's time (the CSV's last t_s), which may
    // lie before the failure's.
    std::fprintf(stderr, "cddr: run failed (%s): %s; outputs up to t = %.6g s (the last row) are in %s/\n",
                 m.failure_kind.c_str(), m.failure.c_str(), m.end_time_s, outDir.c_str());
    return 1;
  }
  return 0;
}

Subcommand addRun(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* run = app.add_subcommand("run", "Run a scenario file and write its results");
  run->add_option("scenario", args->file, "Scenario YAML file")->required();
  auto* out = run->add_option("--out,-o", args->out_dir,
                              "Output folder (default: out/<scenario name>); a non-empty folder must hold an earlier "
                              "run's outputs (its " + runfiles::kRunManifest + ")");
  run->add_flag("--force", args->force,
                "Write into a non-empty folder that holds no earlier run's outputs (none of its files is removed)");
  run->add_option("--set", args->overrides, "Override a scenario value, e.g. --set " + scenario::keys::controller::kp + "=1000")
      ->allow_extra_args(false);
  run->add_flag("--quiet,-q", args->quiet, "No progress line");
  run->add_option("--progress-every", args->progress_every,
                  "Seconds of wall time between progress lines (default 0.1 on a terminal, else 5)")
      ->check(nonNegativeNumber());
  run->add_flag("--frames", args->keep_frames, "Also keep the video frames as PNG files in DIR/frames/");
  run->add_flag("--no-video", args->no_video, "Do not write DIR/video.mp4 (plots and report still made)");
  run->add_flag("--no-render", args->no_render, "Only the time series and summary: no video, plots or report");
  run->add_flag("--strict-preflight", args->strict_preflight,
                "A failing pre-flight check of the reference is an input error (exit 2) instead of a warning");
  return {run, [args, out] {
            args->out_given = out->count() > 0;
            return runScenarioCommand(*args);
          }};
}

}  // namespace cddr::cli
