#include "sweep_table.hpp"

#include "run_files.hpp"
#include "scenario_text.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <yaml-cpp/yaml.h>

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace cddr::sweep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string readText(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(std::string("cannot open ") + what + " '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

json parseObject(const std::string& text, const std::string& origin) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw std::runtime_error(origin + ": invalid JSON: " + e.what());
  }
  if (!j.is_object()) throw std::runtime_error(origin + ": expected a JSON object");
  return j;
}

/// j[key] of the expected type, or a message naming the file and the key.
template <class T>
T get(const json& j, const char* key, const std::string& origin) {
  if (!j.contains(key)) throw std::runtime_error(origin + ": missing key '" + key + "'");
  try {
    return j.at(key).get<T>();
  } catch (const json::exception&) {
    throw std::runtime_error(origin + ": '" + key + "' has the wrong type");
  }
}

/// A double as JSON (null when not finite, as nlohmann writes it) and back.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double number(const json& v) { return v.is_number() ? v.get<double>() : kNaN; }

std::string csvCell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// A figure in sweep.csv: the shortest text that reads back exactly; empty
/// when the case has none.
std::string csvNumber(double v) { return std::isnan(v) ? "" : scenario::text::formatNumber(v); }

}  // namespace

std::string fileHash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read `" + path + "`");
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64, offset basis and prime
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ull;
    }
    if (!in) break;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

std::vector<Plan::Input> hashInputs(const std::vector<std::string>& files) {
  std::vector<Plan::Input> out;
  for (const std::string& f : files) {
    if (f.empty()) continue;
    if (std::any_of(out.begin(), out.end(), [&](const Plan::Input& i) { return i.file == f; })) continue;
    out.push_back({f, fileHash(f)});
  }
  return out;
}

std::string changedInput(const std::vector<Plan::Input>& before, const std::vector<Plan::Input>& now) {
  for (const Plan::Input& b : before) {
    const auto it = std::find_if(now.begin(), now.end(), [&](const Plan::Input& n) { return n.file == b.file; });
    if (it == now.end()) return "`" + b.file + "` is no longer read";
    if (it->hash != b.hash) return "`" + b.file + "` changed";
  }
  for (const Plan::Input& n : now)
    if (std::none_of(before.begin(), before.end(), [&](const Plan::Input& b) { return b.file == n.file; }))
      return "`" + n.file + "` is read now and was not before";
  return "";
}

std::string planJson(const Plan& p) {
  json j;
  j["format"] = p.format;
  j["name"] = p.name;
  j["description"] = p.description;
  j["sweep_file"] = p.sweep_file;
  j["base"] = p.base;
  j["set"] = p.set;
  j["axes"] = json::array();
  for (const auto& a : p.axes) j["axes"].push_back({{"key", a.key}, {"kind", a.kind}});
  j["render"] = {{"mode", p.render_mode}, {"count", p.render_count}, {"by", p.render_by},
                 {"higher_is_better", p.render_higher_is_better}};
  j["plots"] = p.plots;
  j["scatter"] = p.scatter;
  auto& inputs = j["inputs"] = nlohmann::ordered_json::array();
  for (const Plan::Input& in : p.inputs) inputs.push_back({{"file", in.file}, {"hash", in.hash}});
  j["cases"] = json::array();
  for (const auto& c : p.cases)
    j["cases"].push_back(
        {{"index", c.index}, {"id", c.id}, {"overrides", c.overrides}, {"values", c.values}, {"render", c.render}});
  return j.dump(1) + "\n";
}

Plan parsePlan(const std::string& text, const std::string& origin) {
  const json j = parseObject(text, origin);
  Plan p;
  p.format = get<int>(j, "format", origin);
  if (p.format != 1) throw std::runtime_error(origin + ": plan format " + std::to_string(p.format) + ", this program reads 1");
  p.name = get<std::string>(j, "name", origin);
  p.description = get<std::string>(j, "description", origin);
  p.sweep_file = get<std::string>(j, "sweep_file", origin);
  p.base = get<std::string>(j, "base", origin);
  p.set = get<std::vector<std::string>>(j, "set", origin);
  for (const json& a : get<json>(j, "axes", origin))
    p.axes.push_back({get<std::string>(a, "key", origin), get<std::string>(a, "kind", origin)});
  const json r = get<json>(j, "render", origin);
  p.render_mode = get<std::string>(r, "mode", origin);
  p.render_count = get<int>(r, "count", origin);
  p.render_by = get<std::string>(r, "by", origin);
  p.render_higher_is_better = get<bool>(r, "higher_is_better", origin);
  p.plots = get<std::vector<std::string>>(j, "plots", origin);
  if (j.contains("scatter")) p.scatter = get<std::vector<std::vector<std::string>>>(j, "scatter", origin);
  if (j.contains("inputs"))
    for (const auto& in : j.at("inputs"))
      p.inputs.push_back({get<std::string>(in, "file", origin), get<std::string>(in, "hash", origin)});
  for (const json& c : get<json>(j, "cases", origin)) {
    Plan::PlanCase pc;
    pc.index = get<int>(c, "index", origin);
    pc.id = get<std::string>(c, "id", origin);
    pc.overrides = get<std::vector<std::string>>(c, "overrides", origin);
    pc.values = get<std::vector<std::string>>(c, "values", origin);
    pc.render = get<bool>(c, "render", origin);
    if (pc.index != static_cast<int>(p.cases.size()))
      throw std::runtime_error(origin + ": case " + std::to_string(p.cases.size()) + " has index " +
                               std::to_string(pc.index));
    p.cases.push_back(std::move(pc));
  }
  return p;
}

Plan loadPlan(const std::string& dir) {
  const std::string path = (fs::path(dir) / kPlanFile).string();
  return parsePlan(readText(path, "the sweep plan"), path);
}

std::string caseRecordJson(const CaseRecord& r) {
  json j;
  j["index"] = r.index;
  j["exit_status"] = r.exit_status;
  j["failure_kind"] = r.failure_kind;
  j["wall_time_s"] = r.wall_time_s;
  j["host"] = r.host;
  return j.dump(2) + "\n";
}

CaseRecord parseCaseRecord(const std::string& text, const std::string& origin) {
  const json j = parseObject(text, origin);
  CaseRecord r;
  r.index = get<int>(j, "index", origin);
  r.exit_status = get<int>(j, "exit_status", origin);
  r.failure_kind = get<std::string>(j, "failure_kind", origin);
  r.wall_time_s = get<double>(j, "wall_time_s", origin);
  r.host = get<std::string>(j, "host", origin);
  return r;
}

std::optional<CaseRecord> loadCaseRecord(const std::string& case_dir) {
  const fs::path path = fs::path(case_dir) / kCaseFile;
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  return parseCaseRecord(readText(path.string(), "the case record"), path.string());
}

std::string casesDir(const std::string& dir) { return (fs::path(dir) / kCasesDir).string(); }
std::string caseDir(const std::string& dir, const std::string& id) { return (fs::path(dir) / kCasesDir / id).string(); }
std::string caseTempDir(const std::string& dir, const std::string& id, const std::string& host, long pid) {
  return (fs::path(dir) / kCasesDir / ("." + id + ".tmp." + host + "." + std::to_string(pid))).string();
}

std::string hostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0 || !buf[0]) return "localhost";
  return buf;
}

double valueNumber(const std::string& text) {
  try {
    const YAML::Node n = YAML::Load(text);
    double v = 0;
    if (n.IsScalar() && YAML::convert<double>::decode(n, v)) return v;
  } catch (const std::exception&) {
  }
  return kNaN;
}

SweepTable buildTable(const std::string& dir, const Plan& plan) {
  SweepTable t;
  t.name = plan.name;
  t.sweep_file = plan.sweep_file;
  t.base = plan.base;
  t.axes = plan.axes;
  t.plots = plan.plots;
  t.scatter = plan.scatter;
  t.render_mode = plan.render_mode;
  t.render_by = plan.render_by;
  const auto& numbers = runfiles::summaryNumbers();
  for (const auto& n : numbers) t.figures.push_back(n.key), t.units.push_back(n.unit);
  t.min.assign(numbers.size(), kNaN);
  t.max.assign(numbers.size(), kNaN);
  for (const Plan::PlanCase& c : plan.cases) {
    SweepTable::Row row;
    row.index = c.index;
    row.id = c.id;
    row.values = c.values;
    row.dir = kCasesDir + "/" + c.id;
    row.figures.assign(numbers.size(), kNaN);
    const std::string cdir = caseDir(dir, c.id);
    const std::optional<CaseRecord> rec = loadCaseRecord(cdir);
    if (!rec) {
      row.status = "missing";
      ++t.missing;
    } else {
      row.status = rec->completed() ? "completed" : "failed";
      ++(rec->completed() ? t.completed : t.failed);
      row.failure_kind = rec->failure_kind;
      row.exit_status = rec->exit_status;
      row.case_wall_time_s = rec->wall_time_s;
      row.host = rec->host;
      const fs::path summary = fs::path(cdir) / runfiles::kSummary;
      std::error_code ec;
      if (fs::exists(summary, ec)) {
        const runfiles::Summary s = runfiles::loadSummary(summary.string());
        for (std::size_t k = 0; k < numbers.size(); ++k) row.figures[k] = numbers[k].value(s);
      }
      row.rendered = fs::exists(fs::path(cdir) / runfiles::kReport, ec);
      if (rec->completed())
        for (std::size_t k = 0; k < numbers.size(); ++k) {
          const double v = row.figures[k];
          if (std::isnan(v)) continue;
          if (std::isnan(t.min[k]) || v < t.min[k]) t.min[k] = v;
          if (std::isnan(t.max[k]) || v > t.max[k]) t.max[k] = v;
        }
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string sweepCsv(const SweepTable& t) {
  std::string s = "index,id,status,failure_kind";
  for (const auto& a : t.axes) s += "," + csvCell(a.key);
  for (const auto& f : t.figures) s += "," + f;
  s += "\n";
  for (const auto& r : t.rows) {
    s += std::to_string(r.index) + "," + r.id + "," + r.status + "," + csvCell(r.failure_kind);
    for (const auto& v : r.values) s += "," + csvCell(v);
    for (double v : r.figures) s += "," + csvNumber(v);
    s += "\n";
  }
  return s;
}

std::string sweepJson(const SweepTable& t) {
  json j;
  j["name"] = t.name;
  j["sweep_file"] = t.sweep_file;
  j["base"] = t.base;
  j["axes"] = json::array();
  for (const auto& a : t.axes) j["axes"].push_back({{"key", a.key}, {"kind", a.kind}});
  j["figures"] = json::array();
  for (std::size_t k = 0; k < t.figures.size(); ++k)
    j["figures"].push_back({{"key", t.figures[k]}, {"unit", t.units[k]}, {"min", number(t.min[k])},
                            {"max", number(t.max[k])}});
  j["plots"] = t.plots;
  j["scatter"] = t.scatter;
  j["render"] = {{"mode", t.render_mode}, {"by", t.render_by}};
  j["counts"] = {{"cases", t.rows.size()}, {"completed", t.completed}, {"failed", t.failed}, {"missing", t.missing}};
  j["cases"] = json::array();
  for (const auto& r : t.rows) {
    json c;
    c["index"] = r.index;
    c["id"] = r.id;
    c["status"] = r.status;
    c["failure_kind"] = r.failure_kind;
    c["exit_status"] = r.exit_status;
    c["case_wall_time_s"] = r.case_wall_time_s;
    c["host"] = r.host;
    c["dir"] = r.dir;
    c["rendered"] = r.rendered;
    c["values"] = r.values;
    json f = json::object();
    for (std::size_t k = 0; k < t.figures.size(); ++k) f[t.figures[k]] = number(r.figures[k]);
    c["figures"] = f;
    j["cases"].push_back(c);
  }
  return j.dump(1) + "\n";
}

SweepTable parseSweepJson(const std::string& text, const std::string& origin) {
  const json j = parseObject(text, origin);
  SweepTable t;
  t.name = get<std::string>(j, "name", origin);
  t.sweep_file = get<std::string>(j, "sweep_file", origin);
  t.base = get<std::string>(j, "base", origin);
  for (const json& a : get<json>(j, "axes", origin))
    t.axes.push_back({get<std::string>(a, "key", origin), get<std::string>(a, "kind", origin)});
  for (const json& f : get<json>(j, "figures", origin)) {
    t.figures.push_back(get<std::string>(f, "key", origin));
    t.units.push_back(get<std::string>(f, "unit", origin));
    t.min.push_back(number(get<json>(f, "min", origin)));
    t.max.push_back(number(get<json>(f, "max", origin)));
  }
  t.plots = get<std::vector<std::string>>(j, "plots", origin);
  if (j.contains("scatter")) t.scatter = get<std::vector<std::vector<std::string>>>(j, "scatter", origin);
  const json r = get<json>(j, "render", origin);
  t.render_mode = get<std::string>(r, "mode", origin);
  t.render_by = get<std::string>(r, "by", origin);
  for (const json& c : get<json>(j, "cases", origin)) {
    SweepTable::Row row;
    row.index = get<int>(c, "index", origin);
    row.id = get<std::string>(c, "id", origin);
    row.status = get<std::string>(c, "status", origin);
    row.failure_kind = get<std::string>(c, "failure_kind", origin);
    row.exit_status = get<int>(c, "exit_status", origin);
    row.case_wall_time_s = get<double>(c, "case_wall_time_s", origin);
    row.host = get<std::string>(c, "host", origin);
    row.dir = get<std::string>(c, "dir", origin);
    row.rendered = get<bool>(c, "rendered", origin);
    row.values = get<std::vector<std::string>>(c, "values", origin);
    const json f = get<json>(c, "figures", origin);
    for (const std::string& k : t.figures) row.figures.push_back(f.contains(k) ? number(f[k]) : kNaN);
    t.completed += row.status == "completed";
    t.failed += row.status == "failed";
    t.missing += row.status == "missing";
    t.rows.push_back(std::move(row));
  }
  return t;
}

SweepTable loadSweepJson(const std::string& path) { return parseSweepJson(readText(path, "the sweep table"), path); }

void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string part = path + ".part." + std::to_string(::getpid());
  {
    std::ofstream out(part, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + part + "': " + std::strerror(errno));
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write '" + part + "'");
  }
  std::error_code ec;
  fs::rename(part, path, ec);
  if (ec) throw std::runtime_error("cannot rename '" + part + "' to '" + path + "': " + ec.message());
}

}  // namespace cddr::sweep
