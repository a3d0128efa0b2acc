// Where a cable leaves its pulley: at the pulley's centre (the paper's model,
// eq. 7: the cable runs from the fixed point A_i) or tangentially off a drum
// of radius r (the pulley itself), at a tangent point E that moves with the
// attachment point P. Plane geometry in frame {0}; Eigen only.
//
// Tangent exit, seen from +z (x to the right, y up):
//
//        wrap = Ccw                          wrap = Cw
//                 P                          P
//                 |                          |
//                 | u                      u |
//          .---.  |                          |  .---.
//        /       \|                          |/       \  drum of
//       |    C    E   the cable leaves       E    C    | radius r
//        \       /^   the drum at E          ^\       /
//          `---'  |                          | `---'
//          the cable comes up the right      the cable comes up the left
//          side: counter-clockwise           side: clockwise
//
// The wrap is the sense in which the cable runs round the drum, seen from +z,
// when it is followed from the drum onto the free span: Ccw means that at E
// the cable's direction u is the counter-clockwise tangent of the drum,
// u = z x n with n = (E - C) / r, so ((E - C) x (P - E)) . z > 0; Cw is the
// mirror image, u = -z x n.
//
// With D = P - C, d = |D|, sigma = +1 (Ccw) or -1 (Cw):
//   free length   l = |P - E| = sqrt(d^2 - r^2)              (right angle at E)
//   direction     u = (P - E) / l = (l D + sigma r z x D) / d^2
//                   = D / d turned by sigma asin(r / d)
//   tangent point E = C + r n,  n = (r D - sigma l z x D) / d^2
//   wrapped angle phi = 3 pi / 2 + sigma psi - alpha, rad, where
//                 psi   = angle from the reference direction w to D, in [-pi, pi]
//                 alpha = acos(r / d), the angle at C between D and E - C
//   path length   L = l + r phi
// phi is the angle, in the wrap sense, from the fixed point
// Q = C + r (w turned by sigma pi / 2) of the drum to E (going more than a
// turn when E has passed Q again): L is the length of cable from Q, round the
// drum, to P. phi lies in (0, 5 pi / 2) and is continuous in P everywhere but
// across the cut, the ray from C opposite w, where it jumps by 2 pi. Point w into the workspace: for a drum at a vertex
// of the convex base polygon the workspace is seen from C within an angle
// below pi that contains w, so it never meets the cut. The zero reference
// (the default) means towards the origin of frame {0}, the centroid of the
// base polygon: w = -C / |C|.
//
// dL/dP = u^T. The tangent point moves along the drum's tangent at E, which
// is +-u: in the wrap sense, a change dphi moves it by dE = r dphi u. Then
//   |P + dP - E - dE| = l + u . (dP - dE) + O(|dP|^2) = l + u . dP - r dphi,
// so dL = d(l) + r dphi = u . dP: what the arc gains as E moves on, the free
// span loses.
// (The same follows from the formulas: dl/dP = D / l, dpsi/dP = (z x D) / d^2,
// dalpha/dP = r D / (d^2 l), and D / l - r^2 D / (d^2 l) = l D / d^2.)
// du/dt = (I - u u^T) dP/dt / l. From l u = P - E, with dE/dt = e u for
// some e (E moves along u): dl/dt u + l du/dt = dP/dt - e u, and du/dt is
// perpendicular to u (|u| = 1), so l du/dt is the part of dP/dt across u.
// Hence d2L/dt2 = u . d2P/dt2 + (|dP/dt|^2 - (u . dP/dt)^2) / l, the same form
// as for the centre exit with l in place of |P - A|.
//
// Centre exit: E = C, l = L = |P - C|, u = (P - C) / l, phi = 0 (the radius,
// wrap and reference are not used); the formulas above hold with r = 0.
//
// In cddr's robot, with a tangent exit cable i's length is L_i(P_i) and its
// direction u_i comes from E_i instead of A_i: the structure matrix
// S = [-u_1 ... -u_n] and every Jacobian keep their form (dL_i/dX = u_i^T).
//
// The pulley's rotation beta (right-handed about its pin axis) takes up
// r beta on top of L (cddr/simbody/cable_set.hpp). The wrap picks only the
// geometry of the free span. On the hardware, winding the cable in turns the
// drum counter-clockwise seen from +z for Cw and clockwise for Ccw: Cw
// matches a pin axis +z (positive beta winds in), Ccw a pin axis -z.
#pragma once

#include "cddr/geometry.hpp"  // Vec2

namespace cddr {

enum class Exit {
  Center,  ///< the cable leaves at the pulley's centre C (the paper's A_i)
  Tangent  ///< the cable leaves tangentially off the drum of radius r
};

/// Sense in which the cable runs round the drum, seen from +z, followed from
/// the drum onto the free span (see the picture above).
enum class Wrap {
  Cw,  ///< clockwise: ((E - C) x u) . z = -r
  Ccw  ///< counter-clockwise: ((E - C) x u) . z = +r
};

/// Where one cable leaves its pulley.
struct CableExit {
  Exit exit = Exit::Center;
  Vec2 centre_m = Vec2::Zero();     ///< drum (pulley) centre C, m
  double radius_m = 0.05;           ///< drum radius r > 0, m (Tangent only)
  Wrap wrap = Wrap::Cw;             ///< Tangent only; Cw matches a pin axis +z (see above)
  /// Reference direction w of the wrapped angle (any length > 0; Tangent
  /// only): phi jumps by 2 pi on the ray from C opposite it. Zero: towards
  /// the origin of frame {0}, w = -C.
  Vec2 reference = Vec2::Zero();
};

/// The cable's geometry for one attachment point P.
struct ExitGeometry {
  Vec2 E_m;        ///< where the cable leaves the pulley (C for the centre exit), m
  double l_m;      ///< free length |P - E| > 0, m
  Vec2 u;          ///< unit vector (P - E) / l, from the pulley to P
  double phi_rad;  ///< wrapped angle from the drum's fixed point Q to E, in (0, 5 pi / 2); 0 for the centre exit
  double L_m;      ///< path length l + r phi, m; dL/dP = u^T
};

/// E, l, u, phi and L for the attachment point P (m). Throws
/// std::invalid_argument, with the values, when P is inside or on the drum
/// (|P - C| <= r; centre exit: P = C), the radius is not finite and > 0, or
/// the reference is zero with C at the origin (tangent exit).
ExitGeometry exitGeometry(const CableExit& exit, const Vec2& P_m);

/// du/dt = (I - u u^T) dP/dt / l, 1/s, for P moving at dP/dt (m/s).
Vec2 exitDirectionRate(const ExitGeometry& g, const Vec2& Pdot_mps);

}  // namespace cddr
