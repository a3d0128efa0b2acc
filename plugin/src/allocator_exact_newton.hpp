// The exact allocator's fast path (allocator_exact.cpp, path 1):
// semismooth Newton ascent on the dual g(nu), for rank S = R.
//
// At nu the free set F = {i : T_min < a_i < T_max} fixes the piece of g; its
// maximiser is the Newton point nu_N = H_F^{-1} (W - S_B T_B) with
// H_F = S_F S_F^T. If the clamp pattern at nu_N agrees with F (to
// round-off), nu_N satisfies the KKT conditions and T is recomputed from
// that active set:
//     T_B = bounds,  T_F = S_F^T nu_N = S_F^T H_F^{-1} (W - S_B T_B).
// Otherwise an exact line search (g is piecewise quadratic along a line, so
// the maximiser along d is found by walking its breakpoints) moves nu
// towards nu_N; g increases strictly, so the iteration cannot cycle. A
// direction along which g grows without bound certifies that W is not
// reachable (d.W > max_{T in box} d.S T), i.e. the problem is infeasible.
// H_F is R x R, solved by SymmetricSolve (allocator_exact_solves.hpp) with
// the relative rank test lambda_min > kRankRelTol lambda_max. No heap
// allocation happens here for n <= kMaxFixedCables.
//
// Internal to the plugin; included by allocator_exact.cpp only (templated on
// the storage capacity MaxN and the row count R).
#pragma once

#include "allocator_exact_problem.hpp"
#include "allocator_exact_solves.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace cddr::detail::exact {

/// Newton iterations before handing over to the enumeration. The fast path
/// needs 1-3 on the paper's problems; failing to converge only costs time.
constexpr int kMaxNewtonIterations = 40;
/// Regularisation of a singular piece Hessian H_F (fewer than R independent
/// free cables): the step is (H_F + kRegularisation S S^T)^{-1} grad g.
constexpr double kRegularisation = 1e-3;

enum class NewtonOutcome { Converged, CertifiedInfeasible, NotConverged };

/// Exact line search: the maximiser alpha >= 0 of g(nu + alpha d). With
/// a = S^T nu and c = S^T d,
///     phi'(alpha) = d.W - sum_i c_i clamp(a_i + alpha c_i)
/// is continuous, piecewise linear and non-increasing; its root is found by
/// walking the breakpoints. Sets `unbounded` when phi' stays positive for
/// ever (certificate of infeasibility). Independent of the row count: only
/// a and c enter.
template <int MaxN, int R>
double exactLineSearch(const Problem<R>& p, const WorkVec<MaxN>& a, const WorkVec<MaxN>& c,
                       double dW, double certificate_tol, bool& unbounded) {
  const int n = p.n();
  unbounded = false;
  auto phiPrime = [&](double alpha) {
    double v = dW;
    for (int i = 0; i < n; ++i) v -= c[i] * p.clamp(i, a[i] + alpha * c[i]);
    return v;
  };
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, twice<MaxN>(), 1> breaks(2 * n);
  int m = 0;
  for (int i = 0; i < n; ++i) {
    if (c[i] == 0) continue;
    const double to_min = (p.lo(i) - a[i]) / c[i];
    if (to_min > 0) breaks[m++] = to_min;
    if (p.hasHi(i)) {
      const double to_max = (p.hi(i) - a[i]) / c[i];
      if (to_max > 0) breaks[m++] = to_max;
    }
  }
  std::sort(breaks.data(), breaks.data() + m);

  double prev = 0, f_prev = phiPrime(0);
  if (!(f_prev > 0)) return 0;  // not an ascent direction (round-off)
  for (int k = 0; k < m; ++k) {
    const double f = phiPrime(breaks[k]);
    if (f <= 0) return prev + f_prev * (breaks[k] - prev) / (f_prev - f);  // linear piece
    prev = breaks[k];
    f_prev = f;
  }
  // Beyond the last breakpoint only cables with c_i > 0 and no upper bound
  // are still free; phi' falls with slope -sum c_i^2 over them.
  double slope = 0;
  for (int i = 0; i < n; ++i)
    if (c[i] > 0 && !p.hasHi(i)) slope -= c[i] * c[i];
  if (slope < 0) return prev + f_prev / -slope;
  // phi' constant: g grows without bound iff d.W > max_{T in box} d.S T.
  unbounded = f_prev > certificate_tol;
  return prev;
}

/// Semismooth Newton ascent on the dual; see the comment at the top. On
/// Converged, T holds the exact tensions of the identified active set.
template <int MaxN, int R>
NewtonOutcome newtonDual(const Problem<R>& p, Eigen::VectorXd& T, int& iterations) {
  const int n = p.n();
  const auto& S = p.S;
  iterations = 0;

  MatR<R> G = MatR<R>::Zero();  // S S^T
  for (int i = 0; i < n; ++i) G.noalias() += S.col(i) * S.col(i).transpose();
  const SymmetricSolve<R> G_solve(G);
  if (!G_solve.invertible()) return NewtonOutcome::NotConverged;  // rank S < R

  // Start from the unconstrained least-norm solution T = S^T (S S^T)^{-1} W.
  VecR<R> nu = G_solve.solve(p.W);
  WorkVec<MaxN> a(n), c(n);
  Eigen::Matrix<signed char, Eigen::Dynamic, 1, 0, MaxN, 1> side(n);

  for (iterations = 1; iterations <= kMaxNewtonIterations; ++iterations) {
    // Active set at nu and the quadratic piece of g it selects.
    VecR<R> b = p.W;  // W - S_B T_B
    MatR<R> H = MatR<R>::Zero();
    for (int i = 0; i < n; ++i) {
      a[i] = S.col(i).dot(nu);
      if (a[i] <= p.lo(i)) {
        side[i] = static_cast<signed char>(Side::Lower);
        b -= p.lo(i) * S.col(i);
      } else if (a[i] >= p.hi(i)) {
        side[i] = static_cast<signed char>(Side::Upper);
        b -= p.hi(i) * S.col(i);
      } else {
        side[i] = static_cast<signed char>(Side::Free);
        H.noalias() += S.col(i) * S.col(i).transpose();
      }
    }

    VecR<R> d;
    const SymmetricSolve<R> H_solve(H);
    if (H_solve.invertible()) {
      // Newton point = maximiser of this piece. Accept it if its own clamp
      // pattern is the same active set (to round-off): then it satisfies
      // stationarity, complementarity with the right multiplier signs, and
      // S T = W.
      const VecR<R> nu_newton = H_solve.solve(b);
      bool consistent = true;
      for (int i = 0; i < n && consistent; ++i) {
        const double an = S.col(i).dot(nu_newton);
        const double tol = kRoundoffRelTol * p.boundScale(i, nu_newton);
        switch (static_cast<Side>(side[i])) {
          case Side::Lower: consistent = an <= p.lo(i) + tol; break;
          case Side::Upper: consistent = an >= p.hi(i) - tol; break;
          case Side::Free:
            consistent = an >= p.lo(i) - tol && (!p.hasHi(i) || an <= p.hi(i) + tol);
            break;
        }
      }
      if (consistent) {
        for (int i = 0; i < n; ++i) {
          switch (static_cast<Side>(side[i])) {
            case Side::Lower: T[i] = p.lo(i); break;
            case Side::Upper: T[i] = p.hi(i); break;
            case Side::Free: T[i] = p.clamp(i, S.col(i).dot(nu_newton)); break;  // clip round-off
          }
        }
        const double residual = (S * T - p.W).norm();
        if (residual <= kFeasibleRelTol * p.wrenchScale(T)) return NewtonOutcome::Converged;
        return NewtonOutcome::NotConverged;  // H_F too ill-conditioned: enumerate
      }
      d = nu_newton - nu;
    } else {
      // Fewer than R independent free cables: regularised step.
      for (int i = 0; i < n; ++i) T[i] = p.clamp(i, a[i]);
      const VecR<R> grad = p.W - S * T;  // = W - S clamp(S^T nu)
      if (grad.norm() <= kFeasibleRelTol * p.wrenchScale(T)) return NewtonOutcome::Converged;
      d = SymmetricSolve<R>(H + kRegularisation * G).solve(grad);
    }

    // Exact line search along d (g strictly increases: no cycling).
    for (int i = 0; i < n; ++i) c[i] = S.col(i).dot(d);
    double bound_scale = p.W.norm();
    for (int i = 0; i < n; ++i)
      bound_scale += S.col(i).norm() * (std::abs(p.lo(i)) + (p.hasHi(i) ? std::abs(p.hi(i)) : 0.0));
    const double certificate_tol = kVerifyRelTol * d.norm() * bound_scale;
    bool unbounded = false;
    const double alpha = exactLineSearch<MaxN>(p, a, c, d.dot(p.W), certificate_tol, unbounded);
    if (unbounded) return NewtonOutcome::CertifiedInfeasible;
    if (!(alpha > 0) || !std::isfinite(alpha)) return NewtonOutcome::NotConverged;
    nu += alpha * d;
  }
  iterations = kMaxNewtonIterations;
  return NewtonOutcome::NotConverged;
}

}  // namespace cddr::detail::exact
