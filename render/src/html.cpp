// The HTML kit of every page of render/ (the run report, the comparison
// page, the sweep's page): escaping, numbers, one style sheet, the page's
// start and end. Self-contained pages: inline CSS, no scripts, no web fonts.
#include "report_parts.hpp"

#include <cmath>
#include <cstdio>

namespace cddr::render::html {
namespace {

const char* kCss = R"(
body{font-family:"DejaVu Sans",Helvetica,Arial,sans-serif;margin:0;color:#222;background:#fafaf7;line-height:1.45}
main{max-width:1200px;margin:0 auto;padding:24px 32px 64px}
h1{font-size:1.7em;margin:.2em 0 .1em}h2{font-size:1.25em;margin-top:2em;border-bottom:1px solid #ccc;padding-bottom:4px}
h3{font-size:1.05em;margin:1.2em 0 .4em}
p.sub{color:#555;margin-top:0}
table{border-collapse:collapse;margin:.5em 0 1em;font-size:.92em;background:#fff}
th,td{border:1px solid #d4d4d0;padding:4px 10px;text-align:left;vertical-align:top}
th{background:#efefea;font-weight:600}td.n{text-align:right;font-variant-numeric:tabular-nums}
.grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(520px,1fr));gap:18px}
.cmp{display:grid;gap:14px}
figure{margin:0;background:#fff;border:1px solid #ddd;padding:8px}
figure img{width:100%;height:auto;display:block}figcaption{font-size:.85em;color:#555;margin-top:4px}
video{max-width:100%;border:1px solid #ccc;background:#000}
.ok{color:#1a7f37;font-weight:600}.bad{color:#b42318;font-weight:600}.na{color:#777}
pre{background:#fff;border:1px solid #ddd;padding:10px;overflow-x:auto;font-size:.85em}
details summary{cursor:pointer;color:#345}
td.fail,th.fail{background:#fdf0ee}figure.fail{border-color:#e8a39b}
)";


}  // namespace

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string number(double v, const char* format) {
  if (!std::isfinite(v)) return std::isnan(v) ? "n/a" : (v > 0 ? "&infin;" : "&minus;&infin;");
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

std::string pageStart(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + escape(title) +
         "</title>\n<style>" + kCss + "</style></head>\n<body><main>\n";
}

std::string pageEnd() { return "</main></body></html>\n"; }

}  // namespace cddr::render::html
