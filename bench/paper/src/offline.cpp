// The coco_bench modes that run no episodes: --prior-ranks and --fit-calibration.
#include <iostream>
#include <map>

#include "coco/bench/runner.h"
#include "coco/core/camera.h"
#include "coco/core/cli.h"
#include "coco/core/util.h"
#include "coco/estimator/estimator.h"
#include "coco/housekeep/metrics.h"
#include "coco/llm/calibration.h"
#include "coco/llm/gateway.h"
#include "coco/llm/prior_data.h"

namespace coco::bench {

// --prior-ranks: no episodes. For each household, the initial belief each method's prior
// gives (the estimator's own initialisation) and the rank of the true surface in it: the looks
// an idealised search (perfect looks, surfaces in belief order, ties broken at random) needs.
// Fast enough to choose a prior on val households before running the benchmark.
int PriorRanks(const coco::stack::StackConfig& cfg, const coco::generator::GeneratorData& data,
               const coco::generator::GeneratorConfig& gcfg,
               const std::vector<std::string>& layouts, const std::vector<std::string>& methods,
               int problems, uint64_t seed, bool adversarial, int64_t max_fallbacks) {
  coco::llm::Gateway gateway(cfg.llm);
  struct Acc {
    double rank = 0, uniform = 0;
    int n = 0;
  };
  std::map<std::string, std::map<std::string, Acc>> acc;  // method -> layout -> ranks
  for (const auto& l : layouts)
    for (int i = 0; i < problems; ++i) {
      const uint64_t hs = coco::core::DeriveSeed(seed, l + ":" + std::to_string(i));
      const auto truth = coco::generator::Generate(
          data.model, data.Splits(), gcfg, coco::generator::LayoutSpec::Parse(l), hs, adversarial);
      const auto known = truth.KnownLayout();
      const std::string target = truth.task.target;
      const int t = truth.SurfaceIndex(truth.objects[truth.ObjectIndex(target)].surface);
      for (const auto& m : methods) {
        const auto spec = coco::estimator::ParseMethod(RunsAs(m));
        const auto answers = AnswersFor(m, truth, &gateway, &data.model, data.Splits(), gcfg,
                                        cfg.prior.room_from_surfaces);
        coco::estimator::SemanticInputs in;
        for (const auto& q : coco::estimator::RequiredQueries(known, {target}, spec))
          if (q.kind == coco::estimator::QueryKind::kPriorRoom ||
              q.kind == coco::estimator::QueryKind::kPriorSurface)
            coco::estimator::StoreAnswer(q, answers(q, nullptr), &in);
        coco::core::FrustumVisibility vis(cfg.camera);
        coco::estimator::EstimatorConfig ec = cfg.estimator;
        ec.method = RunsAs(m);
        ec.num_particles = 1;  // only the discrete prior is read
        coco::estimator::Estimator est(known, ec, cfg.camera, &vis, 1);
        est.Initialize({target}, in);
        const auto b = est.Export().objects.at(0);
        std::vector<double> joint(known.surfaces.size());
        for (size_t s = 0; s < joint.size(); ++s)
          joint[s] = b.SurfaceJoint(known, static_cast<int>(s));
        Acc& a = acc[m][l];
        a.rank += coco::housekeep::SearchLooks(joint, t, 0.5);
        a.uniform += 0.5 * (static_cast<double>(known.surfaces.size()) + 1.0);
        ++a.n;
      }
    }
  if (max_fallbacks >= 0 && gateway.stats().fallbacks > max_fallbacks) {
    std::cerr << "coco_bench: --prior-ranks: " << gateway.stats().fallbacks
              << " LLM fallback answers, more than --max-fallbacks " << max_fallbacks
              << ": the model servers at " << cfg.llm.completions_base_url << " and "
              << cfg.llm.embeddings_base_url << " did not answer; no table written\n";
    return coco::core::kExitFailed;
  }
  std::cout << "| method |";
  for (const auto& l : layouts) std::cout << " " << l << " |";
  std::cout << " mean saving |\n|---|";
  for (size_t i = 0; i <= layouts.size(); ++i) std::cout << "---|";
  std::cout << "\n";
  for (const auto& m : methods) {
    std::cout << "| " << coco::bench::DisplayName(m) << " |";
    double saving = 0;
    for (const auto& l : layouts) {
      const Acc& a = acc[m][l];
      const double r = a.rank / a.n, u = a.uniform / a.n;
      const double layout_saving = 1.0 - (r - 1.0) / (u - 1.0);  // of the avoidable looks
      saving += layout_saving;
      char buf[64];
      std::snprintf(buf, sizeof(buf), " %.2f (%.0f%%) |", r, 100.0 * layout_saving);
      std::cout << buf;
    }
    char buf[32];
    std::snprintf(buf, sizeof(buf), " %.0f%% |\n", 100.0 * saving / layouts.size());
    std::cout << buf;
  }
  std::cerr << "coco_bench: prior ranks over " << problems << " households per layout; cells are "
            << "the mean looks an idealised search needs (saving of avoidable looks vs uniform)\n";
  return 0;
}

// --fit-calibration: fits the prior calibration (coco/llm/calibration.h) of the configured
// model for generated households, on households whose targets come from the val split: per
// household the model's answers to the estimator's own room and surface questions, the train
// split's base rate over the same options, and the true room (room level) and the true
// surface among its room's surfaces (surface level: the estimator keeps bel(x_s | x_r)).
int FitCalibration(const coco::stack::StackConfig& cfg, const coco::generator::GeneratorData& data,
                   const coco::generator::GeneratorConfig& gcfg,
                   const std::vector<std::string>& layouts, int problems, uint64_t seed,
                   const std::string& out, const std::string& command) {
  coco::llm::LlmConfig mc = cfg.llm;
  mc.prior.source = "model";  // the model's answer as it is; the base rate from the data
  coco::llm::Gateway gw(mc);
  const auto pd = coco::llm::PriorData::Load(mc.prior_data_csv, mc.prior_data_splits,
                                             mc.prior_data_split, mc.prior_data_normalisation);
  // Per household: the model's answers and the base rates, kept until the surface level is
  // fitted (the room level is fitted with the calibrated surface answer's room masses when
  // prior.room_from_surfaces is on, as the estimator then combines them).
  struct Household {
    std::vector<double> room_model, room_base, surface_model, surface_base;
    std::vector<int> room_of_surface;
    int true_room = 0, true_surface = 0;
  };
  std::vector<Household> hh;
  int fallbacks = 0;
  std::string first_fallback;
  const auto spec = coco::estimator::ParseMethod("mcqa");
  for (const auto& l : layouts) {
    for (int i = 0; i < problems; ++i) {
      const uint64_t hs = coco::core::DeriveSeed(seed, l + ":" + std::to_string(i));
      const auto truth = coco::generator::Generate(
          data.model, data.Splits(), gcfg, coco::generator::LayoutSpec::Parse(l), hs, false);
      const auto known = truth.KnownLayout();
      const std::string target = truth.task.target;
      Household h;
      h.true_surface = truth.SurfaceIndex(truth.objects[truth.ObjectIndex(target)].surface);
      h.true_room = truth.RoomOfSurface(h.true_surface);
      for (int s = 0; s < static_cast<int>(known.surfaces.size()); ++s)
        h.room_of_surface.push_back(known.RoomOfSurface(s));
      for (const auto& q : coco::estimator::RequiredQueries(known, {target}, spec)) {
        const bool room = q.kind == coco::estimator::QueryKind::kPriorRoom;
        if (!room && q.kind != coco::estimator::QueryKind::kPriorSurface) continue;
        const coco::llm::Reply r =
            gw.ModelPrior(room ? coco::llm::PriorKind::kRoom : coco::llm::PriorKind::kSurface,
                          q.object, q.options);
        if (r.status == coco::llm::ReplyStatus::kError)
          throw std::runtime_error("--fit-calibration: " + q.object + ": " + r.reason);
        if (!r.ok() && fallbacks++ == 0) first_fallback = q.object + ": " + r.reason;
        (room ? h.room_model : h.surface_model) = r.distribution;
        (room ? h.room_base : h.surface_base) =
            room ? pd->RoomBaseRate(q.options) : pd->SurfaceBaseRate(q.options);
      }
      hh.push_back(std::move(h));
    }
    std::cerr << "coco_bench: --fit-calibration: " << l << " done (" << hh.size()
              << " households so far)\n";
  }
  if (fallbacks > 0)
    std::cerr << "coco_bench: --fit-calibration: " << fallbacks
              << " fallback answers (first: " << first_fallback << "); is the model server up?\n";
  const bool from_surfaces = cfg.prior.room_from_surfaces;
  // Surfaces: the true surface among all of the household's, when the estimator reads the
  // answer's room masses; otherwise among its room's surfaces (bel(x_s | x_r) alone counts).
  std::vector<coco::llm::CalibrationItem> surfaces;
  for (const Household& h : hh) {
    coco::llm::CalibrationItem it;
    for (size_t s = 0; s < h.surface_model.size(); ++s)
      if (from_surfaces || h.room_of_surface[s] == h.true_room) {
        it.model.push_back(h.surface_model[s]);
        it.base.push_back(h.surface_base[s]);
        it.reference.push_back(static_cast<int>(s) == h.true_surface ? 1.0 : 0.0);
      }
    if (it.model.size() >= 2) surfaces.push_back(std::move(it));
  }
  const coco::llm::LevelFit fs = coco::llm::FitLevel(surfaces, mc.prob_floor);
  std::vector<coco::llm::CalibrationItem> rooms;
  for (const Household& h : hh) {
    coco::llm::CalibrationItem it{
        h.room_model, h.room_base, std::vector<double>(h.room_model.size(), 0.0), {}};
    it.reference[h.true_room] = 1.0;
    if (from_surfaces) {
      const std::vector<double> p = fs.cal.Apply(h.surface_model, h.surface_base, mc.prob_floor);
      it.evidence.assign(h.room_model.size(), 0.0);
      for (size_t s = 0; s < p.size(); ++s) it.evidence[h.room_of_surface[s]] += p[s];
    }
    rooms.push_back(std::move(it));
  }
  const coco::llm::LevelFit fr = coco::llm::FitLevel(rooms, mc.prob_floor);
  coco::llm::CalibrationProvenance prov;
  prov.world = "benchmark";
  prov.split = gcfg.target_split;
  prov.model = coco::llm::CalibrationModelTag(mc.model, mc.prior_mode, mc.prior_examples);
  prov.command = command;
  const std::string yaml = coco::llm::PriorCalibrationToYaml(coco::llm::FromFits(fr, fs, prov));
  coco::core::WriteFileAtomic(out, yaml);
  std::cout << yaml;
  std::cerr << "coco_bench: wrote " << out << " (" << fallbacks << " fallbacks)\n";
  return fallbacks > 0 ? 1 : 0;
}

}  // namespace coco::bench
