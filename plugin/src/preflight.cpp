// The pre-flight check; see cddr/preflight.hpp.
#include "cddr/preflight.hpp"

#include "format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cddr {
namespace {

/// Adds the failing stretch [a, b] (s) to `stretches`, kept in time order:
/// one that starts within one step (and a half, for the end sample) of the
/// last one's end extends it.
void addStretch(std::vector<std::pair<double, double>>& stretches, double a, double b, double step) {
  if (!stretches.empty() && a - stretches.back().second <= 1.5 * step)
    stretches.back().second = std::max(stretches.back().second, b);
  else
    stretches.emplace_back(a, b);
}

void record(PreflightCondition& c, bool failed, double t, const Vec2& X, double step) {
  if (!failed) return;
  ++c.failed_samples;
  if (std::isnan(c.first_failure_s)) {
    c.first_failure_s = t;
    c.first_failure_point = X;
  }
  addStretch(c.intervals, t, t, step);
}

}  // namespace

const PreflightCondition* PreflightReport::firstFailure() const {
  const PreflightCondition* first = nullptr;
  for (const PreflightCondition* c : {&inside, &wrench, &torque})
    if (c->failed_samples > 0 && (!first || c->first_failure_s < first->first_failure_s)) first = c;
  return first;
}

std::vector<std::pair<double, double>> PreflightReport::failingStretches() const {
  std::vector<std::pair<double, double>> all;
  for (const PreflightCondition* c : {&inside, &wrench, &torque})
    all.insert(all.end(), c->intervals.begin(), c->intervals.end());
  std::sort(all.begin(), all.end());
  std::vector<std::pair<double, double>> merged;
  for (const auto& [a, b] : all) addStretch(merged, a, b, step_s);
  return merged;
}

void visitReference(const Trajectory& trajectory, double duration_s, double step_s, double max_move_m,
                    const std::function<bool(double, const Reference&)>& visit) {
  if (!(duration_s > 0) || !std::isfinite(duration_s))
    throw std::invalid_argument("reference samples: duration = " + detail::formatValue(duration_s) + " s must be > 0");
  if (!(step_s > 0) || !std::isfinite(step_s))
    throw std::invalid_argument("reference samples: step = " + detail::formatValue(step_s) + " s must be > 0");
  if (!(max_move_m > 0))
    throw std::invalid_argument("reference samples: max move = " + detail::formatValue(max_move_m) + " m must be > 0");
  constexpr int kMaxBetween = 1000;
  const long regular = static_cast<long>(std::floor(duration_s / step_s * (1 + 1e-12)));
  bool first = true;
  double tLast = 0;
  Reference last;
  for (long k = 0; k <= regular + 1; ++k) {
    double t = k * step_s;
    if (k == regular + 1) {
      if (duration_s - regular * step_s <= 1e-12) break;  // the end is already a sample
      t = duration_s;
    }
    const Reference ref = trajectory.at(t);
    if (!first && std::isfinite(max_move_m)) {
      const double moved = (ref.X - last.X).norm();
      if (moved > max_move_m) {
        const int between = static_cast<int>(std::min<double>(kMaxBetween, std::ceil(moved / max_move_m) - 1));
        for (int j = 1; j <= between; ++j) {
          const double tj = tLast + (t - tLast) * j / (between + 1);
          if (!visit(tj, trajectory.at(tj))) return;
        }
      }
    }
    if (!visit(t, ref)) return;
    first = false;
    tLast = t;
    last = ref;
  }
}

PreflightReport preflight(const CartesianController& controller, double duration_s, double step_s,
                          const std::function<bool()>& should_stop) {
  if (!(duration_s > 0) || !std::isfinite(duration_s))
    throw std::invalid_argument("preflight: duration = " + detail::formatValue(duration_s) + " s must be > 0");
  if (!(step_s > 0) || !std::isfinite(step_s))
    throw std::invalid_argument("preflight: step = " + detail::formatValue(step_s) + " s must be > 0");
  // Ideal encoders (no noise or quantisation, the true rates): the check
  // is of the reference, not of a sensor. (b) without the torque limits,
  // (c) with them. Feasibility is a property of the allocation problem, not
  // of its solver: the exact solver answers it (Ipopt solves the same QP,
  // at ~60x the cost per sample: 9.5 s against 0.14 s for a 100 s run).
  ControllerParams p = controller.params();
  p.encoder_counts_per_rev = 0;
  p.encoder_noise_rad = 0;
  p.rate_measurement = RateMeasurement::Exact;
  const std::shared_ptr<const TensionAllocator> exact = makeExactAllocator(controller.allocator().limits());
  const auto ideal = controller.withParams(p, exact);
  PreflightReport report;
  report.step_s = step_s;
  report.torque.checked = std::isfinite(p.tau_min_Nm) || std::isfinite(p.tau_max_Nm);
  p.tau_min_Nm = -std::numeric_limits<double>::infinity();
  p.tau_max_Nm = std::numeric_limits<double>::infinity();
  const auto unlimited = controller.withParams(p, exact);
  const Robot& robot = ideal->robot();
  const bool dynamic = p.allocation == Allocation::Dynamic;
  visitReference(ideal->trajectory(), duration_s, step_s, std::numeric_limits<double>::infinity(),
                 [&](double t, const Reference& ref) {
    if (should_stop && should_stop()) {
      report.interrupted = true;
      return false;
    }
    ++report.samples;
    const bool outside = !robot.isInside(ref.X);
    bool wrench = false, torque = false;
    if (!outside) {
      // Eq. (7) and (8): the pulley angles and rates of the reference state
      // (a platform's reference pose q_R = X_R, theta_R).
      const VecQ q = robot.pose(ref.X, ref.theta);
      const VecN beta = robot.pulleyAngles(q);
      const VecN betad = robot.dBetadq(q) * robot.dofVector(ref.Xd, ref.thetad);
      wrench = unlimited->compute(t, beta, betad).status != AllocationStatus::Optimal;
      if (report.torque.checked) {
        const ControlOutput out = ideal->compute(t, beta, betad);
        // Static: a clipped torque. Dynamic: the limits are constraints of
        // the allocation, and failing means the law's acceleration is not
        // delivered (beyond the least-squares round-off, m/s^2).
        torque = dynamic ? out.acceleration_shortfall_mps2 > 1e-9 || out.status != AllocationStatus::Optimal
                         : out.saturated;
      }
    }
    record(report.inside, outside, t, ref.X, step_s);
    record(report.wrench, wrench, t, ref.X, step_s);
    record(report.torque, torque, t, ref.X, step_s);
    if (outside || wrench || torque) ++report.failed_samples;
    return true;
  });
  return report;
}

}  // namespace cddr
