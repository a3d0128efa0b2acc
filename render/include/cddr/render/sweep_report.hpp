// The plots and page of a sweep folder (`cddr sweep`), from its sweep.json
// (scenarios/outputs/sweep_table.hpp), drawn by gnuplot like a run's plots.
#pragma once

#include "cddr/render/plots.hpp"

#include <string>
#include <vector>

namespace cddr::render {

/// DIR/plots/ and DIR/report.html for the sweep in DIR (DIR/sweep.json
/// written). For each figure of the sweep's `plots:`, over the completed
/// cases:
///   <figure>_vs_<axis>.png   the figure against each numeric axis, one line
///                            per value of the other grid and zip axes (at
///                            most 8; points only when random axes vary too)
///   <figure>_heatmap.png     over the first two numeric grid axes (each cell
///                            the mean over the other axes' values), when
///                            there are two
///   <figure>_histogram.png   with random axes: the histogram (20 bins) and
///   <figure>_cdf.png         the empirical CDF, one series per value of the
///                            grid and zip axes (at most 8)
/// and for each [x, y] pair of `scatter:`
///   <y>_against_<x>.png      one point per completed case, one series per
///                            value of the first grid or zip axis
/// plus sweep_plots.gp and its .dat files to redraw them. report.html: the
/// counts, every figure's range over the cases, the plots, and one row per
/// case linking its folder (and its report and video when rendered).
/// Returns the files written (report.html first). Throws on a bad
/// sweep.json or when gnuplot fails.
std::vector<std::string> writeSweepReport(const std::string& sweep_dir, const PlotOptions& options = {});

}  // namespace cddr::render
