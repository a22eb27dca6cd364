// coco_prior_eval: measures the gateway's room and surface priors against the Housekeep human
// placement distribution (coco_housekeep: coco/housekeep/placement_model.h has the scoring),
// next to the uniform prior, and optionally the toggler against a labelled list. Writes a
// Markdown report (docs/priors.md).
//
//   coco_prior_eval --housekeep /work/shared/housekeep/housekeep_rankings.csv
//                   --config config/coco.yaml [--objects 0] [--out docs/priors.md]
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/housekeep/metrics.h"
#include "coco/housekeep/placement_model.h"
#include "coco/llm/cache.h"
#include "coco/llm/config.h"
#include "coco/llm/gateway.h"
#include "coco/llm/prompts.h"

namespace {

using namespace coco::llm;
using coco::housekeep::ExpectedLogLikelihood;
using coco::housekeep::KlDivergence;
using coco::housekeep::Normalisation;
using coco::housekeep::PlacementModel;
using coco::housekeep::Top1Agreement;

// The two human weightings reported, under the names the report has always used: "range" is
// the library's absolute normalisation, (S + 10N) / (20N).
struct HumanWeights {
  Normalisation norm;
  const char* label;
};
const HumanWeights kHumanWeights[2] = {{Normalisation::kAbsolute, "range"},
                                       {Normalisation::kPositive, "positive"}};

struct Acc {
  double top1 = 0, ell = 0, kl = 0;
  double u_top1 = 0, u_ell = 0, u_kl = 0;
  double h_ell = 0;  // sum h log h (the human prior's own expected log-likelihood)
  int n = 0;
  void Add(const std::vector<double>& h, const std::vector<double>& p) {
    const std::vector<double> u(h.size(), 1.0 / h.size());
    top1 += Top1Agreement(h, p);
    ell += ExpectedLogLikelihood(h, p);
    kl += KlDivergence(h, p);
    // A uniform prior's argmax is a random option: expected agreement = |argmax h| / R.
    const double hmax = *std::max_element(h.begin(), h.end());
    int ties = 0;
    for (double v : h) ties += v >= hmax - 1e-12 ? 1 : 0;
    u_top1 += double(ties) / h.size();
    u_ell += ExpectedLogLikelihood(h, u);
    u_kl += KlDivergence(h, u);
    h_ell += ExpectedLogLikelihood(h, h);
    ++n;
  }
};

std::string Fmt(double v, int prec = 3) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.*f", prec, v);
  return b;
}

std::string Lines(const std::string& name, const Acc& a) {
  const double n = std::max(1, a.n);
  std::ostringstream o;
  o << name << "_top1: " << Fmt(a.top1 / n, 2) << " (uniform " << Fmt(a.u_top1 / n, 2) << ")\n"
    << name << "_mean_loglik: " << Fmt(a.ell / n) << " (uniform " << Fmt(a.u_ell / n)
    << ", human " << Fmt(a.h_ell / n) << ")\n"
    << name << "_kl: " << Fmt(a.kl / n) << " (uniform " << Fmt(a.u_kl / n) << ")\n";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Measure LLM priors against the Housekeep human placement distribution"};
  std::string housekeep, config_path = "config/coco.yaml", out = "docs/priors.md";
  std::string toggle_labels = "modules/llm/data/toggle_labels.yaml";
  int max_objects = 0, surface_rooms = 3;
  std::string splits, split, cache_override;
  bool skip_surfaces = false, skip_toggle = false;
  app.add_option("--housekeep", housekeep, "housekeep_rankings.csv")->required();
  app.add_option("--config", config_path, "config file (section llm)");
  app.add_option("--objects", max_objects, "evaluate the first N objects (0 = all)");
  app.add_option("--out", out, "Markdown report to write ('' = none)");
  app.add_option("--toggle-labels", toggle_labels, "labelled toggler classes (YAML)");
  app.add_flag("--skip-surfaces", skip_surfaces, "room prior only");
  app.add_option("--surface-rooms", surface_rooms,
                 "rooms per object for the surface prior, a fixed seeded subset (0 = all)");
  app.add_option("--cache", cache_override, "cache file (overrides llm.cache_path)");
  app.add_option("--splits", splits, "Housekeep splits.yaml (with --split)");
  app.add_option("--split", split, "evaluate only objects of this split (train|val|test)");
  app.add_flag("--skip-toggle", skip_toggle, "no toggler evaluation");
  CLI11_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_prior_eval", "warn");
    LlmConfig cfg = LoadLlmConfig(config_path);
    if (!cache_override.empty()) cfg.cache_path = cache_override;
    // One model per weighting (the weights are fixed at load time); same rows, same order.
    const PlacementModel hks[2] = {PlacementModel::Load(housekeep, kHumanWeights[0].norm),
                                   PlacementModel::Load(housekeep, kHumanWeights[1].norm)};
    const PlacementModel& hk = hks[0];
    Gateway gw(cfg);
    std::vector<std::string> objects = hk.Objects();
    if (!split.empty()) {
      if (splits.empty()) throw std::runtime_error("--split needs --splits FILE");
      auto sr = coco::core::ConfigReader::FromFile(splits);
      auto os = sr.Section("objects");
      std::vector<std::string> keep;
      os.Get(split, &keep, coco::core::Presence::kRequired);
      std::vector<std::string> kept;
      for (const auto& o : objects)
        if (std::find(keep.begin(), keep.end(), o) != keep.end()) kept.push_back(o);
      objects = kept;
    }
    if (max_objects > 0 && static_cast<size_t>(max_objects) < objects.size())
      objects.resize(static_cast<size_t>(max_objects));
    const std::vector<std::string> rooms = hk.RoomTypes();
    Acc room_acc[2], surf_acc[2];
    int fallbacks = 0, surf_pairs = 0;
    std::string first_fallback;
    const double t0 = coco::core::MonotonicSeconds();
    const auto s0 = gw.stats();
    for (size_t oi = 0; oi < objects.size(); ++oi) {
      const std::string& obj = objects[oi];
      Reply r = gw.Prior(PriorKind::kRoom, obj, rooms);
      if (!r.ok()) {
        ++fallbacks;
        if (first_fallback.empty()) first_fallback = obj + ": " + r.reason;
      }
      for (int k = 0; k < 2; ++k)
        room_acc[k].Add(hks[k].RoomTypeDistribution(obj, rooms), r.distribution);
      if (!skip_surfaces) {
        // A fixed subset of the rooms with >= 2 receptacles, seeded per object (llm.seed).
        std::vector<std::string> srooms;
        for (const std::string& room : rooms)
          if (hk.ReceptaclesInFileOrder(room).size() >= 2) srooms.push_back(room);
        coco::core::Rng rng(coco::core::DeriveSeed(static_cast<uint64_t>(cfg.seed), obj));
        std::shuffle(srooms.begin(), srooms.end(), rng);
        if (surface_rooms > 0 && static_cast<size_t>(surface_rooms) < srooms.size())
          srooms.resize(static_cast<size_t>(surface_rooms));
        for (const std::string& room : srooms) {
          const auto& recs = hk.ReceptaclesInFileOrder(room);
          std::vector<std::string> opts;
          for (const auto& rec : recs) opts.push_back(Humanize(rec) + " in " + Humanize(room));
          Reply s = gw.Prior(PriorKind::kSurface, obj, opts);
          if (!s.ok()) {
            ++fallbacks;
            if (first_fallback.empty()) first_fallback = obj + "/" + room + ": " + s.reason;
          }
          ++surf_pairs;
          for (int k = 0; k < 2; ++k)
            surf_acc[k].Add(hks[k].ReceptacleDistribution(obj, room), s.distribution);
        }
      }
      if ((oi + 1) % 25 == 0)
        std::fprintf(stderr, "[prior_eval] %zu/%zu objects, %.0f s\n", oi + 1, objects.size(),
                     coco::core::MonotonicSeconds() - t0);
    }
    const double secs = coco::core::MonotonicSeconds() - t0;
    const auto s1 = gw.stats();

    // Toggler against the labelled list (always asks the model, whatever toggle_mode says).
    std::string toggle_text;
    if (!skip_toggle && !toggle_labels.empty()) {
      auto lr = coco::core::ConfigReader::FromFile(toggle_labels);
      std::vector<std::string> spread, local;
      lr.Get("spread", &spread, coco::core::Presence::kRequired);
      lr.Get("not_spread", &local, coco::core::Presence::kRequired);
      lr.Finish();
      LlmConfig tc = cfg;
      tc.toggle_mode = "llm";
      Gateway tg(tc);
      int tp = 0, tn = 0, fb = 0;
      double p_sum_spread = 0, p_sum_local = 0;
      for (const auto& c : spread) {
        Reply t = tg.Toggle(c);
        fb += t.ok() ? 0 : 1;
        p_sum_spread += t.value;
        tp += t.ok() && t.value > 0.5 ? 1 : 0;
      }
      for (const auto& c : local) {
        Reply t = tg.Toggle(c);
        fb += t.ok() ? 0 : 1;
        p_sum_local += t.value;
        tn += t.ok() && t.value <= 0.5 ? 1 : 0;
      }
      const double bal = 0.5 * (double(tp) / spread.size() + double(tn) / local.size());
      std::ostringstream o;
      o << "toggle_balanced_accuracy: " << Fmt(bal, 2) << " (chance 0.50; " << spread.size()
        << " spread, " << local.size() << " not spread; " << tp << " and " << tn
        << " right; mean P(true) " << Fmt(p_sum_spread / spread.size(), 2) << " vs "
        << Fmt(p_sum_local / local.size(), 2) << "; fallbacks " << fb << ")\n";
      toggle_text = o.str();
    }

    std::ostringstream rep;
    rep << "objects: " << objects.size() << ", rooms: " << rooms.size()
        << ", (object, room) surface questions: " << surf_pairs << "\n";
    rep << "split: " << (split.empty() ? "all" : split) << ", surface rooms per object: "
        << (surface_rooms > 0 ? std::to_string(surface_rooms) : "all") << "\n";
    rep << "model: " << cfg.model << " at " << cfg.completions_base_url << ", prior_mode "
        << cfg.prior_mode << ", cloze_max_tokens " << cfg.cloze_max_tokens << ", cloze_logprobs "
        << cfg.cloze_logprobs << ", cloze_temperature " << cfg.cloze_temperature << ", prob_floor "
        << cfg.prob_floor << "\n";
    for (int k = 0; k < 2; ++k) {
      rep << "\n[human weights: " << kHumanWeights[k].label << "]\n";
      rep << Lines("room", room_acc[k]);
      if (!skip_surfaces) rep << Lines("surface", surf_acc[k]);
    }
    rep << "\nfallbacks: " << fallbacks << (first_fallback.empty() ? "" : " (first: " + first_fallback + ")")
        << "\nhttp_calls: " << (s1.http_calls - s0.http_calls) << ", cache_hits: "
        << (s1.cache_hits - s0.cache_hits) << ", seconds: " << Fmt(secs, 1) << "\n";
    rep << toggle_text;
    std::cout << rep.str();

    if (!out.empty()) {
      std::ostringstream md;
      md << "# Prior quality against the Housekeep annotations\n\n"
         << "Generated by `coco_prior_eval` (modules/llm/tools/prior_eval.cpp); numbers below are\n"
         << "that tool's output, re-run it to refresh them. See docs/llm.md for the model.\n\n"
         << "    build/bin/coco_prior_eval --housekeep /work/shared/housekeep/housekeep_rankings.csv \\\n"
         << "        --config " << config_path << " --surface-rooms " << surface_rooms
         << (split.empty() ? "" : " --splits " + splits + " --split " + split)
         << (max_objects ? " --objects " + std::to_string(max_objects) : "")
         << "\n\n"
         << "## What is measured\n\n"
         << "- Room prior: for every object, one `Prior(room)` over all " << rooms.size()
         << " Housekeep room types\n  (no subset). Surface prior: for every object, "
         << (surface_rooms > 0 ? std::to_string(surface_rooms) : std::string("all"))
         << " rooms drawn once from the rooms with >= 2 receptacles\n"
         << "  (std::shuffle with mt19937_64 seeded by DeriveSeed(llm.seed, object)), one `Prior(surface)`\n"
         << "  over that room's receptacles written \"receptacle in room\".\n"
         << "- Human distribution (the reference; coco_housekeep, the generator's reader): per\n"
         << "  (object, room) of N receptacles and per annotator, correct rank k scores N-(k-1),\n"
         << "  incorrect rank k (1 = least likely) scores -(N-(k-1)), implausible 0 (a rank beyond N,\n"
         << "  one label of the data, counts as N); summed over the 10 annotators; a receptacle called\n"
         << "  implausible by more than 5 annotators is dropped (weight 0). Summed scores S in\n"
         << "  [-10N, 10N] become weights w: `range` w = (S+10N)/(20N) (the appendix's \"normalised\n"
         << "  to [0,1]\", literal); `positive` w = max(S,0)/(10N) (only net-correct placements).\n"
         << "  P(surface | room) is proportional to w; P(room) to the mean w of the room's kept\n"
         << "  receptacles.\n"
         << "- Metrics, averaged over objects (rooms) or (object, room) pairs (surfaces):\n"
         << "  top-1 = the prior's argmax is a human argmax; mean_loglik = sum_i h_i log p_i [nats]\n"
         << "  (the expected log-likelihood of a human placement); kl = KL(h || p) [nats]. Next to\n"
         << "  each: the uniform prior (its top-1 is the chance a random argmax is a human one) and,\n"
         << "  for mean_loglik, the human distribution itself (its negative entropy, the best possible).\n\n"
         << "## Figures\n\n```\n" << rep.str() << "```\n";
      coco::core::WriteFileAtomic(out, md.str());
      std::cerr << "wrote " << out << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "coco_prior_eval: " << e.what() << "\n";
    return 1;
  }
}
