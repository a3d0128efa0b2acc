#include "cddr/render/timeseries.hpp"


#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace cddr::render {
namespace {

std::string readFile(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(std::string("cannot open ") + what + " '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    std::size_t comma = line.find(',', start);
    std::string cell = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

TimeSeries TimeSeries::load(const std::string& csv_path) {
  return parse(readFile(csv_path, "time series"), csv_path);
}

TimeSeries TimeSeries::parse(const std::string& text, const std::string& origin) {
  TimeSeries ts;
  ts.m_origin = origin;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || splitCsv(line).size() < 2)
    throw std::runtime_error(origin + ": empty file or no CSV header line");
  ts.m_names = splitCsv(line);
  for (std::size_t i = 0; i < ts.m_names.size(); ++i) {
    if (ts.m_index.count(ts.m_names[i]))
      throw std::runtime_error(origin + ": line 1: duplicate column '" + ts.m_names[i] + "'");
    ts.m_index[ts.m_names[i]] = i;
  }
  ts.m_columns.assign(ts.m_names.size(), {});

  // Every column of the run-output contract must be there.
  try {
    const runfiles::HeaderInfo info = runfiles::checkHeader(ts.m_names);
    ts.m_num_cables = info.cables;
    ts.m_torque_reading = info.torque_reading;
    ts.m_platform = info.platform;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(origin + ": line 1: " + e.what());
  }
  if (ts.m_num_cables < 3)
    throw std::runtime_error(origin + ": line 1: expected columns t1_N .. t<n>_N with n >= 3, found n = " +
                             std::to_string(ts.m_num_cables));

  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    auto cells = splitCsv(line);
    if (cells.size() != ts.m_names.size())
      throw std::runtime_error(origin + ": line " + std::to_string(line_no) + ": " +
                               std::to_string(cells.size()) + " values, header has " +
                               std::to_string(ts.m_names.size()));
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string& s = cells[c];
      double v;
      if (s == "true") v = 1;
      else if (s == "false") v = 0;
      else {
        char* end = nullptr;
        errno = 0;
        v = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size())
          throw std::runtime_error(origin + ": line " + std::to_string(line_no) + ", column '" +
                                   ts.m_names[c] + "': not a number: '" + s + "'");
      }
      ts.m_columns[c].push_back(v);
    }
  }
  ts.m_time_s = ts.m_columns[ts.m_index.at(runfiles::columnName(runfiles::Column::Time))];
  if (ts.m_time_s.size() < 2)
    throw std::runtime_error(origin + ": need at least 2 data rows, found " +
                             std::to_string(ts.m_time_s.size()));
  for (std::size_t i = 1; i < ts.m_time_s.size(); ++i)
    if (!(ts.m_time_s[i] > ts.m_time_s[i - 1]))
      throw std::runtime_error(origin + ": line " + std::to_string(i + 2) +
                               ", column 't_s': time does not increase (" +
                               std::to_string(ts.m_time_s[i - 1]) + " then " +
                               std::to_string(ts.m_time_s[i]) + ")");
  return ts;
}

const std::vector<double>& TimeSeries::column(const std::string& name) const {
  auto it = m_index.find(name);
  if (it == m_index.end()) throw std::runtime_error(m_origin + ": no column '" + name + "'");
  return m_columns[it->second];
}

const std::vector<double>& TimeSeries::column(runfiles::Column c) const {
  return column(runfiles::columnName(c, m_torque_reading));
}

const std::vector<double>& TimeSeries::column(runfiles::CableColumn c, int cable) const {
  return column(runfiles::columnName(c, cable));
}

void TimeSeries::locate(double t_s, std::size_t& row, double& fraction) const {
  const auto& t = m_time_s;
  if (t_s <= t.front()) { row = 0; fraction = 0; return; }
  if (t_s >= t.back()) { row = t.size() - 2; fraction = 1; return; }
  auto it = std::upper_bound(t.begin(), t.end(), t_s);   // first > t_s
  row = std::size_t(it - t.begin()) - 1;
  fraction = (t_s - t[row]) / (t[row + 1] - t[row]);
}

double TimeSeries::interpolate(runfiles::Column c, double t_s) const {
  return interpolate(runfiles::columnName(c, m_torque_reading), t_s);
}

double TimeSeries::interpolate(const std::string& name, double t_s) const {
  const auto& c = column(name);
  std::size_t i;
  double f;
  locate(t_s, i, f);
  return c[i] + f * (c[i + 1] - c[i]);
}

}  // namespace cddr::render
