// The whole pipeline on tiny synthetic runs: video written and decoded back
// with libavformat, PNG frames, plots and reports (and every file the HTML
// references), the NoOp backend without GL, and input errors.
#include "synthetic_run.hpp"

#include <cddr/render/png_io.hpp>
#include <cddr/render/render.hpp>

#include <gtest/gtest.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using namespace cddr::render;
namespace t = cddr::render::test;

namespace {

struct Decoded {
  int frames = 0;
  double fps = 0, duration_s = 0;
  int width = 0, height = 0;
  std::string codec;
};

/// Decode every frame of the first video stream (independently of the writer).
Decoded decodeVideo(const std::string& path) {
  Decoded d;
  AVFormatContext* fmt = nullptr;
  if (avformat_open_input(&fmt, path.c_str(), nullptr, nullptr) < 0) throw std::runtime_error("cannot open " + path);
  avformat_find_stream_info(fmt, nullptr);
  const int si = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (si < 0) throw std::runtime_error("no video stream in " + path);
  AVStream* st = fmt->streams[si];
  d.fps = av_q2d(st->avg_frame_rate);
  d.duration_s = st->duration * av_q2d(st->time_base);
  d.width = st->codecpar->width;
  d.height = st->codecpar->height;
  const AVCodec* codec = avcodec_find_decoder(st->codecpar->codec_id);
  d.codec = codec->name;
  AVCodecContext* dec = avcodec_alloc_context3(codec);
  avcodec_parameters_to_context(dec, st->codecpar);
  avcodec_open2(dec, codec, nullptr);
  AVPacket* pkt = av_packet_alloc();
  AVFrame* fr = av_frame_alloc();
  auto receive = [&] {
    while (avcodec_receive_frame(dec, fr) == 0) ++d.frames;
  };
  while (av_read_frame(fmt, pkt) >= 0) {
    if (pkt->stream_index == si) {
      avcodec_send_packet(dec, pkt);
      receive();
    }
    av_packet_unref(pkt);
  }
  avcodec_send_packet(dec, nullptr);
  receive();
  av_frame_free(&fr);
  av_packet_free(&pkt);
  avcodec_free_context(&dec);
  avformat_close_input(&fmt);
  return d;
}

/// Every src="..." and href="..." of an HTML file that is a relative path.
std::vector<std::string> references(const std::string& html_path) {
  std::ifstream in(html_path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string html = ss.str();
  std::vector<std::string> out;
  const std::regex re("(?:src|href)=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), re); it != std::sregex_iterator(); ++it) {
    const std::string ref = (*it)[1];
    if (ref.find("://") == std::string::npos && ref[0] != '#') out.push_back(ref);
  }
  return out;
}

void expectNonEmpty(const fs::path& p) {
  ASSERT_TRUE(fs::exists(p)) << p << " missing";
  EXPECT_GT(fs::file_size(p), 100u) << p << " is (nearly) empty";
}

}  // namespace

TEST(Video, DecodesBackWithTheScenariosFrameCountRateAndDuration) {
  t::SyntheticRun p;   // 0.5 s at 30 fps, 128x96
  const auto dir = t::makeRun(t::scratchDir("video"), p);
  RenderOptions o;
  o.plots = o.report = false;
  std::vector<double> progress;
  o.progress = [&](const std::string& stage, double f) { if (stage == "frames") progress.push_back(f); };
  const auto r = renderRun(dir, o);
  const int expected = frameCount(0, p.duration_s, p.fps);   // 16: t = 0, 1/30, ..., 0.5
  EXPECT_EQ(r.frames_written, expected);
  ASSERT_EQ(r.video_path, dir + "/video.mp4");
  const Decoded d = decodeVideo(r.video_path);
  EXPECT_EQ(d.codec, "h264");
  EXPECT_EQ(d.width, p.width);
  EXPECT_EQ(d.height, p.height);
  EXPECT_EQ(d.frames, expected) << "decoded frames (libx264 drops the last one when packet durations are 0)";
  // Rates and durations are rationals in the container; 1e-6 is rounding.
  constexpr double kRateTol = 1e-6;
  EXPECT_NEAR(d.fps, p.fps, kRateTol);
  // Duration = frames / fps exactly when every packet has its duration.
  const double kDurationTol_s = 1e-3;
  EXPECT_NEAR(d.duration_s, expected / p.fps, kDurationTol_s)
      << "expected " << expected << " frames / " << p.fps << " fps";
  ASSERT_EQ(int(progress.size()), expected);
  EXPECT_DOUBLE_EQ(progress.back(), 1.0);
}

TEST(Pipeline, NoOpBackendRunsEverythingWithoutGL) {
  t::SyntheticRun p;
  p.duration_s = 0.2;
  const auto dir = t::makeRun(t::scratchDir("noop"), p);
  RenderOptions o;
  o.backend = RenderOptions::Backend::NoOp;
  o.keep_frames = true;
  const auto r = renderRun(dir, o);
  const int n = frameCount(0, 0.2, p.fps);
  EXPECT_EQ(r.frames_written, n);
  EXPECT_EQ(decodeVideo(dir + "/video.mp4").frames, n);
  for (int k : {0, n - 1}) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", k);
    const Frame f = readPng(dir + "/frames/" + name);
    EXPECT_EQ(f.width, p.width);
    EXPECT_EQ(f.height, p.height);
  }
  char past[32];
  std::snprintf(past, sizeof past, "frame_%05d.png", n);
  EXPECT_FALSE(fs::exists(dir + "/frames/" + past)) << "one PNG per frame, no more";
  for (const auto& f : r.files) expectNonEmpty(f);
}

TEST(Reports, RunReportAndPlotsExistAndEveryReferenceResolves) {
  t::SyntheticRun p;
  p.duration_s = 0.2;
  const auto dir = t::makeRun(t::scratchDir("report"), p);
  RenderOptions o;
  o.backend = RenderOptions::Backend::NoOp;
  const auto r = renderRun(dir, o);
  for (const char* f : {"reference_position.png", "reference_acceleration.png", "tracking_error.png",
                        "virtual_force.png", "cable_tensions.png", "motor_torques.png", "path.png"})
    expectNonEmpty(fs::path(dir) / "plots" / f);
  ASSERT_EQ(r.report_path, dir + "/report.html");
  expectNonEmpty(r.report_path);
  const auto refs = references(r.report_path);
  std::set<std::string> kinds;
  for (const auto& ref : refs) {
    EXPECT_TRUE(fs::exists(fs::path(dir) / ref)) << "report.html references missing file " << ref;
    kinds.insert(fs::path(ref).extension().string());
  }
  EXPECT_TRUE(kinds.count(".png")) << "report shows the plots";
  EXPECT_TRUE(kinds.count(".mp4")) << "report shows the video";
  std::ifstream in(r.report_path);
  std::stringstream html;
  html << in.rdbuf();
  EXPECT_EQ(html.str().find("http"), std::string::npos) << "report must be readable offline (no external URLs)";
  EXPECT_NE(html.str().find("<video"), std::string::npos);
}

TEST(Reports, PaperFigureNumbersAppearOnlyForThePapersCases) {
  // A user's robot (not the paper's: 5 kg) gets plain captions; the paper's
  // 3-cable feedforward case gets its figure numbers (Figs. 8-11a, ...).
  RenderOptions o;
  o.backend = RenderOptions::Backend::NoOp;
  auto reportOf = [&](const t::SyntheticRun& p, const std::string& name) {
    const auto r = renderRun(t::makeRun(t::scratchDir(name), p), o);
    std::ifstream in(r.report_path);
    std::stringstream html;
    html << in.rdbuf();
    return html.str();
  };
  t::SyntheticRun mine = t::paperCase(3, true, "my_robot");
  mine.overrides.push_back("robot.mass=5.0");
  mine.duration_s = 0.2;
  const t::SyntheticRun paper = t::paperCase(3, true, "paper3");  // 1 s: the paper's duration
  const std::string a = reportOf(mine, "report_mine"), b = reportOf(paper, "report_paper");
  EXPECT_EQ(a.find("Fig. "), std::string::npos) << "a user's robot's report cites the paper's figures";
  EXPECT_EQ(a.find("Figs. "), std::string::npos);
  EXPECT_NE(b.find("Tracking error e = X<sub>R</sub> &minus; X (Figs. 8&ndash;11a)"), std::string::npos)
      << "the paper's case keeps its figure numbers";
}

TEST(Reports, ComparisonPageOverlaysRunsAndQuotesThePaper) {
  // The paper's 3-cable case with and without feedforward (the statements
  // are shown for paper cases only; test_render_compare covers the rest).
  t::SyntheticRun a = t::paperCase(3, true, "three_ff"), b = t::paperCase(3, false, "three_noff");
  b.error_scale_m = 0.02;
  const auto da = t::makeRun(t::scratchDir("cmp_a"), a);
  const auto db = t::makeRun(t::scratchDir("cmp_b"), b);
  const auto out = t::scratchDir("cmp_out");
  fs::remove_all(out);
  const auto files = writeComparisonReport(out.string(), {da, db});
  ASSERT_FALSE(files.empty());
  EXPECT_EQ(files[0], (out / "index.html").string());
  for (const auto& f : files) expectNonEmpty(f);
  for (const char* f : {"error_x.png", "error_y.png", "error_norm.png"}) expectNonEmpty(out / "plots" / f);
  for (const auto& ref : references(files[0]))
    EXPECT_TRUE(fs::exists(out / ref)) << "index.html references missing file " << ref;
  std::ifstream in(files[0]);
  std::stringstream html;
  html << in.rdbuf();
  EXPECT_NE(html.str().find("nearly in half"), std::string::npos) << "the paper's statement is quoted";
  // Synthetic: without/with peak ratio 2 -> the statement agrees.
  EXPECT_NE(html.str().find("peak without / with = 2.00"), std::string::npos);
}

TEST(Errors, MissingOrBadInputNamesTheFile) {
  const auto dir = t::scratchDir("bad");
  fs::remove_all(dir);
  fs::create_directories(dir);
  try {
    renderRun(dir.string(), {});
    FAIL() << "expected an error for an empty run directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / cddr::runfiles::kScene).string()), std::string::npos) << e.what();
  }
  t::SyntheticRun p;
  p.duration_s = 0.1;
  t::makeRun(dir, p);
  std::ofstream(dir / "timeseries.csv", std::ios::app) << "0.2,oops\n";
  try {
    renderRun(dir.string(), {});
    FAIL() << "expected an error for a short row";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("timeseries.csv"), std::string::npos) << m;
    EXPECT_NE(m.find("line 103"), std::string::npos) << m;   // header + 101 rows, then the bad one
  }
}

namespace {
std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
/// Plots and report (NoOp backend, no video): the parts that read the
/// pre-flight fields.
RenderResult plotsAndReport(const std::string& dir) {
  RenderOptions o;
  o.backend = RenderOptions::Backend::NoOp;
  o.video = false;
  return renderRun(dir, o);
}
}  // namespace

TEST(Reports, RunReportStatesTheFailedPreflightAndShowsTheLimitsPlot) {
  t::SyntheticRun p;
  p.duration_s = 0.2;
  p.overrides = {"trajectory.type=lines", "trajectory.points=[[0, 0], [0.1, 0], [0.1, 0.1]]"};
  p.preflight = "failed";
  p.preflight_failure = "wrench at t = 0.123 s, X_R = (0.1, 0.2) m <tension 0.4 N>";
  p.preflight_failed_fraction = 0.025;
  p.preflight_first_failure_s = 0.123;
  p.preflight_intervals = {{0.123, 0.15}, {0.17, 0.18}};
  const auto dir = t::makeRun(t::scratchDir("report_preflight"), p);
  const auto r = plotsAndReport(dir);
  const std::string html = readText(r.report_path);
  // In the summary section, with the failure text (HTML-escaped) and the
  // fraction in percent.
  const std::size_t summary = html.find("<h2>Summary</h2>"), plots = html.find("<h2>Plots</h2>");
  const std::size_t stated = html.find("Pre-flight check failed:");
  ASSERT_NE(stated, std::string::npos) << html;
  EXPECT_GT(stated, summary);
  EXPECT_LT(stated, plots) << "in the summary section, before the plots";
  EXPECT_NE(html.find("wrench at t = 0.123 s, X_R = (0.1, 0.2) m &lt;tension 0.4 N&gt;"), std::string::npos);
  EXPECT_NE(html.find("Failing fraction: 2.5&nbsp;%"), std::string::npos);
  EXPECT_NE(html.find("the first at t = 0.123&nbsp;s"), std::string::npos);
  EXPECT_NE(html.find("The 2 failing stretches are shaded grey"), std::string::npos);
  EXPECT_NE(html.find("src=\"plots/reference_limits.png\""), std::string::npos) << "the limits plot is shown";
  for (const auto& ref : references(r.report_path))
    EXPECT_TRUE(fs::exists(fs::path(dir) / ref)) << "report.html references missing file " << ref;
  EXPECT_NE(html.find("lines, 3 points"), std::string::npos) << "the parameters describe the trajectory";
}

TEST(Reports, PassedAndNotRunPreflightAreStatedAndOlderRunsStillRender) {
  t::SyntheticRun ok;
  ok.duration_s = 0.2;
  ok.preflight = "ok";
  const auto dir_ok = t::makeRun(t::scratchDir("report_preflight_ok"), ok);
  const std::string html_ok = readText(plotsAndReport(dir_ok).report_path);
  EXPECT_NE(html_ok.find("Pre-flight check passed"), std::string::npos);
  EXPECT_EQ(html_ok.find("Pre-flight check failed"), std::string::npos);
  EXPECT_EQ(html_ok.find("reference_limits.png"), std::string::npos) << "a circle has no limits plot";

  // summary.json from before the pre-flight check: none of its keys.
  t::SyntheticRun old;
  old.duration_s = 0.2;
  old.pre_preflight_summary = true;
  const auto dir_old = t::makeRun(t::scratchDir("report_preflight_old"), old);
  ASSERT_EQ(readText(dir_old + "/summary.json").find("preflight"), std::string::npos);
  const auto sum = loadSummary(dir_old + "/summary.json");
  EXPECT_EQ(sum.preflight, "");
  EXPECT_TRUE(sum.preflight_intervals.empty());
  EXPECT_TRUE(std::isnan(sum.preflight_first_failure_s));
  const auto r = plotsAndReport(dir_old);
  const std::string html_old = readText(r.report_path);
  EXPECT_NE(html_old.find("Pre-flight check: not run"), std::string::npos);
  for (const char* f : {"tracking_error.png", "path.png"}) expectNonEmpty(fs::path(dir_old) / "plots" / f);

  // Only a summary without any pre-flight key is an older run: with
  // `preflight` there, a missing pre-flight key is still an error.
  auto partial = nlohmann::ordered_json::parse(readText(dir_ok + "/summary.json"));
  partial.erase("preflight_intervals");
  try {
    cddr::runfiles::parseSummary(partial.dump(2), "partial.json");
    FAIL() << "expected a missing-key error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing key 'preflight_intervals'"), std::string::npos) << e.what();
  }
}

TEST(Reports, PlatformRunShowsItsOrientationAndMomentPlotsAndGeometry) {
  t::SyntheticRun p;
  p.duration_s = 0.2;
  p.attachments = {{-0.06, -0.04}, {0.06, -0.04}, {0.0, 0.05}};
  const auto dir = t::makeRun(t::scratchDir("report_platform"), p);
  const auto r = plotsAndReport(dir);
  const std::string html = readText(r.report_path);
  for (const char* png : {"orientation.png", "orientation_error.png", "moment.png"}) {
    EXPECT_NE(html.find(std::string("src=\"plots/") + png + "\""), std::string::npos) << png << " shown";
    expectNonEmpty(fs::path(dir) / "plots" / png);
  }
  EXPECT_NE(html.find("platform attachments b<sub>i</sub>"), std::string::npos);
  EXPECT_NE(html.find("b3 (0, 0.05)"), std::string::npos) << "the scenario's attachments, as the run described them";
  EXPECT_NE(html.find("K<sub>P</sub> [2000, 2000, 50]"), std::string::npos) << "per-axis gains";
  EXPECT_NE(html.find("on a rigid platform"), std::string::npos);
  for (const auto& ref : references(r.report_path))
    EXPECT_TRUE(fs::exists(fs::path(dir) / ref)) << "report.html references missing file " << ref;
  // A point-mass run's report has none of them.
  t::SyntheticRun pm;
  pm.duration_s = 0.2;
  const auto dir_pm = t::makeRun(t::scratchDir("report_point_mass"), pm);
  const std::string html_pm = readText(plotsAndReport(dir_pm).report_path);
  for (const char* what : {"orientation.png", "moment.png", "rigid platform", "platform attachments", "&theta;"})
    EXPECT_EQ(html_pm.find(what), std::string::npos) << what;
}
