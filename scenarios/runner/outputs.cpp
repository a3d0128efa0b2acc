// A run's output folder (run_files.hpp): timeseries.csv streamed row by
// row, summary.json, the resolved scenario and scene.json, each written under a
// temporary name and renamed when complete (no half-written outputs).
#include "run.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace cddr::runner {
namespace {

namespace fs = std::filesystem;

void writeAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".part";
  {
    std::ofstream os(tmp, std::ios::binary);
    if (!os) throw std::runtime_error("cannot write " + tmp.string());
    os << text;
    if (!os.flush()) throw std::runtime_error("write failed: " + tmp.string());
  }
  fs::rename(tmp, path);
}

/// The value of one column of the contract in one row.
double columnValue(const runfiles::ColumnRef& c, const PlantSample& row) {
  using Col = runfiles::Column;
  using CableCol = runfiles::CableColumn;
  if (c.per_cable) {
    const int i = c.cable - 1;
    switch (c.cable_column) {
      case CableCol::TensionCmd: return row.control.tension_cmd_N[i];
      case CableCol::Tension: return row.tension_N[i];
      case CableCol::Torque: return row.control.tau_Nm[i];
      case CableCol::Angle: return row.beta_rad[i];
      case CableCol::Rate: return row.betad_radps[i];
      case CableCol::Slack: return row.slack[i] ? 1 : 0;
    }
  }
  const ControlOutput& u = row.control;
  switch (c.column) {
    case Col::Time: return row.t_s;
    case Col::X: return row.X.x();
    case Col::Y: return row.X.y();
    case Col::Vx: return row.Xd.x();
    case Col::Vy: return row.Xd.y();
    case Col::XR: return row.ref.X.x();
    case Col::YR: return row.ref.X.y();
    case Col::VxR: return row.ref.Xd.x();
    case Col::VyR: return row.ref.Xd.y();
    case Col::Ex: return row.ref.X.x() - row.X.x();
    case Col::Ey: return row.ref.X.y() - row.X.y();
    case Col::XRdd: return row.ref.Xdd.x();
    case Col::YRdd: return row.ref.Xdd.y();
    case Col::FVx: return u.F_V.x();
    case Col::FVy: return u.F_V.y();
    case Col::CtrlTime: return u.t_s;
    case Col::XHat: return u.X_hat.x();
    case Col::YHat: return u.X_hat.y();
    case Col::CtrlXR: return u.ref.X.x();
    case Col::CtrlYR: return u.ref.X.y();
    case Col::CtrlEx: return u.error.x();
    case Col::CtrlEy: return u.error.y();
    case Col::Theta: return row.theta_rad;
    case Col::Thetad: return row.thetad_radps;
    case Col::ThetaR: return row.ref.theta;
    case Col::ThetadR: return row.ref.thetad;
    case Col::ETheta: return row.ref.theta - row.theta_rad;
    case Col::FVm: return u.moment_V;
    case Col::Moment: return u.moment_N;
    case Col::ThetaHat: return u.theta_hat_rad;
    case Col::CtrlETheta: return u.theta_error_rad;
    case Col::AllocOk: return u.status == AllocationStatus::Optimal ? 1 : 0;
    case Col::Saturated: return u.saturated ? 1 : 0;
    case Col::AccelShortfall: return u.acceleration_shortfall_mps2;
  }
  throw std::logic_error("timeseries.csv: a column without a value");
}

}  // namespace

std::string summaryJson(const RunOutput& run) { return runfiles::summaryJson(run.summary); }

RunWriter::RunWriter(const std::string& dirName, const scenario::Scenario& s, bool force)
    : m_dir(dirName), m_folder(std::make_unique<OutputFolder>(dirName, FolderKind::Run, runfiles::runOutputs(), force)) {
  const fs::path dir(dirName);
  // What an earlier run left here would sit beside the new results and
  // describe another run (an old report.html, video.mp4, plots/): the
  // outputs its manifest lists go; nothing else is touched.
  m_folder->prepare();
  m_csvPart = (dir / (runfiles::kTimeSeries + ".part")).string();
  m_csv = ::open(m_csvPart.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (m_csv < 0) throw std::runtime_error("cannot write in " + dir.string() + ": " + std::strerror(errno));
  const int cables = static_cast<int>(s.robot.anchors_m.size());
  const bool torque = s.controller.virtual_input == VirtualInput::Torque;
  const bool platform = s.robot.platform.has_value();
  m_layout = runfiles::layout(cables, platform);
  for (const std::string& name : runfiles::header(cables, torque, platform))
    m_buffer += (m_buffer.empty() ? "" : ",") + name;
  m_buffer += "\n";
  flushRows();
}

RunWriter::~RunWriter() {
  if (m_csv >= 0) ::close(m_csv);
}

void RunWriter::flushRows() {
  if (m_csv < 0 || m_buffer.empty()) return;
  std::size_t done = 0;
  while (done < m_buffer.size()) {
    const ssize_t n = ::write(m_csv, m_buffer.data() + done, m_buffer.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = n < 0 ? std::strerror(errno) : "nothing written";
      // The file ends on the last whole row written: cut what the failed
      // write left of a row (the buffer holds whole rows only).
      std::size_t keep = 0;  // bytes of the buffer's whole rows that reached the file
      for (const auto& [end, t] : m_rowEnds)
        if (end <= done) {
          keep = end;
          m_lastWrittenT = t;
        }
      if (::ftruncate(m_csv, static_cast<off_t>(m_written + keep)) != 0) {
      }
      m_written += keep;
      m_buffer.clear();
      m_rowEnds.clear();
      m_failed = true;
      throw std::runtime_error("cannot write " + m_csvPart + ": " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  m_written += m_buffer.size();
  if (!m_rowEnds.empty()) m_lastWrittenT = m_rowEnds.back().second;
  m_buffer.clear();
  m_rowEnds.clear();
}

void RunWriter::add(const PlantSample& row) {
  if (m_failed) return;
  // %.10g keeps the files byte-identical across runs and readable;
  // std::to_chars with chars_format::general and precision 10 is defined as
  // printf's %.10g in the "C" locale, without printf's format parsing (8 %
  // of a 1 kHz paper run's instructions, measured with callgrind).
  char buf[32];
  for (size_t c = 0; c < m_layout.size(); ++c) {
    if (c) m_buffer += ',';
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, columnValue(m_layout[c], row),
                                         std::chars_format::general, 10);
    m_buffer.append(buf, ec == std::errc() ? end : buf);
  }
  m_buffer += '\n';
  m_rowEnds.emplace_back(m_buffer.size(), row.t_s);
  // Whole rows in 64 KiB writes.
  if (m_buffer.size() >= (std::size_t{1} << 16)) flushRows();
}

std::vector<std::string> RunWriter::finish(const RunOutput& run) {
  const fs::path dir(m_dir);
  const fs::path ts = dir / runfiles::kTimeSeries, sj = dir / runfiles::kSummary, sc = dir / runfiles::kScenario,
                 scene = dir / runfiles::kScene;
  if (m_csv >= 0) {
    std::string failure;
    try {
      flushRows();
    } catch (const std::exception& e) {
      failure = e.what();
    }
    ::close(m_csv);
    m_csv = -1;
    // A CSV cut by a write error still ends on a whole row: it is kept.
    fs::rename(m_csvPart, ts);
    if (!failure.empty()) throw std::runtime_error(failure);
  }
  writeAtomically(sj, summaryJson(run));
  writeAtomically(sc, scenario::toYaml(run.scenario));
  writeAtomically(scene, runfiles::sceneJson(run.scene));
  m_folder->seal();
  return {ts.string(), sj.string(), sc.string(), scene.string()};
}

void writeSummary(const std::string& dir, const RunOutput& run) {
  writeAtomically(fs::path(dir) / runfiles::kSummary, summaryJson(run));
}

std::vector<std::string> writeOutputs(const std::string& dir, const RunOutput& run) {
  RunWriter writer(dir, run.scenario);
  for (const PlantSample& row : run.result.samples) writer.add(row);
  return writer.finish(run);
}

}  // namespace cddr::runner
