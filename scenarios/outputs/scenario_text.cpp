#include "scenario_text.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace cddr::scenario::text {

std::string formatNumber(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  if (v == std::floor(v) && std::fabs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f.0", v);
    return buf;
  }
  // the shortest %g-style text that reads back to exactly v (locale-independent)
  for (int precision = 1; precision <= 17; ++precision) {
    auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision);
    double back = 0;
    std::from_chars(buf, r.ptr, back);
    if (back == v || precision == 17) return std::string(buf, r.ptr);
  }
  return "";  // not reached
}

double radiansFromDegrees(double deg) { return deg * M_PI / 180.0; }

double degreesFromRadians(double rad) {
  if (!std::isfinite(rad)) return rad;
  const double approx = rad * 180.0 / M_PI;
  char buf[64];
  for (int precision = 1; precision <= 17; ++precision) {
    auto r = std::to_chars(buf, buf + sizeof buf, approx, std::chars_format::general, precision);
    double deg = 0;
    std::from_chars(buf, r.ptr, deg);
    if (radiansFromDegrees(deg) == rad) return deg;
  }
  // No decimal near rad * 180 / pi maps back exactly at any precision: a
  // neighbouring double may (two roundings separate them).
  double below = approx, above = approx;
  for (int k = 0; k < 4; ++k) {
    below = std::nextafter(below, -INFINITY);
    above = std::nextafter(above, INFINITY);
    if (radiansFromDegrees(below) == rad) return below;
    if (radiansFromDegrees(above) == rad) return above;
  }
  return approx;
}

/// For messages: 6 significant digits.
std::string shortNumber(double v) {
  if (!std::isfinite(v)) return formatNumber(v);
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6);
  return std::string(buf, r.ptr);
}

std::string shortPoint(const Vec2& p) {
  return "[" + shortNumber(p[0]) + ", " + shortNumber(p[1]) + "]";
}

std::string formatPoint(const Vec2& p) {
  return "[" + formatNumber(p[0]) + ", " + formatNumber(p[1]) + "]";
}

std::string formatPoints(const std::vector<Vec2>& ps) {
  std::string s = "[";
  for (std::size_t i = 0; i < ps.size(); ++i) s += (i ? ", " : "") + formatPoint(ps[i]);
  return s + "]";
}


std::string quoted(const std::string& s) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << s;
  return e.c_str();
}

bool isPlainWord(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return std::isalpha(static_cast<unsigned char>(s[0])) && s != "true" && s != "false" &&
         s != "null" && s != "yes" && s != "no" && s != "on" && s != "off" && s != "y" &&
         s != "n";
}

}  // namespace cddr::scenario::text
