// The detect belief in the episode report is the estimator's bel(x_r, x_s) of the looked-at
// surface at the time of the look (not 1 / DetectCost, which is off by c_a), through the
// whole stack in one process on the apartment scenario with real Bullet ray casts.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "coco/core/household.h"
#include "coco/stack/in_process.h"

namespace coco::stack {
namespace {

const std::string kSrc = COCO_SOURCE_DIR;

TEST(DetectBelief, ReportEqualsTheEstimatorsBeliefAtTheLook) {
  // With detect_cost.view_share (the default) the planner charges c_a / (bel x share), share
  // the part of the surface's belief its view sees (in (0, 1]); without it c_a / bel exactly.
  for (const bool view_share : {false, true}) {
    SCOPED_TRACE(view_share ? "view_share on" : "view_share off");
    StackConfig cfg = StackConfig::Load(kSrc + "/config/coco.yaml");
    cfg.planner.domain_file = kSrc + "/config/pddl/domain.pddl";
    cfg.planner.stream_file = kSrc + "/config/pddl/stream.pddl";
    ASSERT_NE(cfg.detect_cost.c_a, 1.0) << "the test needs c_a != 1 to tell the two apart";
    // One c_a for planner and estimator (section detect_cost:).
    ASSERT_EQ(cfg.planner.detect_cost.c_a, cfg.detect_cost.c_a);
    ASSERT_EQ(cfg.estimator.detect_cost.c_a, cfg.detect_cost.c_a);
    ASSERT_TRUE(cfg.planner.detect_cost.view_share) << "config/coco.yaml's default";
    cfg.planner.detect_cost.view_share = view_share;
    const core::Household truth = core::LoadLayout(kSrc + "/config/scenarios/hsr_apartment.yaml");
    const core::Household known = truth.KnownLayout();

    struct Look {
      std::string surface;
      double bel, cost;
    };
    std::vector<Look> looks;
    InProcessOptions opt;
    opt.method = "baseline";  // uniform priors: no LLM question is asked
    opt.on_command = [&](const core::Action& a, const core::BeliefState& b) {
      if (a.kind != core::ActionKind::kDetect) return;
      const core::ObjectBelief* ob = b.Find(a.object);
      ASSERT_NE(ob, nullptr);
      looks.push_back({a.surface, ob->SurfaceJoint(known, known.SurfaceIndex(a.surface)), a.cost});
    };
    int asked = 0;
    const AnswerFn answers = [&](const core::LlmQuery&, std::string*) {
      ++asked;
      return core::LlmAnswer{};
    };
    const InProcessResult r = RunInProcess(truth, cfg, opt, answers);

    EXPECT_EQ(asked, 0);
    ASSERT_TRUE(r.report.success) << r.report.reason;
    // The apple is hidden from the doorway: more than one look, so the belief changes between.
    ASSERT_GE(looks.size(), 2u);
    ASSERT_EQ(r.report.detects.size(), looks.size());
    int partial = 0;
    for (size_t i = 0; i < looks.size(); ++i) {
      SCOPED_TRACE("look " + std::to_string(i + 1) + " at " + looks[i].surface);
      EXPECT_EQ(r.report.detects[i].surface, looks[i].surface);
      EXPECT_GT(looks[i].bel, 0.0);
      EXPECT_NEAR(r.report.detects[i].belief, looks[i].bel, 1e-12);
      const double paper = cfg.detect_cost.c_a / looks[i].bel;
      if (!view_share) {
        // The paper's DetectCost for exactly this belief.
        EXPECT_NEAR(looks[i].cost, paper, 1e-9);
        continue;
      }
      const double share = paper / looks[i].cost;
      EXPECT_GT(share, 0.0);
      EXPECT_LE(share, 1.0 + 1e-12);
      partial += share < 1.0 - 1e-9;
    }
    // On this scene some view sees only part of a surface's belief (the occluded table).
    if (view_share) {
      EXPECT_GT(partial, 0);
    }
  }
}

}  // namespace
}  // namespace coco::stack
