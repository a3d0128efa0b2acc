// A run's stored outputs, read back for rendering: DIR/timeseries.csv (one
// row per sample at output.sample_hz) and DIR/summary.json. The renderer never
// touches the simulation; everything it draws comes from these files.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace cddr::render {

/// timeseries.csv, column-major. Columns are found by name (see the runner's
/// header: t_s, x_m, y_m, xr_m, yr_m, ex_m, ey_m, xrdd_mps2, yrdd_mps2,
/// fvx_N, fvy_N, tcmd<i>_N, t<i>_N, tau<i>_Nm, beta<i>_rad, betad<i>_radps,
/// slack<i>, alloc_ok with i = 1..n).
class TimeSeries {
 public:
  /// Parse a CSV file. Throws std::runtime_error naming the file, the line
  /// and the column on a missing file, a missing required column, a bad
  /// number, a short row, or time that does not increase.
  static TimeSeries load(const std::string& csv_path);
  /// Same, from text; `origin` names the source in messages.
  static TimeSeries parse(const std::string& csv_text, const std::string& origin);

  int numCables() const { return m_num_cables; }
  std::size_t numRows() const { return m_time_s.size(); }
  const std::vector<double>& time_s() const { return m_time_s; }
  double startTime_s() const { return m_time_s.front(); }
  double endTime_s() const { return m_time_s.back(); }

  bool hasColumn(const std::string& name) const { return m_index.count(name) > 0; }
  /// The column's values; throws std::runtime_error naming file and column.
  const std::vector<double>& column(const std::string& name) const;
  /// Per-cable column: `prefix` + i + `suffix`, i = 1..n ("t", 2, "_N" -> t2_N).
  const std::vector<double>& cableColumn(const std::string& prefix, int cable_1based,
                                         const std::string& suffix) const;
  const std::vector<std::string>& columnNames() const { return m_names; }
  const std::string& origin() const { return m_origin; }

  /// Linear interpolation of `column` at time t_s (clamped to the ends).
  double interpolate(const std::string& name, double t_s) const;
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
};

/// One entry of summary.json's cable_events.
struct CableEvent {
  double t_s = 0;
  int cable = 0;
  std::string kind;
  double impact_speed_mps = 0;
};

/// summary.json. Numbers missing from the file stay NaN (shown as "n/a").
struct RunSummary {
  std::string scenario, plant;
  bool completed = false;
  double peak_error_x_m, peak_error_y_m, peak_error_m, t_peak_s;
  double rms_error_m, final_error_m;
  double min_tension_N, max_tension_N, min_torque_Nm, max_torque_Nm;
  double slack_events, slack_time_s, allocator_failures;
  double wall_time_s, realtime_factor;
  std::vector<CableEvent> cable_events;
  /// Every numeric top-level key, by name (for the report's table).
  std::map<std::string, double> numbers;
  RunSummary();
};

/// Throws std::runtime_error naming the file on a missing file or bad JSON.
RunSummary loadSummary(const std::string& json_path);

}  // namespace cddr::render
