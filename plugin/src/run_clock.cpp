#include "run_clock.hpp"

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

void driveRun(SteppedPlant& plant, const RunClock& clock, const Trajectory* trajectory,
              const SimulationOptions& options, const std::string& name, SimulationResult& result) {
  result.samples.clear();
  if (options.keep_samples) result.samples.reserve(static_cast<size_t>(clock.numSamples()));
  // The row's reference is X_R at the row's own time, not the one the held
  // controller output was computed for (that stays in row.control.ref).
  auto emit = [&](PlantSample row) {
    if (!row.X.allFinite()) throw std::runtime_error("non-finite end-effector position");
    if (trajectory) row.ref = trajectory->at(row.t_s);
    const bool go = options.on_sample ? options.on_sample(row) : true;
    if (options.keep_samples) result.samples.push_back(std::move(row));
    return go;
  };
  try {
    if (!emit(plant.sample())) {
      result.failure = "stopped at t = 0 s";
      return;
    }
    long tick = 1;
    for (long k = 1; k < clock.numSamples(); ++k) {
      double t = clock.sampleTime(k);
      while (tick <= clock.numTicks() && clock.tickTime(tick) <= t + kSameInstant_s) {
        const double tt = clock.tickTime(tick++);
        plant.advanceTo(tt, tt);
        plant.controlTick();
        if (std::abs(tt - t) <= kSameInstant_s) t = tt;  // one instant: sample after the tick
      }
      const double limit = tick <= clock.numTicks() ? clock.tickTime(tick) : clock.duration();
      plant.advanceTo(t, std::max(t, limit));
      if (!emit(plant.sample())) {
        result.failure = "stopped" + atTime(t);
        return;
      }
    }
    result.completed = true;
  } catch (const std::exception& e) {
    result.completed = false;
    result.failure = name + ": " + e.what() + atTime(plant.time());
  }
}

}  // namespace cddr::detail
