// The plot and page helpers of render/ (plots.cpp, html.cpp), for every
// plot and page of the project (the runs' and the sweep's), so they look
// alike. Internal to render/src/.
#pragma once

#include "cddr/render/plots.hpp"

#include <string>

namespace cddr::render {

namespace gnuplot {
/// The common start of a plot script: pngcairo terminal, grid, key, fonts.
std::string scriptHeader(const PlotOptions& o, double height_factor = 1.0);
/// Runs gnuplot on DIR/script in DIR; throws with gnuplot's stderr.
void run(const std::string& dir, const std::string& script, const PlotOptions& o);
/// Text escaped for a double-quoted string in gnuplot's enhanced mode.
std::string text(const std::string& s);
/// The i-th colour of the palette the run plots use.
const char* color(int i);
}  // namespace gnuplot

// The HTML kit of every page (html.cpp).
namespace html {
/// Text with <, >, & and " escaped.
std::string escape(const std::string& s);
/// "<!DOCTYPE html>..." with the reports' inline CSS, up to <main>.
std::string pageStart(const std::string& title);
std::string pageEnd();
/// A number for a table cell (printf `format`, 4 significant digits by
/// default; n/a for NaN, the infinity sign for infinities).
std::string number(double v, const char* format = "%.4g");
}  // namespace html

}  // namespace cddr::render
