// Uses the installed runtime the way an application would: reads the installed scenario and
// config, runs one estimator update through the library, encodes the belief as the LCM type,
// and prints numbers the test checks against values worked out by hand.
#include <cstdio>
#include <memory>

#include "coco/core/household.h"
#include "coco/core/robot.h"
#include "coco/core/util.h"
#include "coco/estimator/session.h"
#include "coco/planner/service.h"
#include "coco/transport/codec.h"

int main() {
  using namespace coco;
  core::InitLogging("coco_consumer");  // the runtime's logs go to stderr; stdout is data
  const std::string data = COCO_DATA_DIR;
  const core::Household known =
      core::LoadLayout(data + "/config/scenarios/hsr_apartment.yaml").KnownLayout();
  estimator::EstimatorConfig cfg;
  cfg.method = "baseline";
  estimator::Session session(
      cfg, core::CameraConfig{}, 7,
      [](const core::Household&) -> std::unique_ptr<core::VisibilityModel> {
        return std::make_unique<core::FrustumVisibility>(core::CameraConfig{});
      });
  session.SetWorld(known);
  session.SetTask({"apple"}, "consumer");
  if (!session.ready()) {
    std::fprintf(stderr, "consumer: estimator not ready: %s\n", session.detail().c_str());
    return 1;
  }
  const core::BeliefState b = session.estimator()->Export(4);
  const auto msg = transport::EncodeBelief(b, known, 1, 1 << 20);
  const core::ObjectBelief* apple = b.Find("apple");
  // Uniform over 2 rooms, then over each room's surfaces: living room 2 surfaces, kitchen 1.
  std::printf(
      "rooms=%zu surfaces=%zu bel_table=%.4f bel_bench=%.4f detect_cost_table=%.4f "
      "objects_on_wire=%d\n",
      known.rooms.size(), known.surfaces.size(),
      apple->SurfaceJoint(known, known.SurfaceIndex("table")),
      apple->SurfaceJoint(known, known.SurfaceIndex("bench")),
      core::DetectCost(apple->SurfaceJoint(known, known.SurfaceIndex("table")), 8.0, 1000.0),
      msg.num_objects);
  return 0;
}
