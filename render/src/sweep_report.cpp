// The plots and page of a sweep folder (see sweep_report.hpp). One gnuplot
// script for all the plots, one data file per plot, kept next to the PNGs.
#include "cddr/render/sweep_report.hpp"

#include "shared.hpp"

#include "sweep_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace cddr::render {
namespace {

using Table = sweep::SweepTable;
using Row = sweep::SweepTable::Row;

/// Series per plot at most: beyond, the cases are drawn as one series.
constexpr std::size_t kMaxSeries = 8;
constexpr int kHistogramBins = 20;
/// Cells of a heat map labelled with their value, at most.
constexpr std::size_t kMaxLabelledCells = 150;

std::string safeName(const std::string& s) {
  std::string o;
  for (char c : s) o += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return o;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

/// An axis value as a tick label: a number to 4 significant digits.
std::string tick(const std::string& value) {
  const double v = sweep::valueNumber(value);
  if (std::isnan(v)) return value;
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

/// The legend under the plot, with room for its rows (two entries a row)
/// below the x label.
std::string keyBelow(std::size_t entries) {
  return "set key outside below maxcols 2\nset bmargin " + std::to_string(5 + (entries + 1) / 2) + "\n";
}

/// The label of a figure: key and unit.
std::string figureLabel(const Table& t, std::size_t k) {
  return t.units[k].empty() ? t.figures[k] : t.figures[k] + " (" + t.units[k] + ")";
}

struct Series {
  std::string title;
  std::vector<const Row*> rows;
};

/// The completed cases grouped by the values of the axes in `by` (indices
/// into t.axes); one group "all cases" when there would be more than kMaxSeries.
std::vector<Series> groupBy(const Table& t, const std::vector<std::size_t>& by) {
  std::map<std::string, std::size_t> at;
  std::vector<Series> out;
  for (const Row& r : t.rows) {
    if (r.status != "completed") continue;
    std::string title;
    for (std::size_t a : by) title += (title.empty() ? "" : ", ") + t.axes[a].key + " = " + r.values[a];
    if (title.empty()) title = "all cases";
    auto [it, fresh] = at.emplace(title, out.size());
    if (fresh) out.push_back(Series{title, {}});
    out[it->second].rows.push_back(&r);
  }
  if (out.size() > kMaxSeries) {
    Series all{"all cases", {}};
    for (const Series& s : out) all.rows.insert(all.rows.end(), s.rows.begin(), s.rows.end());
    out = {all};
  }
  return out;
}

class SweepPlots {
 public:
  SweepPlots(const Table& t, const std::string& dir, const PlotOptions& o) : t_(t), dir_(dir), o_(o) {
    for (std::size_t a = 0; a < t.axes.size(); ++a) {
      bool numeric = !t.rows.empty();
      for (const Row& r : t.rows) numeric = numeric && !std::isnan(sweep::valueNumber(r.values[a]));
      if (numeric) numeric_.push_back(a);
      if (t.axes[a].kind == "random") random_ = true;
    }
  }

  std::vector<std::string> write() {
    fs::create_directories(dir_);
    for (const std::string& f : t_.plots) {
      const auto it = std::find(t_.figures.begin(), t_.figures.end(), f);
      if (it == t_.figures.end()) continue;
      const std::size_t k = static_cast<std::size_t>(it - t_.figures.begin());
      for (std::size_t a : numeric_) againstAxis(k, a);
      heatMap(k);
      if (random_) distribution(k);
    }
    for (const auto& pair : t_.scatter) {
      const auto x = std::find(t_.figures.begin(), t_.figures.end(), pair.at(0));
      const auto y = std::find(t_.figures.begin(), t_.figures.end(), pair.at(1));
      if (x != t_.figures.end() && y != t_.figures.end())
        scatter(static_cast<std::size_t>(x - t_.figures.begin()), static_cast<std::size_t>(y - t_.figures.begin()));
    }
    if (pngs_.empty()) return {};
    const std::string script = "sweep_plots.gp";
    {
      std::ofstream out(fs::path(dir_) / script);
      out << g_.str();
    }
    gnuplot::run(dir_, script, o_);
    for (const std::string& p : pngs_)
      if (!fs::is_regular_file(fs::path(dir_) / p)) throw std::runtime_error("sweep plots: gnuplot wrote no " + p);
    return pngs_;
  }

 private:
  std::ofstream data(const std::string& name) {
    std::ofstream d(fs::path(dir_) / name);
    if (!d) throw std::runtime_error("cannot write '" + (fs::path(dir_) / name).string() + "'");
    return d;
  }

  void start(const std::string& png, const std::string& title, const std::string& xlabel, const std::string& ylabel) {
    pngs_.push_back(png);
    g_ << "\nreset\n" << gnuplot::scriptHeader(o_) << "set output '" << png << "'\n"
       << "set title \"" << gnuplot::text(title) << "\"\n"
       << "set xlabel \"" << gnuplot::text(xlabel) << "\"\nset ylabel \"" << gnuplot::text(ylabel) << "\"\n";
  }

  /// Axis a's values are positive and spaced more evenly by ratio than by
  /// difference (a logspace): its plots get a log scale.
  bool geometric(std::size_t a) const {
    std::vector<double> v;
    for (const Row& r : t_.rows) v.push_back(sweep::valueNumber(r.values[a]));
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    if (v.size() < 3 || v.front() <= 0) return false;
    double rlo = INFINITY, rhi = 0, dlo = INFINITY, dhi = 0;
    for (std::size_t i = 1; i < v.size(); ++i) {
      rlo = std::min(rlo, v[i] / v[i - 1]), rhi = std::max(rhi, v[i] / v[i - 1]);
      dlo = std::min(dlo, v[i] - v[i - 1]), dhi = std::max(dhi, v[i] - v[i - 1]);
    }
    return std::log(rhi) / std::log(rlo) < dhi / dlo;
  }

  /// The figure against axis a: one series per value of the other grid and
  /// zip axes.
  void againstAxis(std::size_t k, std::size_t a) {
    std::vector<std::size_t> others;
    for (std::size_t b = 0; b < t_.axes.size(); ++b)
      if (b != a && t_.axes[b].kind != "random") others.push_back(b);
    const std::vector<Series> series = groupBy(t_, others);
    if (series.empty()) return;
    const std::string base = safeName(t_.figures[k]) + "_vs_" + safeName(t_.axes[a].key);
    std::ofstream d = data(base + ".dat");
    for (const Series& s : series) {
      std::vector<std::pair<double, double>> pts;
      for (const Row* r : s.rows)
        if (!std::isnan(r->figures[k])) pts.emplace_back(sweep::valueNumber(r->values[a]), r->figures[k]);
      std::sort(pts.begin(), pts.end());
      d << "# " << s.title << "\n";
      for (const auto& [x, y] : pts) d << num(x) << " " << num(y) << "\n";
      d << "\n\n";
    }
    start(base + ".png", t_.figures[k] + " against " + t_.axes[a].key, t_.axes[a].key, figureLabel(t_, k));
    if (geometric(a)) g_ << "set logscale x\n";
    const bool lines = !random_ || t_.axes[a].kind != "random";
    g_ << keyBelow(series.size()) << "plot ";
    for (std::size_t i = 0; i < series.size(); ++i)
      g_ << (i ? ", \\\n  " : "") << "'" << base << ".dat' index " << i << " using 1:2 with "
         << (lines && !random_ ? "linespoints pt 7 ps 0.7" : "points pt 7 ps 0.6") << " lc rgb '"
         << gnuplot::color(static_cast<int>(i)) << "' title \"" << gnuplot::text(series[i].title) << "\"";
    g_ << "\n";
  }

  /// Figure ky against figure kx over the completed cases, one series per
  /// value of the first grid or zip axis (joined in case order when no
  /// random axis varies).
  void scatter(std::size_t kx, std::size_t ky) {
    std::vector<std::size_t> by;
    for (std::size_t b = 0; b < t_.axes.size() && by.empty(); ++b)
      if (t_.axes[b].kind != "random") by.push_back(b);
    const std::vector<Series> series = groupBy(t_, by);
    if (series.empty()) return;
    const std::string base = safeName(t_.figures[ky]) + "_against_" + safeName(t_.figures[kx]);
    std::ofstream d = data(base + ".dat");
    for (const Series& s : series) {
      d << "# " << s.title << "\n";
      for (const Row* r : s.rows)
        if (!std::isnan(r->figures[kx]) && !std::isnan(r->figures[ky]))
          d << num(r->figures[kx]) << " " << num(r->figures[ky]) << "\n";
      d << "\n\n";
    }
    start(base + ".png", t_.figures[ky] + " against " + t_.figures[kx], figureLabel(t_, kx), figureLabel(t_, ky));
    g_ << keyBelow(series.size()) << "plot ";
    for (std::size_t i = 0; i < series.size(); ++i)
      g_ << (i ? ", \\\n  " : "") << "'" << base << ".dat' index " << i << " using 1:2 with "
         << (random_ ? "points pt 7 ps 0.6" : "linespoints pt 7 ps 0.8") << " lc rgb '"
         << gnuplot::color(static_cast<int>(i)) << "' title \"" << gnuplot::text(series[i].title) << "\"";
    g_ << "\n";
  }

  /// Over the first two numeric grid axes: each cell the mean of the
  /// figure over the completed cases there; failed cases crossed.
  void heatMap(std::size_t k) {
    std::vector<std::size_t> grid;
    for (std::size_t a : numeric_)
      if (t_.axes[a].kind == "grid") grid.push_back(a);
    if (grid.size() < 2) return;
    const std::size_t ax = grid[0], ay = grid[1];
    // The values in order of first appearance (file order of the grid).
    auto levels = [&](std::size_t a) {
      std::vector<std::string> v;
      for (const Row& r : t_.rows)
        if (std::find(v.begin(), v.end(), r.values[a]) == v.end()) v.push_back(r.values[a]);
      return v;
    };
    const auto lx = levels(ax), ly = levels(ay);
    auto pos = [](const std::vector<std::string>& l, const std::string& v) {
      return static_cast<std::size_t>(std::find(l.begin(), l.end(), v) - l.begin());
    };
    std::vector<double> sum(lx.size() * ly.size(), 0.0);
    std::vector<int> count(sum.size(), 0), failed(sum.size(), 0);
    for (const Row& r : t_.rows) {
      const std::size_t c = pos(lx, r.values[ax]) * ly.size() + pos(ly, r.values[ay]);
      if (r.status == "completed" && !std::isnan(r.figures[k])) sum[c] += r.figures[k], ++count[c];
      else if (r.status == "failed") ++failed[c];
    }
    const std::string base = safeName(t_.figures[k]) + "_heatmap";
    std::ofstream d = data(base + ".dat");
    d << "# i j mean\n";
    for (std::size_t i = 0; i < lx.size(); ++i)
      for (std::size_t j = 0; j < ly.size(); ++j)
        if (count[i * ly.size() + j]) d << i << " " << j << " " << num(sum[i * ly.size() + j] / count[i * ly.size() + j]) << "\n";
    d << "\n\n# failed\n";
    bool anyFailed = false;
    for (std::size_t c = 0; c < failed.size(); ++c)
      if (failed[c] && !count[c]) d << c / ly.size() << " " << c % ly.size() << "\n", anyFailed = true;
    if (!anyFailed) d << "NaN NaN\n";
    const bool others = t_.axes.size() > 2;
    start(base + ".png",
          t_.figures[k] + " over " + t_.axes[ax].key + " and " + t_.axes[ay].key +
              (others ? " (mean over the other axes)" : ""),
          t_.axes[ax].key, t_.axes[ay].key);
    auto tics = [&](const char* which, const std::vector<std::string>& l) {
      g_ << "set " << which << " (";
      for (std::size_t i = 0; i < l.size(); ++i) g_ << (i ? ", " : "") << "\"" << gnuplot::text(tick(l[i])) << "\" " << i;
      g_ << ")\n";
    };
    tics("xtics", lx);
    tics("ytics", ly);
    g_ << "set xrange [-0.5:" << lx.size() - 0.5 << "]\nset yrange [-0.5:" << ly.size() - 0.5 << "]\n"
       << "set offsets 0, 0, 0, 0\nunset grid\nset palette rgb 33,13,10\n"
       << "set cblabel \"" << gnuplot::text(figureLabel(t_, k)) << "\"\n" << keyBelow(1)
       << "plot '" << base << ".dat' index 0 using 1:2:(0.5):(0.5):3 with boxxyerror fs solid 1.0 noborder fc palette notitle";
    if (lx.size() * ly.size() <= kMaxLabelledCells)
      g_ << ", \\\n  '' index 0 using 1:2:(sprintf('%.3g', $3)) with labels font 'DejaVu Sans,8' notitle";
    if (anyFailed) g_ << ", \\\n  '' index 1 using 1:2 with points pt 2 ps 2 lc rgb '#000000' title 'failed case'";
    g_ << "\n";
  }

  /// With random axes: histogram and empirical CDF of the figure, one series
  /// per value of the grid and zip axes.
  void distribution(std::size_t k) {
    std::vector<std::size_t> fixed;
    for (std::size_t b = 0; b < t_.axes.size(); ++b)
      if (t_.axes[b].kind != "random") fixed.push_back(b);
    const std::vector<Series> series = groupBy(t_, fixed);
    std::vector<std::vector<double>> values;
    double lo = INFINITY, hi = -INFINITY;
    for (const Series& s : series) {
      std::vector<double> v;
      for (const Row* r : s.rows)
        if (std::isfinite(r->figures[k])) v.push_back(r->figures[k]), lo = std::min(lo, r->figures[k]), hi = std::max(hi, r->figures[k]);
      std::sort(v.begin(), v.end());
      values.push_back(v);
    }
    if (!(lo <= hi)) return;
    if (hi == lo) {  // one value: a bin around it
      const double w = lo == 0 ? 1.0 : 0.05 * std::abs(lo);
      lo -= w, hi += w;
    }
    const double width = (hi - lo) / kHistogramBins;
    const std::string base = safeName(t_.figures[k]);
    {
      std::ofstream h = data(base + "_histogram.dat"), c = data(base + "_cdf.dat");
      for (std::size_t i = 0; i < values.size(); ++i) {
        std::vector<int> bins(kHistogramBins, 0);
        for (double v : values[i]) ++bins[std::min(kHistogramBins - 1, static_cast<int>((v - lo) / width))];
        h << "# " << series[i].title << ": bin centre, cases\n";
        for (int b = 0; b < kHistogramBins; ++b) h << num(lo + (b + 0.5) * width) << " " << bins[b] << "\n";
        h << "\n\n";
        c << "# " << series[i].title << ": value, fraction of cases at or below\n";
        for (std::size_t j = 0; j < values[i].size(); ++j)
          c << num(values[i][j]) << " " << num(double(j + 1) / values[i].size()) << "\n";
        c << "\n\n";
      }
    }
    auto plot = [&](const std::string& file, const char* style) {
      g_ << keyBelow(series.size()) << "plot ";
      for (std::size_t i = 0; i < series.size(); ++i)
        g_ << (i ? ", \\\n  " : "") << "'" << file << "' index " << i << " using 1:2 with " << style << " lw 2 lc rgb '"
           << gnuplot::color(static_cast<int>(i)) << "' title \"" << gnuplot::text(series[i].title) << " ("
           << values[i].size() << " cases)\"";
      g_ << "\n";
    };
    start(base + "_histogram.png", "distribution of " + t_.figures[k], figureLabel(t_, k), "cases per bin");
    g_ << "set yrange [0:*]\n";
    plot(base + "_histogram.dat", "histeps");
    start(base + "_cdf.png", "empirical CDF of " + t_.figures[k], figureLabel(t_, k), "fraction of cases at or below");
    g_ << "set yrange [0:1]\n";
    plot(base + "_cdf.dat", "steps");
  }

  const Table& t_;
  std::string dir_;
  const PlotOptions& o_;
  std::vector<std::size_t> numeric_;
  bool random_ = false;
  std::ostringstream g_;
  std::vector<std::string> pngs_;
};

std::string page(const Table& t, const fs::path& dir, const std::vector<std::string>& pngs) {
  using html::escape;
  std::ostringstream h;
  h << html::pageStart("sweep " + t.name) << "<h1>Sweep " << escape(t.name) << "</h1>\n<p class=\"sub\">"
    << escape(t.sweep_file) << " on " << escape(t.base) << "</p>\n";
  std::map<std::string, int> kinds;
  for (const Row& r : t.rows)
    if (r.status == "failed") ++kinds[r.failure_kind];
  h << "<p>" << t.rows.size() << " cases: <span class=\"ok\">" << t.completed << " completed</span>, "
    << "<span class=\"" << (t.failed ? "bad" : "na") << "\">" << t.failed << " failed</span>";
  for (const auto& [k, n] : kinds) h << " (" << escape(k) << ": " << n << ")";
  h << ", " << t.missing << " not run. Axes: ";
  for (std::size_t a = 0; a < t.axes.size(); ++a)
    h << (a ? ", " : "") << "<code>" << escape(t.axes[a].key) << "</code> (" << t.axes[a].kind << ")";
  h << ". Every case's figures are in <a href=\"sweep.csv\">sweep.csv</a> and <a href=\"sweep.json\">sweep.json</a>.</p>\n";
  if (!pngs.empty()) {
    h << "<h2>Plots</h2>\n<div class=\"grid\">\n";
    for (const std::string& p : pngs)
      h << "<figure><img src=\"plots/" << escape(p) << "\" alt=\"" << escape(p) << "\"><figcaption>" << escape(p)
        << "</figcaption></figure>\n";
    h << "</div>\n";
  }
  h << "<h2>Every figure over the completed cases</h2>\n<table><tr><th>figure</th><th>unit</th><th>min</th><th>max</th></tr>\n";
  for (std::size_t k = 0; k < t.figures.size(); ++k)
    h << "<tr><td>" << escape(t.figures[k]) << "</td><td>" << escape(t.units[k]) << "</td><td class=\"n\">"
      << html::number(t.min[k]) << "</td><td class=\"n\">" << html::number(t.max[k]) << "</td></tr>\n";
  h << "</table>\n<h2>Cases</h2>\n<table><tr><th>case</th><th>status</th>";
  for (const auto& a : t.axes) h << "<th>" << escape(a.key) << "</th>";
  std::vector<std::size_t> shown;
  for (const std::string& f : t.plots)
    if (auto it = std::find(t.figures.begin(), t.figures.end(), f); it != t.figures.end())
      shown.push_back(static_cast<std::size_t>(it - t.figures.begin()));
  for (std::size_t k : shown) h << "<th>" << escape(figureLabel(t, k)) << "</th>";
  h << "<th>rendered</th></tr>\n";
  for (const Row& r : t.rows) {
    const bool ok = r.status == "completed";
    h << "<tr><td><a href=\"" << escape(r.dir) << "/\">" << escape(r.id) << "</a></td><td class=\""
      << (ok ? "ok" : r.status == "failed" ? "bad" : "na") << "\">" << escape(r.status)
      << (r.failure_kind.empty() ? "" : " (" + escape(r.failure_kind) + ")") << "</td>";
    for (const auto& v : r.values) h << "<td>" << escape(v) << "</td>";
    for (std::size_t k : shown) h << "<td class=\"n\">" << html::number(r.figures[k]) << "</td>";
    std::error_code ec;
    h << "<td>";
    if (r.rendered) h << "<a href=\"" << escape(r.dir) << "/report.html\">report</a>";
    if (fs::exists(dir / r.dir / "video.mp4", ec)) h << " <a href=\"" << escape(r.dir) << "/video.mp4\">video</a>";
    h << "</td></tr>\n";
  }
  h << "</table>\n" << html::pageEnd();
  return h.str();
}

}  // namespace

std::vector<std::string> writeSweepReport(const std::string& dir, const PlotOptions& options) {
  const Table t = sweep::loadSweepJson((fs::path(dir) / sweep::kSweepJson).string());
  const fs::path plots = fs::path(dir) / sweep::kSweepPlots;
  std::error_code ec;
  fs::remove_all(plots, ec);
  const std::vector<std::string> pngs = SweepPlots(t, plots.string(), options).write();
  const fs::path report = fs::path(dir) / sweep::kSweepReport;
  {
    std::ofstream out(report);
    if (!out) throw std::runtime_error("cannot write '" + report.string() + "'");
    out << page(t, dir, pngs);
  }
  std::vector<std::string> files{report.string()};
  for (const std::string& p : pngs) files.push_back((plots / p).string());
  return files;
}

}  // namespace cddr::render
