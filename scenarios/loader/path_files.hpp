// Path files a scenario can name (trajectory.file): a CSV of t, x, y
// samples, and a G-code program (a small subset). Both are read whole;
// every problem is a std::runtime_error naming the file, the line (1-based)
// and what is wrong, so that a scenario that loads has a usable path.
#pragma once

#include <cddr/paths.hpp>

#include <string>
#include <vector>

namespace cddr::scenario {

/// t (s), x, y (m) rows. Blank lines and lines starting with '#' are
/// skipped; a first row that is not numeric is a header ("t,x,y" or
/// "t_s,x_m,y_m"). At least 2 rows, strictly increasing t starting at 0,
/// finite values, exactly 3 comma-separated fields per row.
struct SampledPath {
  std::vector<double> t_s;
  std::vector<Vec2> points_m;
  std::vector<int> lines;  ///< the file's line (1-based) of each row
};
SampledPath readPathCsv(const std::string& path);
SampledPath parsePathCsv(const std::string& text, const std::string& origin);

/// The G-code subset: G0 (rapid move, at the path's max speed), G1 (line,
/// at the feed rate F), G2 / G3 (clockwise / counter-clockwise arc in the XY
/// plane, centre offset I J from the start, as G-code has it), F (feed rate
/// in units per minute), G90 / G91 (absolute / relative X Y), G20 / G21
/// (inches / millimetres, the default), N (line numbers) and comments in
/// parentheses or after ';'. M2 / M30 end the program. Every other word is
/// an error naming the line. The program starts at its origin (0, 0);
/// `offset_m` is where that origin is in the robot's frame. Z moves are
/// rejected (a planar robot). Zero-length moves are skipped.
/// `lines` (when given) gets the program's line (1-based) of each segment.
std::vector<PathSegment> readGcode(const std::string& path, const Vec2& offset_m, std::vector<int>* lines = nullptr);

/// How many path files (CSV or G-code) this process has read: a loaded
/// model reads each of its files once (test_runner holds a run to it).
long pathFileReads();
std::vector<PathSegment> parseGcode(const std::string& text, const std::string& origin, const Vec2& offset_m,
                                    std::vector<int>* lines = nullptr);

}  // namespace cddr::scenario
