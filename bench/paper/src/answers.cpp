// Who answers a benchmark method's LLM queries: the gateway, or this tool for the references'
// priors (Oracle, Human prior, Human answers) and human_comodel's similarity.
#include <memory>
#include <stdexcept>

#include "coco/bench/runner.h"
#include "coco/estimator/semantic_inputs.h"
#include "coco/generator/generator.h"

namespace coco::bench {

namespace {

// The oracle reference: the MCQA path whose prior queries are answered with the true room and
// surface of the task object (one-hot; the estimator then applies prior_floor). Every other
// query (similarity, toggle, LGBU) goes to the gateway as for the other methods.
coco::stack::AnswerFn OracleAnswers(const coco::core::Household& truth,
                                    coco::stack::AnswerFn inner) {
  return [truth, inner](const coco::estimator::LlmQuery& q, std::string* fallback) {
    using coco::estimator::QueryKind;
    if (q.kind != QueryKind::kPriorRoom && q.kind != QueryKind::kPriorSurface)
      return inner(q, fallback);
    const coco::core::ObjectPlacement* obj = nullptr;
    for (const auto& o : truth.objects)
      if (o.cls == q.object || o.name == q.object) {
        obj = &o;
        break;
      }
    if (!obj) throw std::runtime_error("oracle: no object '" + q.object + "' in the ground truth");
    const int s = truth.SurfaceIndex(obj->surface);
    const int idx = q.kind == QueryKind::kPriorRoom ? truth.RoomOfSurface(s) : s;
    const size_t expect =
        q.kind == QueryKind::kPriorRoom ? truth.rooms.size() : truth.surfaces.size();
    if (s < 0 || idx < 0 || q.options.size() != expect)
      throw std::logic_error(
          "oracle: options of the prior query do not follow the household order");
    coco::estimator::LlmAnswer a;
    a.distribution.assign(q.options.size(), 0.0);
    a.distribution[idx] = 1.0;
    return a;
  };
}

// The human_prior reference: the MCQA path whose prior queries are answered with the exact
// posterior of the generating process (generator::TargetPosterior: in paper mode the chance
// that the task object was drawn onto each surface, given the layout and that it occurs once;
// per_object mode the placement distribution): surfaces = that posterior, rooms = its sum per
// room. With `annotation_similarity` (human_comodel) the similarity queries are answered from
// the annotations alone (PlacementModel::AnnotationSimilarity), so the co-location mechanism is
// measured apart from the embedding model's quality.
coco::stack::AnswerFn HumanPriorAnswers(const coco::generator::PlacementModel* model,
                                        const coco::generator::ObjectSplits* splits,
                                        const coco::generator::GeneratorConfig& gcfg,
                                        const coco::core::Household& truth,
                                        bool annotation_similarity, bool room_from_surfaces,
                                        coco::stack::AnswerFn inner) {
  if (!model)
    throw std::invalid_argument("human_prior needs the Housekeep model: give --housekeep");
  return [model, splits, gcfg, truth, annotation_similarity, room_from_surfaces, inner](
             const coco::estimator::LlmQuery& q, std::string* fallback) {
    using coco::estimator::QueryKind;
    if (q.kind == QueryKind::kSimilarity && annotation_similarity) {
      coco::estimator::LlmAnswer a;
      a.value = model->AnnotationSimilarity(q.object, q.other_object);
      return a;
    }
    if (q.kind != QueryKind::kPriorRoom && q.kind != QueryKind::kPriorSurface)
      return inner(q, fallback);
    std::vector<double> p =
        coco::generator::TargetPosterior(*model, gcfg, truth, q.object, false, splits);
    double total = 0.0;
    for (double x : p) total += x;
    if (!(total > 0.0)) {  // implausible everywhere (not placeable): uniform
      p.assign(truth.surfaces.size(), 1.0);
      total = static_cast<double>(p.size());
    }
    for (double& x : p) x /= total;
    coco::estimator::LlmAnswer a;
    if (q.kind == QueryKind::kPriorSurface) {
      a.distribution = p;
    } else if (room_from_surfaces) {
      // The estimator takes the room from the surface answer's masses (the exact marginal):
      // a room answer on top would count it twice.
      a.distribution.assign(truth.rooms.size(), 1.0 / truth.rooms.size());
    } else {
      a.distribution.assign(truth.rooms.size(), 0.0);
      for (size_t s = 0; s < p.size(); ++s)
        a.distribution[truth.RoomOfSurface(static_cast<int>(s))] += p[s];
    }
    if (a.distribution.size() != q.options.size())
      throw std::logic_error(
          "human_prior: options of the prior query do not follow the household order");
    return a;
  };
}

// The human_answers reference: the MCQA path whose prior questions are answered as a perfect
// model would answer the paper's questions ("where is an X usually found?"), from the
// annotators' per-object distribution alone (it knows nothing of how the generator fills a
// household): rooms = PlacementModel::RoomTypeDistribution over the household's room types;
// surfaces = the placement weight of each surface's (room type, type) normalised over the
// household's surfaces, one list as the gateway asks it (Gateway::Prior; with more than 26
// surfaces one block per room, each with mass 1 / rooms, as the gateway then asks per room).
// The stand-in model server at quality 1 gives the same answers through the real protocol.
coco::stack::AnswerFn HumanAnswers(const coco::generator::PlacementModel* model,
                                   const coco::core::Household& truth,
                                   coco::stack::AnswerFn inner) {
  if (!model)
    throw std::invalid_argument("human_answers needs the Housekeep model: give --housekeep");
  return [model, truth, inner](const coco::estimator::LlmQuery& q, std::string* fallback) {
    using coco::estimator::QueryKind;
    if (q.kind != QueryKind::kPriorRoom && q.kind != QueryKind::kPriorSurface)
      return inner(q, fallback);
    coco::estimator::LlmAnswer a;
    if (q.kind == QueryKind::kPriorRoom) {
      std::vector<std::string> types;
      for (const auto& r : truth.rooms) types.push_back(r.type.empty() ? r.name : r.type);
      a.distribution = model->Known(q.object)
                           ? model->RoomTypeDistribution(q.object, types)
                           : std::vector<double>(types.size(), 1.0 / types.size());
    } else {
      const int R = static_cast<int>(truth.rooms.size());
      const int S = static_cast<int>(truth.surfaces.size());
      a.distribution.assign(S, 0.0);
      const bool per_room = S > 26;  // the gateway's lettered lists (A-Z)
      for (int r = 0; r < (per_room ? R : 1); ++r) {
        std::vector<int> group;
        double sum = 0.0;
        for (int s = 0; s < S; ++s) {
          const int sr = truth.RoomOfSurface(s);
          if (per_room && sr != r) continue;
          group.push_back(s);
          const std::string& type =
              truth.rooms[sr].type.empty() ? truth.rooms[sr].name : truth.rooms[sr].type;
          const auto* e = model->Find(type, truth.surfaces[s].type, q.object);
          sum += a.distribution[s] = e ? e->weight : 0.0;  // dropped: weight 0
        }
        const double share = per_room ? 1.0 / R : 1.0;
        for (int s : group)
          a.distribution[s] = share * (sum > 0.0 ? a.distribution[s] / sum : 1.0 / group.size());
      }
    }
    if (a.distribution.size() != q.options.size())
      throw std::logic_error(
          "human_answers: options of the prior query do not follow the household order");
    return a;
  };
}

}  // namespace

// Who answers a method's LLM queries: the gateway, with the references' priors (and
// human_comodel's similarity) answered by this tool.
coco::stack::AnswerFn AnswersFor(const std::string& method, const coco::core::Household& truth,
                                 coco::llm::Gateway* gateway,
                                 const coco::generator::PlacementModel* model,
                                 const coco::generator::ObjectSplits* splits,
                                 const coco::generator::GeneratorConfig& gcfg,
                                 bool room_from_surfaces, std::shared_ptr<bool> asked_model) {
  coco::stack::AnswerFn answers = coco::stack::GatewayAnswers(gateway);
  if (asked_model) {
    // The questions the completions model answers (similarity is the embedding model's).
    answers = [inner = answers, asked_model](const coco::estimator::LlmQuery& q, std::string* fb) {
      using coco::estimator::QueryKind;
      if (q.kind == QueryKind::kPriorRoom || q.kind == QueryKind::kPriorSurface ||
          q.kind == QueryKind::kLgbu || q.kind == QueryKind::kToggle)
        *asked_model = true;
      return inner(q, fb);
    };
  }
  if (method == "oracle") answers = OracleAnswers(truth, answers);
  if (method == "human_prior" || method == "human_comodel")
    answers = HumanPriorAnswers(model, splits, gcfg, truth, method == "human_comodel",
                                room_from_surfaces, answers);
  if (method == "human_answers") answers = HumanAnswers(model, truth, answers);
  return answers;
}

}  // namespace coco::bench
