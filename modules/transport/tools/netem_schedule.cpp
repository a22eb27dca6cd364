#include "netem_schedule.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace coco::transport {

void ParseNetemParams(const std::string& line, NetemParams* p) {
  std::istringstream in(line);
  std::string item;
  NetemParams out = *p;
  while (in >> item) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("netem: '" + item + "' is not key=value");
    const std::string key = item.substr(0, eq), text = item.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(v >= 0))
      throw std::invalid_argument("netem: " + key + ": '" + text + "' is not a number >= 0");
    if (key == "delay_ms") {
      out.delay_s = v * 1e-3;
    } else if (key == "jitter_ms") {
      out.jitter_s = v * 1e-3;
    } else if (key == "duplicate_pct" || key == "reorder_pct") {
      if (v > 100) throw std::invalid_argument("netem: " + key + ": " + text + " > 100");
      (key == "duplicate_pct" ? out.duplicate : out.reorder) = v / 100.0;
    } else {
      throw std::invalid_argument("netem: unknown key '" + key +
                                  "' (delay_ms, jitter_ms, duplicate_pct, reorder_pct)");
    }
  }
  *p = out;
}

std::string Describe(const NetemParams& p) {
  char b[160];
  std::snprintf(b, sizeof b, "delay_ms=%g jitter_ms=%g duplicate_pct=%g reorder_pct=%g",
                p.delay_s * 1e3, p.jitter_s * 1e3, p.duplicate * 100, p.reorder * 100);
  return b;
}

NetemDecision NetemSchedule::Decide(uint64_t flow, double now_s) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  NetemDecision d;
  d.duplicate = params_.duplicate > 0 && u(rng_) < params_.duplicate;
  if (params_.reorder > 0 && u(rng_) < params_.reorder) {
    d.reordered = true;
    d.release_s = now_s;
    return d;
  }
  const double delay = std::max(0.0, params_.delay_s + params_.jitter_s * (2.0 * u(rng_) - 1.0));
  double& last = last_release_[flow];
  d.release_s = std::max(now_s + delay, last);
  last = d.release_s;
  return d;
}

void NetemSchedule::Prune(double now_s) {
  for (auto it = last_release_.begin(); it != last_release_.end();)
    it = it->second < now_s ? last_release_.erase(it) : std::next(it);
}

}  // namespace coco::transport
