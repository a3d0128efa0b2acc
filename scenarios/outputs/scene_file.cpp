// scene.json's writer and reader; see scene_file.hpp.
#include "scene_file.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cddr::runfiles {
namespace {

using json = nlohmann::ordered_json;

/// A number that may be non-finite: JSON has no infinity or NaN, so those
/// are written as null and read back as `absent` (the field's meaning of
/// "none": NaN, or an unbounded limit's infinity).
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json points(const std::vector<Point>& ps) {
  json a = json::array();
  for (const Point& p : ps) a.push_back({p[0], p[1]});
  return a;
}

class Reader {
 public:
  explicit Reader(std::string origin) : m_origin(std::move(origin)) {}
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(m_origin + ": " + key + ": " + what + " (" + kScene + " is written by `cddr run`)");
  }
  const json& at(const json& j, const std::string& key) const {
    if (!j.is_object() || !j.contains(key)) fail(key, "missing");
    return j.at(key);
  }
  double real(const json& j, const std::string& key, double absent) const {
    const json& v = at(j, key);
    if (v.is_null()) return absent;
    if (!v.is_number()) fail(key, "expected a number");
    return v.get<double>();
  }
  int integer(const json& j, const std::string& key) const {
    const json& v = at(j, key);
    if (!v.is_number_integer()) fail(key, "expected an integer");
    return v.get<int>();
  }
  bool boolean(const json& j, const std::string& key) const {
    const json& v = at(j, key);
    if (!v.is_boolean()) fail(key, "expected true or false");
    return v.get<bool>();
  }
  std::string text(const json& j, const std::string& key) const {
    const json& v = at(j, key);
    if (!v.is_string()) fail(key, "expected a string");
    return v.get<std::string>();
  }
  std::vector<Point> points(const json& j, const std::string& key) const {
    const json& v = at(j, key);
    if (!v.is_array()) fail(key, "expected a list of points");
    std::vector<Point> out;
    for (const json& p : v) {
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) fail(key, "expected [x, y] points");
      out.push_back({p[0].get<double>(), p[1].get<double>()});
    }
    return out;
  }
  template <class T>
  std::vector<T> list(const json& j, const std::string& key) const {
    const json& v = at(j, key);
    if (!v.is_array()) fail(key, "expected a list");
    std::vector<T> out;
    for (const json& x : v) {
      if (!x.is_number()) fail(key, "expected a list of numbers");
      out.push_back(x.get<T>());
    }
    return out;
  }

 private:
  std::string m_origin;
};

}  // namespace

std::string sceneJson(const SceneFile& s) {
  json j;
  j["name"] = s.name;
  j["description"] = s.description;
  j["anchors_m"] = points(s.anchors_m);
  j["pulley_radius_m"] = s.pulley_radius_m;
  j["tangent_wrap"] = s.tangent_wrap;
  j["attachments_m"] = points(s.attachments_m);
  j["markers_m"] = points(s.markers_m);
  j["half_motion_s"] = number(s.half_motion_s);
  j["limits"] = {{"timed", s.limits.timed},
                 {"what", s.limits.what},
                 {"max_speed_mps", number(s.limits.max_speed_mps)},
                 {"max_acceleration_mps2", number(s.limits.max_acceleration_mps2)},
                 {"max_jerk_mps3", number(s.limits.max_jerk_mps3)},
                 {"jerk_note", s.limits.jerk_note}};
  j["feedforward"] = s.feedforward;
  j["torque_reading"] = s.torque_reading;
  j["min_tension_N"] = number(s.min_tension_N);
  j["max_tension_N"] = number(s.max_tension_N);
  j["tau_min_Nm"] = number(s.tau_min_Nm);
  j["tau_max_Nm"] = number(s.tau_max_Nm);
  j["plant"] = s.plant;
  json params = json::array();
  for (const auto& p : s.parameters) params.push_back({{"label", p.label}, {"value", p.value}, {"unit", p.unit}});
  j["parameters"] = params;
  j["paper_case"] = {{"is", s.paper.is}, {"name", s.paper.name}, {"mismatches", s.paper.mismatches}};
  j["video"] = {{"enabled", s.video.enabled}, {"fps", s.video.fps}, {"width", s.video.width}, {"height", s.video.height}};
  return j.dump(2) + "\n";
}

SceneFile parseScene(const std::string& text, const std::string& origin) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw std::runtime_error(origin + ": not JSON: " + e.what());
  }
  const Reader r(origin);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  SceneFile s;
  s.name = r.text(j, "name");
  s.description = r.text(j, "description");
  s.anchors_m = r.points(j, "anchors_m");
  s.pulley_radius_m = r.list<double>(j, "pulley_radius_m");
  s.tangent_wrap = r.list<int>(j, "tangent_wrap");
  s.attachments_m = r.points(j, "attachments_m");
  s.markers_m = r.points(j, "markers_m");
  s.half_motion_s = r.real(j, "half_motion_s", nan);
  const json& l = r.at(j, "limits");
  s.limits.timed = r.boolean(l, "timed");
  s.limits.what = r.text(l, "what");
  s.limits.max_speed_mps = r.real(l, "max_speed_mps", nan);
  s.limits.max_acceleration_mps2 = r.real(l, "max_acceleration_mps2", nan);
  s.limits.max_jerk_mps3 = r.real(l, "max_jerk_mps3", nan);
  s.limits.jerk_note = r.text(l, "jerk_note");
  s.feedforward = r.boolean(j, "feedforward");
  s.torque_reading = r.boolean(j, "torque_reading");
  s.min_tension_N = r.real(j, "min_tension_N", 0);
  s.max_tension_N = r.real(j, "max_tension_N", inf);
  s.tau_min_Nm = r.real(j, "tau_min_Nm", -inf);
  s.tau_max_Nm = r.real(j, "tau_max_Nm", inf);
  s.plant = r.text(j, "plant");
  for (const json& p : r.at(j, "parameters")) s.parameters.push_back({r.text(p, "label"), r.text(p, "value"), r.text(p, "unit")});
  const json& pc = r.at(j, "paper_case");
  s.paper.is = r.boolean(pc, "is");
  s.paper.name = r.text(pc, "name");
  for (const json& m : r.at(pc, "mismatches")) {
    if (!m.is_string()) r.fail("paper_case.mismatches", "expected strings");
    s.paper.mismatches.push_back(m.get<std::string>());
  }
  const json& v = r.at(j, "video");
  s.video.enabled = r.boolean(v, "enabled");
  s.video.fps = r.real(v, "fps", nan);
  s.video.width = r.integer(v, "width");
  s.video.height = r.integer(v, "height");
  if (s.pulley_radius_m.size() != s.anchors_m.size() || s.tangent_wrap.size() != s.anchors_m.size())
    r.fail("pulley_radius_m", "needs one pulley per anchor");
  if (!s.attachments_m.empty() && s.attachments_m.size() != s.anchors_m.size())
    r.fail("attachments_m", "needs one attachment per anchor");
  return s;
}

SceneFile loadScene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return parseScene(text.str(), path);
}

}  // namespace cddr::runfiles
