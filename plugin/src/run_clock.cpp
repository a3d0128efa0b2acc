#include "run_clock.hpp"

#include <cmath>
#include <cstdio>
#include <exception>
#include <utility>

namespace cddr::detail {
namespace {

std::string atTime(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, " at t = %.9g s", t);
  return buf;
}

}  // namespace

namespace {

bool finiteRow(const PlantSample& row) {
  return row.X.allFinite() && row.Xd.allFinite() && row.tension_N.allFinite() && row.beta_rad.allFinite() &&
         row.betad_radps.allFinite() && row.control.tau_Nm.allFinite() && row.control.tension_cmd_N.allFinite() &&
         row.control.F_V.allFinite();
}

}  // namespace

void driveRun(SteppedPlant& plant, const RunClock& clock, const Robot& robot, const Trajectory* trajectory,
              const SimulationOptions& options, const std::string& name, SimulationResult& result) {
  result.samples.clear();
  if (options.keep_samples) result.samples.reserve(static_cast<size_t>(clock.numSamples()));
  int notOptimal = 0;
  double notOptimalSince = 0;
  auto fail = [&](const char* kind, const std::string& why, double t) {
    result.completed = false;
    result.failure_kind = kind;
    result.failure = why + atTime(t);
    result.failure_time_s = t;
    return false;
  };
  // One row: the reference at its own time (the held controller output keeps
  // its own in row.control.ref), recorded, then the failure policy.
  auto emit = [&](PlantSample row) {
    if (trajectory) row.ref = trajectory->at(row.t_s);
    const bool go = options.on_sample ? options.on_sample(row) : true;
    const double t = row.t_s;
    const bool finite = finiteRow(row);
    const AllocationStatus status = row.control.status;
    const PoseStatus estimate = row.control.estimate;
    const double inside = options.stop_outside ? insideDistance(robot.params().anchors_m, row.X) : 0.0;
    const Vec2 X = row.X;
    if (options.keep_samples) result.samples.push_back(std::move(row));
    if (!finite) return fail("non_finite", "non-finite value (NaN or infinity) in the state or the commands", t);
    if (estimate != PoseStatus::Ok)
      return fail("forward_kinematics",
                  std::string("the controller's forward kinematics ") +
                      (estimate == PoseStatus::Singular
                           ? "found a singular pose (the cable lengths do not determine it: not unique)"
                           : "did not converge from its seed") +
                      "; its pose estimate would be wrong",
                  t);
    if (status != AllocationStatus::Optimal) {
      if (notOptimal++ == 0) notOptimalSince = t;
      if (options.max_consecutive_allocator_failures > 0 && notOptimal > options.max_consecutive_allocator_failures)
        return fail("allocator_infeasible",
                    "tension allocation not Optimal (" + toString(status) + ") for " + std::to_string(notOptimal) +
                        " consecutive samples since t = " + std::to_string(notOptimalSince) + " s; stopped",
                    t);
    } else {
      notOptimal = 0;
    }
    if (options.stop_outside && inside < 0) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "the end effector left the anchors' polygon (X = (%.4g, %.4g) m, %.3g mm beyond an edge)", X.x(),
                    X.y(), -1e3 * inside);
      return fail("left_workspace", buf, t);
    }
    if (!go) return fail("stopped", "stopped by the caller", t);
    return true;
  };
  double lastRow = 0;
  try {
    if (!emit(plant.sample())) return;
    long tick = 1;
    for (long k = 1; k < clock.numSamples(); ++k) {
      double t = clock.sampleTime(k);
      while (tick <= clock.numTicks() && clock.tickTime(tick) <= t + kSameInstant_s) {
        const double tt = clock.tickTime(tick++);
        checkStop(options);
        plant.advanceTo(tt, tt);
        plant.controlTick();
        if (std::abs(tt - t) <= kSameInstant_s) t = tt;  // one instant: sample after the tick
      }
      const double limit = tick <= clock.numTicks() ? clock.tickTime(tick) : clock.duration();
      checkStop(options);
      plant.advanceTo(t, std::max(t, limit));
      lastRow = t;
      if (!emit(plant.sample())) return;
    }
    result.completed = true;
  } catch (const StopRequested&) {
    // The last step reached, as a last row (off the grid) when it lies past
    // the last sample; then the run is "stopped" there.
    const double t = plant.time();
    const bool pastLastRow = t > lastRow + kSameInstant_s;
    try {
      if (pastLastRow) emit(plant.sample());
    } catch (const std::exception&) {
    }
    fail("stopped", "stopped by the caller", pastLastRow ? t : lastRow);
  } catch (const std::exception& e) {
    // The last state the plant reached, as a last row when it lies past the
    // last sample (a failure between samples), so that the outputs and the
    // summary's times reach it.
    const std::string why = name + ": " + e.what();
    const double t = plant.time();
    try {
      if (std::isfinite(t) && t > lastRow + kSameInstant_s) emit(plant.sample());
    } catch (const std::exception&) {
    } catch (const StopRequested&) {
    }
    fail("integrator", why, t);
  }
}

}  // namespace cddr::detail
