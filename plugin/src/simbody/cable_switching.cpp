// The complementarity model of a CableSet's rigid cables: the problems at
// an event (resolve: contact positions, the impact, the tensions) and the
// impulses of a time stepper's step; see cddr/simbody/cable_set.hpp and
// README, "The slack model".
#include "cable_set_impl.hpp"

#include "../cable_lcp.hpp"

namespace cddr::simbody {

// ------------------------------------------------------- slack and impacts
// The complementarity model of the rigid cables (README, "The slack model").
// C is the set of cables at their length: taut, or slack with gap
// g_i = L0_i - d_i <= kContactGap_m. With G_C the rows d(d_i)/dt = G_i u and
// A = G_C M^-1 G_C^T (positive definite):
//  1. Contact positions: the cables of C are projected onto their length (a
//     correction below kContactGap_m), so that each slack cable's gap
//     witness starts positive.
//  2. Impact (velocity level), if a cable of C closes, v_i = G_i u >
//     kClosingSpeed_mps: the impulses Lambda solve
//        Lambda >= 0,  s = A Lambda - v >= 0,  Lambda^T s = 0,
//     u+ = u - M^-1 G_C^T Lambda: plastic (a cable that pulls ends at zero
//     closing speed), mass-weighted. A cable that separates (s_i >
//     kClosingSpeed_mps) leaves C.
//     Zeno rule (capture): a cable of C that the impulses would leave
//     separating slower than the capture speed, s_i <= v_c, and that the
//     tensions of step 3 would then hold taut at zero speed, is captured:
//     its s_i = 0 is imposed with the others (Lambda_i of either sign, in a
//     mixed LCP). Without it, such a cable comes back within 2 s_i / d_i''
//     and the impacts accumulate (seen: thousands in a millisecond). The
//     captures change the others' impulses: a cable they leave separating
//     slower than v_c is captured too, until none is (else two cables can
//     see-saw, each impact yanking the other open). A
//     captured cable must carry tension afterwards; one that step 3 makes
//     slack is released and the impact solved again, so a cable that would
//     have separated for good keeps its separation speed.
//     Either way Lambda^T (A Lambda - v) = 0, so the impact never gains
//     energy: KE+ - KE = -Lambda^T v + 1/2 Lambda^T A Lambda
//                      = -1/2 Lambda^T A Lambda <= 0,
//     and beyond the plastic impact the capture removes about the captured
//     cables' separation energy 1/2 s_K^T A_KK^-1 s_K (measured: at most
//     1.12 times it, the others' impulses adjusting), which the plastic
//     re-impact would take.
//  3. Tensions (acceleration level): with a0_i = d_i'' at T = 0,
//        T >= 0,  w = A T - a0 >= 0,  T^T w = 0
//     (w_i = -d_i'', the gap's opening acceleration); unique for positive
//     definite A, solved by block principal pivoting (cable_lcp.hpp). A cable
//     is taut with T_i >= 0 or slack with its gap opening.
// Several cables that change at one instant, slackening and tightening, are
// one problem, never a sequence of handlers. Returns whether it changed s.
bool CableSet::Impl::resolve(State& s) const {
  const int count = n();
  std::vector<bool> before(count);
  for (int i = 0; i < count; ++i) before[i] = taut(s, i);

  system.realize(s, Stage::Position);
  std::vector<int> contact;
  for (int i = 0; i < count; ++i)
    if (before[i] || cables[i].length_m - pathLength(s, i) <= kContactGap_m) contact.push_back(i);
  setEnabled(s, contact);
  projectContacts(s, contact);
  system.realize(s, Stage::Velocity);
  std::vector<double> closing(count, 0.0), impulse(count, 0.0);
  for (int i = 0; i < count; ++i) closing[i] = pathRate(s, i);
  const bool impact = applyImpact(s, contact, impulse);
  setEnabled(s, contact);
  const std::vector<bool> tautAfter = tautSet(s, contact);
  for (int a = 0; a < static_cast<int>(contact.size()); ++a)
    if (!tautAfter[a]) constraints[contact[a]].disable(s);
  system.realize(s, Stage::Acceleration);
  bool changed = impact;
  for (int i = 0; i < count; ++i) {
    const bool after = taut(s, i);
    // A slack cable that takes an impulse tightens; it may then open again
    // at once (a taut and a slack event at the same time).
    const bool tightened = !before[i] && (after || impulse[i] > 0.0);
    if (tightened) {
      updLog(s).push_back(CableEvent{s.getTime(), i, CableEventKind::Taut, std::max(0.0, closing[i])});
      changed = true;
    }
    if ((before[i] || tightened) && !after) {
      updLog(s).push_back(CableEvent{s.getTime(), i, CableEventKind::Slack, 0.0});
      changed = true;
    }
  }
  return changed;
}

// G rows of `set` and the k x k matrix A = G M^-1 G^T (one M^-1 product per
// cable), symmetric to round-off. Needs Stage::Position.
CableSet::Impl::ContactMatrix CableSet::Impl::contactMatrix(const State& s, const std::vector<int>& set) const {
  const int k = static_cast<int>(set.size());
  ContactMatrix m;
  m.G.resize(k);
  m.MinvGt.resize(k);
  for (int a = 0; a < k; ++a) {
    m.G[a] = gRow(s, set[a]);
    matter.multiplyByMInv(s, m.G[a], m.MinvGt[a]);
  }
  m.A.resize(k, k);
  for (int a = 0; a < k; ++a)
    for (int c = 0; c < k; ++c) m.A(a, c) = dotProduct(m.G[a], m.MinvGt[c]);
  m.A = 0.5 * (m.A + m.A.transpose()).eval();
  return m;
}

// Exactly the cables of `on` enabled.
void CableSet::Impl::setEnabled(State& s, const std::vector<int>& on) const {
  for (int i = 0; i < n(); ++i) {
    const bool wanted = std::find(on.begin(), on.end(), i) != on.end();
    if (wanted && !taut(s, i)) constraints[i].enable(s);
    if (!wanted && taut(s, i)) constraints[i].disable(s);
  }
}

// Step 1 above: the enabled constraints are those of `contact`.
void CableSet::Impl::projectContacts(State& s, const std::vector<int>& contact) const {
  system.realize(s, Stage::Position);
  bool off = false;
  for (int i : contact) off = off || std::abs(cables[i].length_m - pathLength(s, i)) > kProjectionTolerance_m;
  if (!off) return;
  system.projectQ(s, kProjectionTolerance_m);
  system.realize(s, Stage::Position);
}

// Step 2 above, at a state realized through Velocity. `contact` loses the
// cables that separate; impulse[i] gets Lambda_i, N s. Returns whether
// there was an impact (u changed).
bool CableSet::Impl::applyImpact(State& s, std::vector<int>& contact, std::vector<double>& impulse) const {
  const int k = static_cast<int>(contact.size());
  Eigen::VectorXd v(k);
  bool closes = false;
  for (int a = 0; a < k; ++a) {
    v[a] = pathRate(s, contact[a]);
    closes = closes || v[a] > kClosingSpeed_mps;
  }
  if (!closes) {
    // No impact: a cable opening faster than the velocity tolerance is
    // leaving its length.
    std::vector<int> staying;
    for (int a = 0; a < k; ++a)
      if (v[a] >= -kClosingSpeed_mps) staying.push_back(contact[a]);
    contact.swap(staying);
    return false;
  }
  const ContactMatrix m = contactMatrix(s, contact);
  const SimTK::Vector u0 = s.getU();
  std::vector<bool> guess(k), captured(k, false);
  for (int a = 0; a < k; ++a) guess[a] = v[a] > 0;
  detail::CableLcpResult lcp = detail::solveCableLcp(m.A, v, kRoundoffImpulse_Ns, kClosingSpeed_mps, {}, guess);
  for (int a = 0; a < k; ++a)
    captured[a] = lcp.w[a] > kClosingSpeed_mps && lcp.w[a] <= options.capture_speed_mps;
  // Impose the impulses of `lcp`; `stays[a]`: cable a is still at its length.
  std::vector<bool> stays(k);
  auto apply = [&]() {
    SimTK::Vector u = u0;
    for (int a = 0; a < k; ++a) {
      impulse[contact[a]] = lcp.T[a];
      if (lcp.T[a] != 0.0) u -= lcp.T[a] * m.MinvGt[a];
      stays[a] = captured[a] || lcp.w[a] <= kClosingSpeed_mps;
    }
    s.updU() = u;
    system.realize(s, Stage::Velocity);
  };
  // A captured cable's s = 0 changes the others' impulses, and may leave
  // another cable separating slowly: it is captured too, until none is
  // (a cable released below is not captured again).
  std::vector<bool> released(k, false);
  auto captureSlow = [&]() {
    bool more = false;
    for (int a = 0; a < k; ++a)
      if (!captured[a] && !released[a] && lcp.w[a] > kClosingSpeed_mps && lcp.w[a] <= options.capture_speed_mps)
        captured[a] = true, more = true;
    return more;
  };
  for (int round = 0; round <= k; ++round) {
    if (std::find(captured.begin(), captured.end(), true) != captured.end())
      for (int grow = 0; grow <= k; ++grow) {
        lcp = detail::solveCableLcp(m.A, v, kRoundoffImpulse_Ns, kClosingSpeed_mps, {}, lcp.taut, captured);
        if (!captureSlow()) break;
      }
    apply();
    if (std::find(captured.begin(), captured.end(), true) == captured.end()) break;
    // A captured cable must carry tension at zero speed (step 3), or it is
    // released with its separation speed.
    std::vector<int> at;
    for (int a = 0; a < k; ++a)
      if (stays[a]) at.push_back(contact[a]);
    setEnabled(s, at);
    const std::vector<bool> holds = tautSet(s, at);
    bool anyReleased = false;
    for (size_t b = 0; b < at.size(); ++b) {
      const auto a = static_cast<size_t>(std::find(contact.begin(), contact.end(), at[b]) - contact.begin());
      if (captured[a] && !holds[b]) captured[a] = false, released[a] = true, anyReleased = true;
    }
    if (!anyReleased) break;
    lcp = detail::solveCableLcp(m.A, v, kRoundoffImpulse_Ns, kClosingSpeed_mps, {}, guess);
    for (int a = 0; a < k; ++a) captured[a] = captured[a] && lcp.w[a] > kClosingSpeed_mps;
  }
  std::vector<int> staying;
  for (int a = 0; a < k; ++a)
    if (stays[a]) staying.push_back(contact[a]);
  contact.swap(staying);
  return true;
}

// Step 3 above: which cables of `contact` (enabled on entry; left so) are
// taut. Leaves s realized through Stage::Acceleration with every contact
// cable disabled.
std::vector<bool> CableSet::Impl::tautSet(State& s, const std::vector<int>& contact) const {
  const int k = static_cast<int>(contact.size());
  if (k == 0) return {};
  for (int i : contact) constraints[i].disable(s);
  system.realize(s, Stage::Acceleration);
  Eigen::VectorXd a0(k);
  for (int a = 0; a < k; ++a) a0[a] = pathAcceleration(s, contact[a]);
  const ContactMatrix m = contactMatrix(s, contact);
  const detail::CableLcpResult lcp = detail::solveCableLcp(m.A, a0, kRoundoffTension_N, kOpeningAccel_mps2);
  // lcp.solved is false only if pivoting did not terminate, which Murty's
  // rule excludes for a positive definite A; the set it ends with is used.
  for (int i : contact) constraints[i].enable(s);
  return lcp.taut;
}

// ------------------------------------------------------------- time stepping
// The impulses of one step of h (Stewart and Trinkle's velocity-level
// complementarity step, with Anitescu and Potra's linearized gap): at the
// step's start q (Stage::Position), with `u` the end velocity that the
// applied forces alone give, the impulses P >= 0 satisfy, for every rigid
// cable,
//     w = g / h - G (u - M^-1 G^T P) >= 0,   P >= 0,   P^T w = 0,
// with g_i = L0_i - d_i(q) the gap: a cable ends the step no longer than
// L0 to first order, pulls only if it is then at its length, and never
// pushes. A cable that arrives closing is stopped plastically (its impulse
// is the impact), and drift below its length is pulled back within the
// step. The problem is over the cables that could bind: those the free
// velocity would close (w_i <= 0), then any that the others' impulses
// close, until none does. `u` becomes u - M^-1 G^T P. Returns P, N s.
std::vector<double> CableSet::Impl::stepImpulses(const State& s, SimTK::Vector& u, double h) const {
  const int count = n();
  std::vector<double> P(count, 0.0);
  std::vector<double> g(count);
  std::vector<SimTK::Vector> G(count);
  for (int i = 0; i < count; ++i) {
    g[i] = cables[i].length_m - pathLength(s, i);
    G[i] = gRow(s, i);
  }
  auto opening = [&](int i, const SimTK::Vector& v) { return g[i] / h - dotProduct(G[i], v); };
  std::vector<int> set;
  for (int i = 0; i < count; ++i)
    if (opening(i, u) <= 0) set.push_back(i);
  const SimTK::Vector uFree = u;
  for (int round = 0; round <= count && !set.empty(); ++round) {
    const int k = static_cast<int>(set.size());
    const ContactMatrix m = contactMatrix(s, set);
    Eigen::VectorXd b(k);
    for (int a = 0; a < k; ++a) b[a] = -opening(set[a], uFree);
    const detail::CableLcpResult lcp = detail::solveCableLcp(m.A, b, kRoundoffImpulse_Ns, kClosingSpeed_mps);
    u = uFree;
    std::fill(P.begin(), P.end(), 0.0);
    for (int a = 0; a < k; ++a)
      if (lcp.T[a] > 0) {
        P[set[a]] = lcp.T[a];
        u -= lcp.T[a] * m.MinvGt[a];
      }
    bool grown = false;
    for (int i = 0; i < count; ++i)
      if (std::find(set.begin(), set.end(), i) == set.end() && opening(i, u) < -kClosingSpeed_mps) {
        set.push_back(i);
        grown = true;
      }
    if (!grown) break;
  }
  return P;
}

// The step's tensions T (N, >= 0) into `s` (getTension, isSlack), and the
// cables that began or stopped pulling logged at time t, a tightening with
// its closing speed before the step (`closing`, m/s; empty: log nothing).
void CableSet::Impl::recordStep(State& s, const std::vector<double>& T, const std::vector<double>& closing,
                                double t) const {
  std::vector<double>& now =
      SimTK::Value<std::vector<double>>::updDowncast(forces.updDiscreteVariable(s, stepIndex)).upd();
  for (int i = 0; i < n(); ++i) {
    const bool was = now[i] > 0, is = T[i] > 0;
    if (closing.empty()) continue;  // no events: the start's tensions
    if (is && !was) updLog(s).push_back(CableEvent{t, i, CableEventKind::Taut, std::max(0.0, closing[i])});
    if (was && !is) updLog(s).push_back(CableEvent{t, i, CableEventKind::Slack, 0.0});
  }
  now = T;
}

// G row of cable i over all mobilities (dd_i/dt = G_i u): J_p^T u_i for the
// station's Jacobian J_p, plus r_i on its pulley's mobility.
SimTK::Vector CableSet::Impl::gRow(const State& s, int i) const {
  SimTK::Vector g(s.getNU(), 0.0);
  matter.multiplyByStationJacobianTranspose(s, cables[i].body.getMobilizedBodyIndex(), cables[i].station_B,
                                            span(s, i).u, g);
  g[cables[i].pulley.getFirstUIndex(s)] += cables[i].radius_m;
  return g;
}

bool CableSet::Impl::inconsistent(const State& s) const {
  system.realize(s, Stage::Acceleration);
  for (int i = 0; i < n(); ++i) {
    if (taut(s, i)) {
      if (rigidTension(s, i) < -kRoundoffTension_N) return true;
    } else if (cables[i].length_m - pathLength(s, i) <= kContactGap_m &&
               (pathRate(s, i) > kClosingSpeed_mps || pathAcceleration(s, i) > kOpeningAccel_mps2)) {
      return true;
    }
  }
  return false;
}

}  // namespace cddr::simbody
