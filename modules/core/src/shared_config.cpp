#include "coco/core/shared_config.h"

namespace coco::core {

void DetectCostConfig::Read(ConfigReader& r) {
  r.Get("c_a", &c_a, Range::Positive());
  r.Get("max", &max, Range::Positive());
  r.Get("radius_m", &radius_m, Range::Positive());
  r.Get("view_share", &view_share);
}

void PriorConfig::Read(ConfigReader& r) {
  r.GetChoice("source", &source, {"model", "base_rate", "model_x_base_rate", "calibrated"});
  r.GetChoice("world", &world, {"housekeep", "benchmark"});
  if (auto c = r.OptionalSection("calibration")) {
    c->Get("housekeep", &calibration_housekeep);
    c->Get("benchmark", &calibration_benchmark);
    c->Finish();
  }
  r.Get("room_weights", &room_weights, 2);
  r.Get("surface_weights", &surface_weights, 2);
  r.Get("room_from_surfaces", &room_from_surfaces);
  if (source == "calibrated" && calibration().empty())
    r.Fail("calibration", "source calibrated needs the calibration file of world '" + world + "'");
}

}  // namespace coco::core
