// The exact allocator's candidate active sets (allocator_exact.cpp, paths 2
// and 4): the clamp patterns of every face of the arrangement of the bound
// lines (2 rows) or planes (3 rows) s_i.nu = T_min_i, s_i.nu = T_max_i in
// nu-space.
//
// Whatever the case, the answer is T* = clamp(S^T nu*) for some nu* (also
// for infeasible W, see "Infeasible wrenches" in allocator_exact.cpp), so its
// active set is the clamp pattern of the face of this arrangement that holds
// nu*; the pattern is constant on each face, so it suffices to meet every
// face once.
//
// 2 rows: the faces are the vertices, the edges and the 2-D cells of the
// arrangement of lines in the nu-plane. All O(n^2) of them are met: every
// vertex, the edges between consecutive vertices of each line (and beyond
// the extreme ones, or the whole line if nothing crosses it), and the cells
// on both sides of each edge.
//
// 3 rows, rank S = 3: the faces are vertices, edges, 2-faces and 3-cells.
// Since the normals s_i span R^3, the closure of every face contains a
// vertex (a face's closure is a polyhedron whose lineality space is
// {d : s_i.d = 0 for all i} = {0}, so it has a vertex, and that is where
// three planes with independent normals meet); and the faces whose closure
// holds a vertex q are, near q, the faces of the central arrangement of the
// planes through q (planes not through q keep q's side). At every vertex
// (every three planes of different cables with |det| above kParallelRelTol;
// Cramer's rule) those local faces are listed exactly:
//   * q itself;
//   * the rays +-(s_a x s_b) along the crossing of two planes through q;
//   * within each plane through q, the sectors between consecutive rays
//     (sorted by angle; the bisector is inside the sector, also when two
//     rays are opposite and the sector is a half-plane);
//   * the cones on either side (+-s_a) of each sector: every cone has a
//     sector on its boundary.
// A plane through q gets the side of the sample direction d (or, for the
// cones, of d then +-s_a, a lexicographic perturbation, so no epsilon step
// is taken); "through q" and "parallel to d" are decided to kOnLineRelTol
// and kParallelRelTol, so coincidences (more than three planes through a
// vertex, planes through a common line) are handled as such. For generic
// input each vertex gives 27 distinct patterns; all are sorted and
// de-duplicated. With m <= 2n planes there are O(m^3) vertices, so this
// costs O(n^4) (allocator_exact_enumeration.cpp gives the times). Patterns
// are collected as integer codes (2 bits a cable, up to 32 cables) and
// de-duplicated per vertex first.
#include "allocator_exact_arrangement.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace cddr::detail::exact {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Tolerance for "the point lies on the line (plane) s_i.nu = bound" when
/// enumerating the faces of the arrangement.
constexpr double kOnLineRelTol = 1e-11;
/// Two ray directions of the 3-row local arrangement closer than this angle
/// are the same ray (the crossing line of two pairs of planes through one
/// line of the arrangement).
constexpr double kSameRayRad = 1e-9;

/// Clamp pattern of the point nu; `on[i]` records whether nu lies on the
/// line s_i.nu = T_min (1) or s_i.nu = T_max (2), within kOnLineRelTol.
template <int R>
void classify(const Problem<R>& p, const std::common_type_t<VecR<R>>& nu, Pattern& pattern,
              std::vector<signed char>& on) {  // nu not deduced: expressions convert
  const int n = p.n();
  pattern.assign(n, 'L');
  on.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    const double a = p.S.col(i).dot(nu);
    const double tol = kOnLineRelTol * p.boundScale(i, nu);
    if (std::abs(a - p.lo(i)) <= tol) {
      pattern[i] = 'L';
      on[i] = 1;
    } else if (p.hasHi(i) && std::abs(a - p.hi(i)) <= tol) {
      pattern[i] = 'U';
      on[i] = 2;
    } else if (a < p.lo(i)) {
      pattern[i] = 'L';
    } else if (a > p.hi(i)) {
      pattern[i] = 'U';
    } else {
      pattern[i] = 'F';
    }
  }
}


/// Sign of s.d for a unit (or zero) d, 0 when s is orthogonal to d to
/// round-off; s_norm = |s|.
int directionSign(const Vec3& s, double s_norm, const Vec3& d) {
  const double v = s.dot(d);
  if (std::abs(v) <= kParallelRelTol * s_norm) return 0;
  return v > 0 ? 1 : -1;
}


/// The patterns of the 3-row enumeration while they are collected: up to 32
/// cables as integer codes (2 bits per cable: 0 'L', 1 'F', 2 'U'), which
/// sort and de-duplicate ~10x faster than strings; beyond that as strings.
class PatternSet {
 public:
  explicit PatternSet(int n) : m_n(n) {}
  static constexpr int kMaxCoded = 32;
  void add(const Pattern& pattern) {
    if (m_n > kMaxCoded) {
      m_strings.push_back(pattern);
      return;
    }
    std::uint64_t code = 0;
    for (int i = 0; i < m_n; ++i)
      code |= static_cast<std::uint64_t>(pattern[i] == 'L' ? 0 : (pattern[i] == 'F' ? 1 : 2)) << (2 * i);
    m_codes.push_back(code);
  }
  /// A pattern already coded as above (n <= 32).
  void addCode(std::uint64_t code) { m_codes.push_back(code); }
  bool coded() const { return m_n <= kMaxCoded; }
  std::vector<Pattern> distinct() {
    std::vector<Pattern> patterns;
    if (!coded()) {
      std::sort(m_strings.begin(), m_strings.end());
      m_strings.erase(std::unique(m_strings.begin(), m_strings.end()), m_strings.end());
      return std::move(m_strings);
    }
    std::sort(m_codes.begin(), m_codes.end());
    m_codes.erase(std::unique(m_codes.begin(), m_codes.end()), m_codes.end());
    patterns.reserve(m_codes.size());
    for (const std::uint64_t code : m_codes) {
      Pattern pattern(m_n, 'L');
      for (int i = 0; i < m_n; ++i) pattern[i] = "LFU"[(code >> (2 * i)) & 3];
      patterns.push_back(std::move(pattern));
    }
    return patterns;
  }

 private:
  int m_n;
  std::vector<std::uint64_t> m_codes;
  std::vector<Pattern> m_strings;
};


}  // namespace

/// 2 rows: every clamp pattern of a face of the arrangement of the lines
/// s_i.nu = T_min and s_i.nu = T_max (zero columns have no line; their
/// cable is always at T_min, which is what clamp(0) gives).
std::vector<Pattern> arrangementPatterns(const Problem<2>& p) {
  struct Line {
    int cable;
    double bound;   // N
    signed char which;  // 1 = T_min, 2 = T_max
    Vec2 s;
    Vec2 point;     // closest point to the origin
    Vec2 along;     // unit direction of the line
  };
  std::vector<Line> lines;
  for (int i = 0; i < p.n(); ++i) {
    const Vec2 s = p.S.col(i);
    const double s2 = s.squaredNorm();
    if (s2 == 0) continue;
    const Vec2 along = Vec2(-s.y(), s.x()) / std::sqrt(s2);
    lines.push_back({i, p.lo(i), 1, s, p.lo(i) * s / s2, along});
    if (p.hasHi(i)) lines.push_back({i, p.hi(i), 2, s, p.hi(i) * s / s2, along});
  }

  std::vector<Pattern> patterns;
  Pattern pattern;
  std::vector<signed char> on;
  classify(p, Vec2::Zero(), pattern, on);  // covers "no lines at all"
  patterns.push_back(pattern);

  // Vertices, and where they sit along each line.
  std::vector<std::vector<double>> stops(lines.size());
  for (size_t j = 0; j < lines.size(); ++j) {
    for (size_t k = j + 1; k < lines.size(); ++k) {
      const Vec2& sj = lines[j].s;
      const Vec2& sk = lines[k].s;
      const double cross = sj.x() * sk.y() - sj.y() * sk.x();
      if (std::abs(cross) <= kParallelRelTol * sj.norm() * sk.norm()) continue;
      const Vec2 v((lines[j].bound * sk.y() - lines[k].bound * sj.y()) / cross,
                   (sj.x() * lines[k].bound - sk.x() * lines[j].bound) / cross);
      classify(p, v, pattern, on);
      pattern[lines[j].cable] = lines[j].which == 1 ? 'L' : 'U';
      pattern[lines[k].cable] = lines[k].which == 1 ? 'L' : 'U';
      patterns.push_back(pattern);
      stops[j].push_back(lines[j].along.dot(v));
      stops[k].push_back(lines[k].along.dot(v));
    }
  }

  // Edges: between consecutive vertices, beyond the extreme ones, or the
  // whole line if nothing crosses it; each with the cells on both sides.
  std::vector<double> samples;
  for (size_t k = 0; k < lines.size(); ++k) {
    auto& t = stops[k];
    std::sort(t.begin(), t.end());
    samples.clear();
    if (t.empty()) {
      samples.push_back(0.0);
    } else {
      double reach = std::max({t.back() - t.front(), std::abs(t.front()), std::abs(t.back()),
                               lines[k].point.norm()});
      if (!(reach > 0)) reach = 1.0;
      samples.push_back(t.front() - reach);
      for (size_t q = 0; q + 1 < t.size(); ++q) samples.push_back(0.5 * (t[q] + t[q + 1]));
      samples.push_back(t.back() + reach);
    }
    const Line& line = lines[k];
    const Vec2 normal = line.s.normalized();
    for (double tk : samples) {
      classify(p, line.point + tk * line.along, pattern, on);
      pattern[line.cable] = line.which == 1 ? 'L' : 'U';
      on[line.cable] = line.which;
      patterns.push_back(pattern);
      for (double side : {+1.0, -1.0}) {
        Pattern cell = pattern;
        for (int i = 0; i < p.n(); ++i) {
          if (on[i] == 0) continue;
          const double rate = side * p.S.col(i).dot(normal);  // d a_i / d(step)
          if (on[i] == 1 && rate > 0) cell[i] = 'F';
          if (on[i] == 2 && rate < 0) cell[i] = 'F';
        }
        patterns.push_back(cell);
      }
    }
  }
  std::sort(patterns.begin(), patterns.end());
  patterns.erase(std::unique(patterns.begin(), patterns.end()), patterns.end());
  return patterns;
}


/// 3 rows, rank S = 3: every clamp pattern of a face of the arrangement of
/// the planes s_i.nu = lower_i, s_i.nu = upper_i in R^3, found from the
/// local arrangement at each vertex (see the comment at the top). The cable
/// of a zero column has no plane and is at its lower bound, as clamp(0)
/// gives.
std::vector<Pattern> arrangementPatterns(const Problem<3>& p) {
  const int n = p.n();
  struct Plane {
    int cable;
    double bound;  // N
    bool upper;    // the plane s_i.nu = upper_i (else lower_i)
  };
  std::vector<Plane> planes;
  std::vector<double> norms(n);  // |s_i|
  for (int i = 0; i < n; ++i) {
    norms[i] = p.S.col(i).norm();
    if (norms[i] == 0) continue;
    planes.push_back({i, p.lo(i), false});
    // lower == upper (a fixed cable): one plane; the states below then
    // give 'L' on it and below, 'U' above, both T_i = lower_i.
    if (p.hasHi(i) && p.hi(i) != p.lo(i)) planes.push_back({i, p.hi(i), true});
  }

  PatternSet patterns(n);
  Pattern pattern;
  std::vector<signed char> on;
  classify(p, Vec3::Zero(), pattern, on);  // a witness if there were no vertex
  patterns.add(pattern);

  // Per vertex q: where each cable's a_i = s_i.q sits against its bounds
  // (-1 below, 0 on the plane to kOnLineRelTol, +1 above), the cables whose
  // planes pass through q, and the ray directions of their local arrangement.
  std::vector<signed char> lower_state(n), upper_state(n);
  std::vector<int> through;
  std::vector<Vec3> rays;
  std::vector<double> angles;
  Pattern base;
  std::uint64_t base_code = 0;
  // Local patterns already emitted at this vertex (codes over the cables
  // through q, base 3), when there are at most 5 of them: most repeat.
  std::array<bool, 243> seen{};
  // The pattern of the face that leaves q in direction d1 (then d2, for the
  // cones beside a 2-face): a cable through q takes the side of the first
  // of d1, d2 that is not parallel to its plane (none: it stays on it).
  auto emit = [&](const Vec3& d1, const Vec3& d2) {
    int local = 0;
    std::uint64_t code = base_code;
    if (!patterns.coded()) pattern = base;
    for (size_t t = 0; t < through.size(); ++t) {
      const int i = through[t];
      const Vec3 s = p.S.col(i);
      int delta = directionSign(s, norms[i], d1);
      if (delta == 0) delta = directionSign(s, norms[i], d2);
      const int lower = lower_state[i] == 0 ? delta : lower_state[i];
      const int upper = upper_state[i] == 0 ? delta : upper_state[i];
      const int side = lower <= 0 ? 0 : (upper >= 0 ? 2 : 1);  // 'L', 'U', 'F'
      local = 3 * local + side;
      code |= static_cast<std::uint64_t>(side) << (2 * i);
      if (!patterns.coded()) pattern[i] = "LFU"[side];
    }
    if (through.size() <= 5) {
      if (seen[local]) return;
      seen[local] = true;
    }
    if (patterns.coded()) patterns.addCode(code);
    else patterns.add(pattern);
  };

  const size_t m = planes.size();
  for (size_t j = 0; j < m; ++j) {
    for (size_t k = j + 1; k < m; ++k) {
      if (planes[k].cable == planes[j].cable) continue;  // parallel
      for (size_t l = k + 1; l < m; ++l) {
        if (planes[l].cable == planes[j].cable || planes[l].cable == planes[k].cable) continue;
        const int cj = planes[j].cable, ck = planes[k].cable, cl = planes[l].cable;
        const Vec3 sj = p.S.col(cj), sk = p.S.col(ck), sl = p.S.col(cl);
        const Vec3 skl = sk.cross(sl);
        const double det = sj.dot(skl);
        if (std::abs(det) <= kParallelRelTol * norms[cj] * norms[ck] * norms[cl]) continue;
        // The vertex: s_j.q = b_j, s_k.q = b_k, s_l.q = b_l (Cramer's rule).
        const Vec3 q = (planes[j].bound * skl + planes[k].bound * sl.cross(sj) +
                        planes[l].bound * sj.cross(sk)) / det;
        const double q_norm = q.norm();

        for (int i = 0; i < n; ++i) {
          const double a = p.S.col(i).dot(q);
          const double tol = kOnLineRelTol * (norms[i] * q_norm + std::abs(p.lo(i)) +
                                              (p.hasHi(i) ? std::abs(p.hi(i)) : 0.0));  // boundScale
          lower_state[i] = std::abs(a - p.lo(i)) <= tol ? 0 : (a < p.lo(i) ? -1 : 1);
          upper_state[i] = !p.hasHi(i) ? -1 : (std::abs(a - p.hi(i)) <= tol ? 0 : (a < p.hi(i) ? -1 : 1));
        }
        for (const size_t e : {j, k, l}) {  // the defining planes, whatever round-off says
          const int c = planes[e].cable;
          (planes[e].upper ? upper_state : lower_state)[c] = 0;
          if (!planes[e].upper && p.hi(c) == p.lo(c)) upper_state[c] = 0;
        }
        through.clear();
        base_code = 0;
        if (!patterns.coded()) base.assign(n, 'L');
        for (int i = 0; i < n; ++i) {
          if ((lower_state[i] == 0 || upper_state[i] == 0) && norms[i] > 0) {
            through.push_back(i);
            continue;
          }
          const int side = lower_state[i] <= 0 ? 0 : (upper_state[i] >= 0 ? 2 : 1);
          base_code |= static_cast<std::uint64_t>(side) << (2 * i);
          if (!patterns.coded()) base[i] = "LFU"[side];
        }
        seen.fill(false);

        // The local arrangement of the planes through q is central: its
        // faces are q itself, the rays along the intersections of two
        // planes, the sectors between consecutive rays within one plane,
        // and the cones on either side of each sector.
        emit(Vec3::Zero(), Vec3::Zero());
        rays.clear();
        for (size_t x = 0; x < through.size(); ++x) {
          for (size_t y = x + 1; y < through.size(); ++y) {
            const Vec3 c = p.S.col(through[x]).cross(p.S.col(through[y]));
            const double c_norm = c.norm();
            if (c_norm <= kParallelRelTol * norms[through[x]] * norms[through[y]]) continue;
            rays.push_back(c / c_norm);
            rays.push_back(-rays.back());
          }
        }
        for (const Vec3& r : rays) emit(r, Vec3::Zero());
        for (int i : through) {
          const Vec3 normal = p.S.col(i) / norms[i];
          angles.clear();
          Vec3 u = Vec3::Zero(), v = Vec3::Zero();
          for (const Vec3& r : rays) {
            if (directionSign(normal, 1.0, r) != 0) continue;  // not in this plane
            if (u.squaredNorm() == 0) {
              u = r;
              v = normal.cross(u);
            }
            angles.push_back(std::atan2(r.dot(v), r.dot(u)));
          }
          if (angles.empty()) continue;  // no other plane crosses it here
          std::sort(angles.begin(), angles.end());
          angles.push_back(angles.front() + 2 * kPi);
          for (size_t e = 0; e + 1 < angles.size(); ++e) {
            if (!(angles[e + 1] - angles[e] > kSameRayRad)) continue;  // the same ray twice
            const double mid = 0.5 * (angles[e] + angles[e + 1]);
            const Vec3 in_sector = std::cos(mid) * u + std::sin(mid) * v;
            emit(in_sector, Vec3::Zero());
            emit(in_sector, normal);
            emit(in_sector, -normal);
          }
        }
      }
    }
  }
  return patterns.distinct();
}


}  // namespace cddr::detail::exact
