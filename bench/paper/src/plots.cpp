// Bar charts with 95% CI error bars drawn with OpenCV (no plotting library in the stack).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "coco/bench/bench.h"

namespace coco::bench {

namespace {

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), std::fabs(v) >= 100 ? "%.0f" : "%.1f", v);
  return buf;
}

// A "nice" axis step (1, 2, 5 x 10^k) for about five ticks over `range`.
double NiceStep(double range) {
  if (!(range > 0)) return 1.0;
  const double raw = range / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * p) return m * p;
  return 10.0 * p;
}

int ColourOf(const std::vector<std::string>& methods, const std::string& m) {
  return static_cast<int>(std::find(methods.begin(), methods.end(), m) - methods.begin());
}

}  // namespace

void WriteBarChart(const std::string& path, const std::string& title, const std::string& y_label,
                   const std::vector<Bar>& bars) {
  const int W = 900, H = 560, left = 90, right = 30, top = 60, bottom = 90;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  double lo = 0.0, hi = 0.0;
  for (const auto& b : bars) {
    const double e = std::isfinite(b.error) ? std::fabs(b.error) : 0.0;
    lo = std::min(lo, b.value - e);
    hi = std::max(hi, b.value + e);
  }
  if (hi - lo < 1e-9) hi = lo + 1.0;
  const double step = NiceStep(hi - lo);
  lo = std::floor(lo / step) * step;
  hi = std::ceil(hi / step) * step;
  const int plot_h = H - top - bottom, plot_w = W - left - right;
  auto y_of = [&](double v) { return top + static_cast<int>((hi - v) / (hi - lo) * plot_h); };

  cv::putText(img, title, {left, 35}, font, 0.7, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  cv::putText(img, y_label, {10, top - 12}, font, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  for (double v = lo; v <= hi + 1e-9 * step; v += step) {
    const int y = y_of(v);
    cv::line(img, {left, y}, {W - right, y}, cv::Scalar(225, 225, 225), 1);
    cv::putText(img, Fmt(v), {10, y + 5}, font, 0.45, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  cv::line(img, {left, top}, {left, top + plot_h}, cv::Scalar(0, 0, 0), 1);
  cv::line(img, {left, y_of(0.0)}, {W - right, y_of(0.0)}, cv::Scalar(0, 0, 0), 1);

  const cv::Scalar colours[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214},
                                {189, 103, 148}, {75, 86, 140}, {194, 119, 227}, {127, 127, 127}};
  const int n = static_cast<int>(bars.size());
  const double slot = n ? static_cast<double>(plot_w) / n : plot_w;
  for (int i = 0; i < n; ++i) {
    const Bar& b = bars[i];
    const int cx = left + static_cast<int>((i + 0.5) * slot);
    const int half = std::max(4, static_cast<int>(slot * 0.3));
    const int y0 = y_of(0.0), y1 = y_of(b.value);
    cv::rectangle(img, {cx - half, std::min(y0, y1)}, {cx + half, std::max(y0, y1)},
                  colours[(b.colour >= 0 ? b.colour : i) % 8], cv::FILLED);
    if (std::isfinite(b.error) && b.error > 0) {
      const int ya = y_of(b.value - b.error), yb = y_of(b.value + b.error);
      cv::line(img, {cx, ya}, {cx, yb}, cv::Scalar(0, 0, 0), 2);
      cv::line(img, {cx - 8, ya}, {cx + 8, ya}, cv::Scalar(0, 0, 0), 2);
      cv::line(img, {cx - 8, yb}, {cx + 8, yb}, cv::Scalar(0, 0, 0), 2);
    }
    // The value just past the bar's end, right of the error bar (whose caps reach cx + 8), so
    // the two never overlap.
    const int ty = b.value >= 0 ? std::min(y0, y1) - 6 : std::max(y0, y1) + 16;
    cv::putText(img, Fmt(b.value), {cx + 11, ty}, font, 0.45, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    // Labels under the axis, split at spaces onto up to three lines.
    std::vector<std::string> words;
    std::string w;
    for (char c : b.label + " ") {
      if (c == ' ') {
        if (!w.empty()) words.push_back(w);
        w.clear();
      } else {
        w += c;
      }
    }
    int line = 0;
    std::string cur;
    auto flush = [&] {
      if (cur.empty()) return;
      int base = 0;
      const cv::Size sz = cv::getTextSize(cur, font, 0.45, 1, &base);
      cv::putText(img, cur, {cx - sz.width / 2, top + plot_h + 22 + 18 * line}, font, 0.45,
                  cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      ++line;
      cur.clear();
    };
    for (const auto& word : words) {
      if (!cur.empty() && cur.size() + word.size() > 10) flush();
      cur += (cur.empty() ? "" : " ") + word;
    }
    flush();
  }
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write " + path);
}

std::vector<std::string> WriteFigures(const std::string& dir, const std::vector<EpisodeRow>& rows,
                                      const std::vector<std::string>& layouts,
                                      const std::vector<std::string>& methods, bool adversarial) {
  std::vector<std::string> files;
  const Samples time = Collect(rows, Metric::kTime);
  const Samples replans = Collect(rows, Metric::kReplans);
  auto values = [](const std::map<uint64_t, double>& m) {
    std::vector<double> v;
    for (const auto& kv : m) v.push_back(kv.second);
    return v;
  };
  for (const auto& l : layouts) {
    const auto tl = time.find(l);
    if (tl == time.end()) continue;
    std::vector<Bar> bars;
    for (const auto& m : methods) {
      if (!tl->second.count(m)) continue;
      const MeanCi c = MeanWithCi(values(tl->second.at(m)));
      bars.push_back({DisplayName(m), c.mean, c.half_width, ColourOf(methods, m)});
    }
    const std::string f3 = dir + "/fig3_time_" + l + ".png";
    WriteBarChart(f3, "Cumulative planning + execution time, " + l + " (95% CI)", "time [s]", bars);
    files.push_back(f3);

    // Fig. 4: paired replan difference to MCQA with Co-Model (or the first method present).
    const auto& rl = replans.at(l);
    std::string ref = rl.count("mcqa_comodel") ? "mcqa_comodel" : "";
    for (const auto& m : methods)
      if (ref.empty() && rl.count(m)) ref = m;
    bars.clear();
    for (const auto& m : methods) {
      if (!rl.count(m) || m == ref) continue;
      const MeanCi d = PairedDifference(rl.at(m), rl.at(ref));
      bars.push_back({DisplayName(m), d.mean, d.half_width, ColourOf(methods, m)});
    }
    const std::string f4 = dir + "/fig4_replans_" + l + ".png";
    WriteBarChart(f4, "Extra replans vs " + DisplayName(ref) + ", " + l + " (95% CI)",
                  "replans", bars);
    files.push_back(f4);
  }
  if (adversarial) {
    // Fig. 6: mean replans per method under randomised placements, all layouts pooled.
    std::vector<Bar> bars;
    for (const auto& m : methods) {
      std::vector<double> v;
      for (const auto& r : rows)
        if (r.method == m) v.push_back(r.replans);
      if (v.empty()) continue;
      const MeanCi c = MeanWithCi(v);
      bars.push_back({DisplayName(m), c.mean, c.half_width, ColourOf(methods, m)});
    }
    std::string ls;
    for (const auto& l : layouts) ls += (ls.empty() ? "" : ",") + l;
    const std::string f6 = dir + "/fig6_adversarial.png";
    WriteBarChart(f6, "Replans, adversarial placements (" + ls + ", 95% CI)", "replans", bars);
    files.push_back(f6);
  }
  return files;
}

}  // namespace coco::bench
