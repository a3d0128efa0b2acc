// The timing of a run, written once for both plants: when the controller
// ticks, when output samples are taken, and in which order.
//
//   output samples   t_k = k / sample_hz for k = 0, 1, ... while t_k is before
//                    the end, and always t = duration last (a run is never
//                    shortened by its output rate);
//   control ticks    t_j = j / rate_hz for j = 1, 2, ... up to duration, when
//                    the controller is sampled (rate_hz > 0); the output at
//                    t = 0 is computed before the run starts;
//   order            a tick and a sample at the same instant (within
//                    kSameInstant_s) are one instant: the tick is applied
//                    first and the sample shows its new output.
//
// A plant integrates between these instants. It must not step past the next
// control tick (the held torque changes there), but it may step past an output
// sample and interpolate back to it, so that sampling never changes the physics.
#pragma once

#include "cddr/plant.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace cddr::detail {

/// Two instants closer than this are the same instant, s (round-off of k / f
/// for the rates and durations a scenario can name).
constexpr double kSameInstant_s = 1e-9;

class RunClock {
 public:
  /// rate_hz = 0: continuous control (no ticks).
  RunClock(double duration_s, double sample_hz, double rate_hz)
      : m_duration(duration_s), m_sample_hz(sample_hz), m_rate_hz(rate_hz) {
    if (!(duration_s > 0) || !std::isfinite(duration_s))
      throw std::invalid_argument("simulation: duration = " + std::to_string(duration_s) + " s must be > 0 and finite");
    if (!(sample_hz > 0) || !std::isfinite(sample_hz))
      throw std::invalid_argument("simulation: sample_hz = " + std::to_string(sample_hz) + " must be > 0 and finite");
    if (!(rate_hz >= 0) || !std::isfinite(rate_hz))
      throw std::invalid_argument("simulation: controller rate = " + std::to_string(rate_hz) + " Hz must be >= 0");
    // Regular samples strictly before the end; the end itself is added.
    m_regular = static_cast<long>(std::floor(duration_s * sample_hz * (1 + 1e-15)));
    if (m_regular > 0 && m_regular / sample_hz > duration_s - kSameInstant_s) --m_regular;
    m_ticks = rate_hz > 0 ? static_cast<long>(std::floor(duration_s * rate_hz + 1e-9)) : 0;
    if (m_ticks > 0 && m_ticks / rate_hz > duration_s + kSameInstant_s) --m_ticks;
  }

  double duration() const { return m_duration; }
  bool sampledControl() const { return m_rate_hz > 0; }
  /// Samples in all, t = 0 and t = duration included.
  long numSamples() const { return m_regular + 2; }
  double sampleTime(long k) const { return k <= m_regular ? k / m_sample_hz : m_duration; }
  long numTicks() const { return m_ticks; }
  /// Tick j = 1 .. numTicks(); a tick within kSameInstant_s of the end is
  /// the end itself.
  double tickTime(long j) const {
    const double t = j / m_rate_hz;
    return std::abs(t - m_duration) <= kSameInstant_s ? m_duration : t;
  }

 private:
  double m_duration, m_sample_hz, m_rate_hz;
  long m_regular = 0, m_ticks = 0;
};

/// Thrown by a plant's advanceTo between integrator steps when
/// SimulationOptions::should_stop says so (checkStop); driveRun ends the run
/// "stopped" with a last row at the plant's time.
struct StopRequested {};
inline void checkStop(const SimulationOptions& options) {
  if (options.should_stop && options.should_stop()) throw StopRequested{};
}

/// Counts a plant's integrator steps between two instants of the run and
/// throws std::runtime_error past SimulationOptions::max_steps_per_interval.
class StepBudget {
 public:
  explicit StepBudget(long max_steps) : m_max(max_steps) {}
  /// A new stretch [from, to] begins.
  void start(double from_s, double to_s) {
    m_steps = 0;
    m_from = from_s;
    m_to = to_s;
  }
  /// One more step of the stretch.
  void step() {
    if (m_max > 0 && ++m_steps > m_max)
      throw std::runtime_error("more than " + std::to_string(m_max) + " integrator steps between t = " +
                               std::to_string(m_from) + " s and t = " + std::to_string(m_to) +
                               " s (max_steps_per_interval): the integration is stuck or the state explodes");
  }

 private:
  long m_max, m_steps = 0;
  double m_from = 0, m_to = 0;
};

/// What a plant does between and at the instants of a RunClock.
class SteppedPlant {
 public:
  virtual ~SteppedPlant() = default;
  /// The plant's current time, s (for messages).
  virtual double time() const = 0;
  /// Integrate to t_s. The plant may step beyond t_s (and interpolate back)
  /// but never beyond limit_s >= t_s, the next control tick or the end.
  virtual void advanceTo(double t_s, double limit_s) = 0;
  /// The controller's new output at the current instant, which is exactly a
  /// control tick (advanceTo(tick, tick) was the last call).
  virtual void controlTick() = 0;
  /// The row at the current instant (the last advanceTo's t_s).
  virtual PlantSample sample() = 0;
};

/// Runs `plant` through the instants of `clock`: every tick, every sample, in
/// order. Rows get the reference at their own time from `trajectory` (when
/// given), go to options.on_sample and, with options.keep_samples, into
/// result.samples; then the failure policy of SimulationOptions decides
/// whether the run goes on (`robot`: the anchors' polygon for stop_outside).
/// Exceptions from the plant end the run with failure_kind "integrator" and
/// result.failure = `name`: what().
void driveRun(SteppedPlant& plant, const RunClock& clock, const Robot& robot, const Trajectory* trajectory,
              const SimulationOptions& options, const std::string& name, SimulationResult& result);

}  // namespace cddr::detail
