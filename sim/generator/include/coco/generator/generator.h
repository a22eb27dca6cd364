// Household generator (paper appendix "Simulation Environment Generation", Sec. IV-A):
// R distinct room types and S/R distinct receptacle types per room sampled from the
// Housekeep data, rooms on a grid with doorways, surfaces as boxes along the walls, thin
// occluding obstacles on surfaces, one object per configured class placed on a surface drawn
// from the placement distribution (uniform in the adversarial setting), a fetch task.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "coco/core/config.h"
#include "coco/core/household.h"
#include "coco/core/util.h"
#include "coco/housekeep/placement_model.h"

namespace coco::generator {

// The Housekeep placement model lives in modules/housekeep (coco_housekeep), shared with
// coco_prior_eval; the generator's callers keep naming it coco::generator::PlacementModel.
using housekeep::IncorrectOrder;
using housekeep::Normalisation;
using housekeep::ParseIncorrectOrder;
using housekeep::ParseNormalisation;
using housekeep::PlacementEntry;
using housekeep::PlacementModel;

/// Plausible box size of a receptacle type [m] (length along the wall, depth, height).
struct SurfaceSize {
  double length_m, depth_m, height_m;
};
SurfaceSize SizeOfSurfaceType(const std::string& type);

struct GeneratorConfig {
  std::string housekeep_csv = "../shared/housekeep/housekeep_rankings.csv";  ///< path
  std::string normalisation = "absolute";       ///< absolute | room_minmax (coco_housekeep)
  std::string incorrect_rank1 = "least_likely"; ///< CSV incorrect rank 1: least_likely (paper)
  /// Object classes placed in every household (Housekeep object names), one instance each.
  std::vector<std::string> object_classes = {"apple",   "banana", "orange",     "lemon",
                                             "peach",   "mug",    "bowl",       "book",
                                             "cracker_box", "flat_screwdriver", "hammer",
                                             "toothbrush_holder"};
  std::string target = "apple";      ///< task object class ("" = drawn from object_classes)
  int obstacles_per_surface = 1;     ///< thin occluders on each surface top
  double obstacle_height_m = 0.25;   ///< occluder height above the surface top [m]
  double obstacle_thickness_m = 0.04;///< occluder depth [m]
  double obstacle_length_frac = 0.5; ///< occluder length as a fraction of the surface edge
  double room_size_m = 5.0;          ///< square room side [m]
  int grid_columns = 2;              ///< rooms per grid row
  double doorway_m = 1.0;            ///< doorway width between neighbouring rooms [m]
  double wall_thickness_m = 0.1;     ///< [m]
  double wall_height_m = 2.0;        ///< [m]
  double wall_gap_m = 0.1;           ///< gap between a surface's back and its wall [m]
  double object_size_m = 0.08;       ///< object cube side [m]
  void Read(core::ConfigReader& r);
};

/// "6r12s" -> 6 rooms, 12 surfaces. One of 4r8s, 4r16s, 6r12s, 6r24s, 8r16s, 8r32s, or any
/// R r S s with S a multiple of R and S/R <= 4. Throws std::invalid_argument otherwise.
struct LayoutSpec {
  int rooms = 0;
  int surfaces = 0;
  static LayoutSpec Parse(const std::string& s);
  std::string Name() const;
};

/// Generates one household. Deterministic in (model, cfg, spec, seed, adversarial).
/// Throws std::runtime_error if the target cannot be placed after many re-draws.
core::Household Generate(const PlacementModel& model, const GeneratorConfig& cfg,
                         const LayoutSpec& spec, uint64_t seed, bool adversarial = false);

/// The surface-sampling distribution Generate() uses for an object in household h
/// (placement distribution, or uniform if adversarial). Sums to 1 (or all 0).
std::vector<double> ObjectSurfaceDistribution(const PlacementModel& model,
                                              const core::Household& h,
                                              const std::string& object, bool adversarial);

/// Index drawn from unnormalised weights with one 53-bit uniform from rng (portable).
int SampleIndex(const std::vector<double>& weights, core::Rng& rng);
double Uniform01(core::Rng& rng);

}  // namespace coco::generator
