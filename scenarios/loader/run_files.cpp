#include "run_files.hpp"

#include <algorithm>
#include <stdexcept>

namespace cddr::runfiles {

std::vector<std::string> runOutputs() {
  return {kTimeSeries, kSummary, kScenario, kVideo, kReport, kPlots, kFrames};
}

std::string columnName(Column c, bool torque) {
  switch (c) {
    case Column::Time: return "t_s";
    case Column::X: return "x_m";
    case Column::Y: return "y_m";
    case Column::Vx: return "vx_mps";
    case Column::Vy: return "vy_mps";
    case Column::XR: return "xr_m";
    case Column::YR: return "yr_m";
    case Column::VxR: return "vxr_mps";
    case Column::VyR: return "vyr_mps";
    case Column::Ex: return "ex_m";
    case Column::Ey: return "ey_m";
    case Column::XRdd: return "xrdd_mps2";
    case Column::YRdd: return "yrdd_mps2";
    case Column::FVx: return torque ? "fvx_Nm" : "fvx_N";
    case Column::FVy: return torque ? "fvy_Nm" : "fvy_N";
    case Column::CtrlTime: return "ctrl_t_s";
    case Column::XHat: return "xhat_m";
    case Column::YHat: return "yhat_m";
    case Column::CtrlXR: return "ctrl_xr_m";
    case Column::CtrlYR: return "ctrl_yr_m";
    case Column::CtrlEx: return "ctrl_ex_m";
    case Column::CtrlEy: return "ctrl_ey_m";
    case Column::AllocOk: return "alloc_ok";
    case Column::Saturated: return "saturated";
    case Column::AccelShortfall: return "accel_shortfall_mps2";
  }
  throw std::logic_error("runfiles: unknown column");
}

std::string columnName(CableColumn c, int cable) {
  const std::string i = std::to_string(cable);
  switch (c) {
    case CableColumn::TensionCmd: return "tcmd" + i + "_N";
    case CableColumn::Tension: return "t" + i + "_N";
    case CableColumn::Torque: return "tau" + i + "_Nm";
    case CableColumn::Angle: return "beta" + i + "_rad";
    case CableColumn::Rate: return "betad" + i + "_radps";
    case CableColumn::Slack: return "slack" + i;
  }
  throw std::logic_error("runfiles: unknown cable column");
}

std::string columnName(const ColumnRef& c, bool torque) {
  return c.per_cable ? columnName(c.cable_column, c.cable) : columnName(c.column, torque);
}

std::vector<ColumnRef> layout(int cables) {
  std::vector<ColumnRef> cols;
  auto scalar = [&](Column c) { cols.push_back(ColumnRef{false, c, CableColumn::Tension, 0}); };
  for (Column c : {Column::Time, Column::X, Column::Y, Column::Vx, Column::Vy, Column::XR, Column::YR, Column::VxR,
                   Column::VyR, Column::Ex, Column::Ey, Column::XRdd, Column::YRdd, Column::FVx, Column::FVy,
                   Column::CtrlTime, Column::XHat, Column::YHat, Column::CtrlXR, Column::CtrlYR, Column::CtrlEx,
                   Column::CtrlEy})
    scalar(c);
  for (CableColumn c : {CableColumn::TensionCmd, CableColumn::Tension, CableColumn::Torque, CableColumn::Angle,
                        CableColumn::Rate, CableColumn::Slack})
    for (int i = 1; i <= cables; ++i) cols.push_back(ColumnRef{true, Column::Time, c, i});
  for (Column c : {Column::AllocOk, Column::Saturated, Column::AccelShortfall}) scalar(c);
  return cols;
}

std::vector<std::string> header(int cables, bool torque) {
  std::vector<std::string> names;
  for (const ColumnRef& c : layout(cables)) names.push_back(columnName(c, torque));
  return names;
}

HeaderInfo checkHeader(const std::vector<std::string>& names) {
  auto has = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  HeaderInfo info;
  while (has(columnName(CableColumn::Tension, info.cables + 1))) ++info.cables;
  info.torque_reading = has(columnName(Column::FVx, true));
  for (const std::string& n : header(info.cables, info.torque_reading))
    if (!has(n)) throw std::runtime_error("missing column '" + n + "'");
  return info;
}

}  // namespace cddr::runfiles
