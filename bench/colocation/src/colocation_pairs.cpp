#include "coco/bench/colocation_pairs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "coco/core/util.h"

namespace coco::bench {

std::vector<estimator::PairSample> CollectPairs(const generator::GeneratorData& data,
                                                const generator::GeneratorConfig& cfg,
                                                const PairOptions& o,
                                                const SimilarityFn& similarity,
                                                std::set<std::string>* classes_seen) {
  std::vector<estimator::PairSample> out;
  std::map<std::pair<std::string, std::string>, double> memo;
  auto wanted = [&](const std::string& c) {
    return (o.allowed.empty() || o.allowed.count(c)) && !o.exclude.count(c);
  };
  for (const auto& l : o.layouts) {
    const auto spec = generator::LayoutSpec::Parse(l);
    for (int i = 0; i < o.households; ++i) {
      const uint64_t hs = core::DeriveSeed(o.seed, "colocation/" + l + ":" + std::to_string(i));
      const core::Household h = generator::Generate(data.model, data.Splits(), cfg, spec, hs);
      const int S = static_cast<int>(h.surfaces.size()), R = static_cast<int>(h.rooms.size());
      for (size_t a = 0; a < h.objects.size(); ++a)
        for (size_t b = a + 1; b < h.objects.size(); ++b) {
          const auto& oa = h.objects[a];
          const auto& ob = h.objects[b];
          if (oa.cls == ob.cls || !wanted(oa.cls) || !wanted(ob.cls)) continue;
          if (!o.require_one.empty() && !o.require_one.count(oa.cls) &&
              !o.require_one.count(ob.cls))
            continue;
          const auto key = oa.cls < ob.cls ? std::make_pair(oa.cls, ob.cls)
                                           : std::make_pair(ob.cls, oa.cls);
          auto it = memo.find(key);
          if (it == memo.end()) it = memo.emplace(key, similarity(key.first, key.second)).first;
          if (classes_seen) {
            classes_seen->insert(oa.cls);
            classes_seen->insert(ob.cls);
          }
          estimator::PairSample p;
          p.raw = it->second;
          p.same_surface = oa.surface == ob.surface;
          const int sa = h.SurfaceIndex(oa.surface), sb = h.SurfaceIndex(ob.surface);
          p.same_room = h.RoomOfSurface(sa) == h.RoomOfSurface(sb);
          p.surfaces = S;
          p.rooms = R;
          out.push_back(p);
        }
    }
  }
  return out;
}

void WriteColocationPlot(const std::string& path, const std::string& title,
                         const estimator::ColocationMap& m,
                         const std::vector<estimator::PairSample>& pairs_in, int bins) {
  // Per-bin raw estimates (before pooling and clamping), as the fit computes them.
  std::vector<estimator::PairSample> pairs = pairs_in;
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const auto& a, const auto& b) { return a.raw < b.raw; });
  struct Dot {
    double raw, s, r;
  };
  std::vector<Dot> dots;
  const size_t n = pairs.size();
  for (int b = 0; b < bins && n > 0; ++b) {
    const size_t lo = n * b / bins, hi = n * (b + 1) / bins;
    if (hi <= lo) continue;
    double raw = 0, s = 0, r = 0;
    for (size_t i = lo; i < hi; ++i) {
      const auto& p = pairs[i];
      raw += p.raw;
      const double us = 1.0 / p.surfaces, ur = 1.0 / std::max(1, p.rooms);
      s += ((p.same_surface ? 1.0 : 0.0) - us) / (1.0 - us);
      r += p.rooms > 1 ? ((p.same_room ? 1.0 : 0.0) - ur) / (1.0 - ur) : 0.0;
    }
    const double k = static_cast<double>(hi - lo);
    dots.push_back({raw / k, s / k, r / k});
  }
  const int W = 900, H = 560, left = 90, right = 30, top = 60, bottom = 80;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  double x0 = m.raw.front(), x1 = m.raw.back(), y0 = -0.2, y1 = 0.5;
  for (const auto& d : dots) {
    x0 = std::min(x0, d.raw);
    x1 = std::max(x1, d.raw);
    y0 = std::min({y0, d.s, d.r});
    y1 = std::max({y1, d.s, d.r});
  }
  for (double v : m.surface) y1 = std::max(y1, v);
  for (double v : m.room) y1 = std::max(y1, v);
  if (!(x1 > x0)) x1 = x0 + 1.0;
  y0 = std::floor(y0 * 10) / 10;
  y1 = std::ceil(y1 * 10) / 10;
  const int pw = W - left - right, ph = H - top - bottom;
  auto X = [&](double v) { return left + static_cast<int>((v - x0) / (x1 - x0) * pw); };
  auto Y = [&](double v) { return top + static_cast<int>((y1 - v) / (y1 - y0) * ph); };
  cv::putText(img, title, {left, 35}, font, 0.65, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  char buf[64];
  for (double v = y0; v <= y1 + 1e-9; v += 0.1) {
    cv::line(img, {left, Y(v)}, {W - right, Y(v)},
             std::abs(v) < 1e-9 ? cv::Scalar(150, 150, 150) : cv::Scalar(228, 228, 228), 1);
    std::snprintf(buf, sizeof(buf), "%.1f", v);
    cv::putText(img, buf, {left - 45, Y(v) + 5}, font, 0.45, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  for (int k = 0; k <= 5; ++k) {
    const double v = x0 + (x1 - x0) * k / 5.0;
    std::snprintf(buf, sizeof(buf), "%.2f", v);
    cv::putText(img, buf, {X(v) - 18, H - bottom + 22}, font, 0.45, cv::Scalar(60, 60, 60), 1,
                cv::LINE_AA);
  }
  cv::putText(img, "raw similarity", {left + pw / 2 - 60, H - 25}, font, 0.5,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, "sim'", {10, top - 12}, font, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  const cv::Scalar blue(180, 90, 30), orange(40, 130, 240);
  for (size_t i = 1; i < m.raw.size(); ++i) {
    cv::line(img, {X(m.raw[i - 1]), Y(m.surface[i - 1])}, {X(m.raw[i]), Y(m.surface[i])}, blue, 2,
             cv::LINE_AA);
    cv::line(img, {X(m.raw[i - 1]), Y(m.room[i - 1])}, {X(m.raw[i]), Y(m.room[i])}, orange, 2,
             cv::LINE_AA);
  }
  for (const auto& d : dots) {
    cv::circle(img, {X(d.raw), Y(d.s)}, 4, blue, cv::FILLED, cv::LINE_AA);
    cv::circle(img, {X(d.raw), Y(d.r)}, 4, orange, 1, cv::LINE_AA);
  }
  cv::putText(img, "surface: fit (line), bins (dots)", {W - right - 330, top + 20}, font, 0.45,
              blue, 1, cv::LINE_AA);
  cv::putText(img, "room: fit (line), bins (circles)", {W - right - 330, top + 40}, font, 0.45,
              orange, 1, cv::LINE_AA);
  std::vector<uchar> png;
  if (!cv::imencode(".png", img, png)) throw std::runtime_error(path + ": PNG encoding failed");
  core::WriteFileAtomic(path, std::string(png.begin(), png.end()));
}

}  // namespace coco::bench
