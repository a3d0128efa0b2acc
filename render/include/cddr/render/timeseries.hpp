// A run's stored outputs, read back for rendering: DIR/timeseries.csv (one
// row per sample at output.sample_hz) and DIR/summary.json, through the
// run-output contract (scenarios/outputs/run_files.hpp). The renderer never
// touches the simulation; everything it draws comes from these files.
#pragma once

#include "run_files.hpp"

#include <map>
#include <string>
#include <vector>

namespace cddr::render {

/// timeseries.csv, column-major. Its columns are those of the run-output
/// contract (scenarios/outputs/run_files.hpp), found by their contract names.
class TimeSeries {
 public:
  /// Parse a CSV file. Throws std::runtime_error naming the file, the line
  /// and the column on a missing file, a column of the contract missing, a
  /// bad number, a short row, or time that does not increase.
  static TimeSeries load(const std::string& csv_path);
  /// Same, from text; `origin` names the source in messages.
  static TimeSeries parse(const std::string& csv_text, const std::string& origin);

  int numCables() const { return m_num_cables; }
  /// F_V is in N m (controller.virtual_input: torque), else N.
  bool torqueReading() const { return m_torque_reading; }
  /// A rigid platform's run: the orientation columns (theta_rad, ...) are there.
  bool platform() const { return m_platform; }
  std::size_t numRows() const { return m_time_s.size(); }
  const std::vector<double>& time_s() const { return m_time_s; }
  double startTime_s() const { return m_time_s.front(); }
  double endTime_s() const { return m_time_s.back(); }

  bool hasColumn(const std::string& name) const { return m_index.count(name) > 0; }
  /// The column's values; throws std::runtime_error naming file and column.
  const std::vector<double>& column(const std::string& name) const;
  /// A column of the contract (F_V in the run's own unit).
  const std::vector<double>& column(runfiles::Column c) const;
  /// Cable i's column of the contract, i = 1..n.
  const std::vector<double>& column(runfiles::CableColumn c, int cable_1based) const;
  const std::vector<std::string>& columnNames() const { return m_names; }
  const std::string& origin() const { return m_origin; }

  /// Linear interpolation of `column` at time t_s (clamped to the ends).
  double interpolate(const std::string& name, double t_s) const;
  double interpolate(runfiles::Column c, double t_s) const;
  /// Index i with time_s[i] <= t_s < time_s[i+1] (clamped), and the fraction
  /// in [0, 1] of the way to row i+1.
  void locate(double t_s, std::size_t& row, double& fraction) const;

 private:
  std::string m_origin;
  std::vector<std::string> m_names;
  std::map<std::string, std::size_t> m_index;
  std::vector<std::vector<double>> m_columns;
  std::vector<double> m_time_s;
  int m_num_cables = 0;
  bool m_torque_reading = false;
  bool m_platform = false;
};

/// summary.json, as the run-output contract defines it (run_files.hpp).
using RunSummary = runfiles::Summary;
using runfiles::loadSummary;

}  // namespace cddr::render
