// Household generator (paper appendix "Simulation Environment Generation", Sec. IV-A):
// R distinct room types and S/R distinct receptacle types per room sampled from the
// Housekeep data, rooms on a grid with doorways, surfaces as boxes along the walls, thin
// occluding obstacles on surfaces, objects, a fetch task. Two ways to place objects:
//   paper (default): every surface gets objects_per_surface distinct classes drawn from
//     P(object | room type, surface type) over all Housekeep classes (the appendix's Room ->
//     Surface -> Object hierarchy); the task object is one of the placed classes that occurs
//     exactly once, from target_split;
//   per_object: one instance of each of object_classes on a surface drawn from
//     P(surface | object) over the household (fixed classes, for scenes and tests).
// Adversarial: classes uniform over all Housekeep classes (paper) or surfaces uniform
// (per_object).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "coco/core/config.h"
#include "coco/core/household.h"
#include "coco/core/util.h"
#include "coco/housekeep/placement_model.h"
#include "coco/housekeep/splits.h"

namespace coco::generator {

// The Housekeep placement model lives in modules/housekeep (coco_housekeep), shared with
// coco_prior_eval; the generator's callers keep naming it coco::generator::PlacementModel.
using housekeep::IncorrectOrder;
using housekeep::Normalisation;
using housekeep::ObjectSplits;
using housekeep::ParseIncorrectOrder;
using housekeep::ParseNormalisation;
using housekeep::PlacementEntry;
using housekeep::PlacementModel;

/// Plausible box size of a receptacle type [m] (length along the wall, depth, height).
struct SurfaceSize {
  double length_m, depth_m, height_m;
};
SurfaceSize SizeOfSurfaceType(const std::string& type);

enum class PlacementMode { kPaper, kPerObject };

struct GeneratorConfig {
  std::string housekeep_csv = "../shared/housekeep/housekeep_rankings.csv";  ///< path
  std::string splits_yaml = "../shared/housekeep/splits.yaml";  ///< Housekeep object splits
  /// absolute | room_minmax | positive | share (coco_housekeep; docs/simulator.md: positive
  /// is the reading under which sampled placements are common sense).
  std::string normalisation = "positive";
  std::string incorrect_rank1 = "least_likely";  ///< CSV incorrect rank 1: least_likely (paper)
  std::string mode = "paper";                    ///< paper | per_object (see the file comment)
  int objects_per_surface = 3;                   ///< paper mode: distinct classes drawn per surface
  /// paper mode: the task object is drawn from this split's objects (train | val | test |
  /// all), so priors fitted on train objects are judged on unseen ones.
  std::string target_split = "test";
  /// paper mode: the classes drawn onto surfaces come from this split (all | train | val |
  /// test). coco_fit_colocation fits on households of train objects only.
  std::string object_split = "all";
  /// per_object mode: the classes placed in every household, one instance each.
  std::vector<std::string> object_classes = {"apple",       "banana",
                                             "orange",      "lemon",
                                             "peach",       "mug",
                                             "bowl",        "book",
                                             "cracker_box", "flat_screwdriver",
                                             "hammer",      "toothbrush_holder"};
  /// Task object class. "" = drawn (paper: uniformly among the placed target-split classes
  /// that occur once; per_object: from object_classes). Paper mode with a class: households
  /// are re-drawn until that class occurs exactly once.
  std::string target;
  int obstacles_per_surface = 1;       ///< thin occluders on each surface top
  double obstacle_height_m = 0.25;     ///< occluder height above the surface top [m]
  double obstacle_thickness_m = 0.04;  ///< occluder depth [m]
  double obstacle_length_frac = 0.5;   ///< occluder length as a fraction of the surface edge
  double room_size_m = 5.0;            ///< square room side [m]
  int grid_columns = 2;                ///< rooms per grid row
  double doorway_m = 1.0;              ///< doorway width between neighbouring rooms [m]
  double wall_thickness_m = 0.1;       ///< [m]
  double wall_height_m = 2.0;          ///< [m]
  double wall_gap_m = 0.1;             ///< gap between a surface's back and its wall [m]
  double object_size_m = 0.08;         ///< object cube side [m]
  /// Objects lie within this distance of the surface's front edge (the one facing the room
  /// centre; the back is against a wall), where a person would put them and the robot can
  /// reach them: the arm reaches 0.9 m from a base centre at least 0.25 m off the edge
  /// (robot.reach_m, base radius + planner clearance). 0 = anywhere on the top [m].
  double object_reach_depth_m = 0.5;
  void Read(core::ConfigReader& r);
  PlacementMode Mode() const;
};

/// What Generate() reads from disk for `cfg`: the placement model (its normalisation and
/// incorrect-rank reading) and, in paper mode, the object splits. Throws naming the file.
struct GeneratorData {
  PlacementModel model;
  std::optional<ObjectSplits> splits;  ///< paper mode only
  const ObjectSplits* Splits() const { return splits ? &*splits : nullptr; }
};
GeneratorData LoadGeneratorData(const GeneratorConfig& cfg);

/// "6r12s" -> 6 rooms, 12 surfaces. One of 4r8s, 4r16s, 6r12s, 6r24s, 8r16s, 8r32s, or any
/// R r S s with S a multiple of R and S/R <= 4. Throws std::invalid_argument otherwise.
struct LayoutSpec {
  int rooms = 0;
  int surfaces = 0;
  static LayoutSpec Parse(const std::string& s);
  std::string Name() const;
};

/// Generates one household. Deterministic in (model, splits, cfg, spec, seed, adversarial).
/// `splits` is needed in paper mode (the target split); per_object mode ignores it.
/// Throws std::runtime_error if no valid task can be drawn after many re-draws.
core::Household Generate(const PlacementModel& model, const ObjectSplits* splits,
                         const GeneratorConfig& cfg, const LayoutSpec& spec, uint64_t seed,
                         bool adversarial = false);
/// per_object mode only (no split needed).
core::Household Generate(const PlacementModel& model, const GeneratorConfig& cfg,
                         const LayoutSpec& spec, uint64_t seed, bool adversarial = false);

/// Replaces h's objects (and object_classes) with a fresh draw as Generate() makes it for
/// h's rooms, surfaces and obstacles; returns the task object ("" = this draw has no valid
/// one, e.g. no target-split class placed exactly once). Generate() = layout + this + task.
std::string PlaceObjects(const PlacementModel& model, const ObjectSplits* splits,
                         const GeneratorConfig& cfg, bool adversarial, core::Rng& rng,
                         core::Household* h);

/// Puts object `name` of class `cls` on surface `si` of `h` as Generate() places objects: a
/// uniform point of the top within object_reach_depth_m of the front edge, clear of the
/// surface's occluders and of the objects already in h (100 tries, then the last point);
/// appended to h->objects. (People moving things between tasks: coco_bench.)
void PlaceOnSurface(const std::string& name, const std::string& cls, int si,
                    const GeneratorConfig& cfg, core::Rng& rng, core::Household* h);

/// per_object mode: the surface-sampling distribution Generate() uses for an object in
/// household h (placement distribution, or uniform if adversarial). Sums to 1 (or all 0).
std::vector<double> ObjectSurfaceDistribution(const PlacementModel& model, const core::Household& h,
                                              const std::string& object, bool adversarial);

/// paper mode: the class distribution Generate() draws a surface's objects from,
/// P(object | room type, surface type) over model.Objects() (uniform if adversarial), 0 for
/// classes outside `pool` (a mask over model.Objects(); null = every class).
std::vector<double> SurfaceObjectDistribution(const PlacementModel& model,
                                              const std::string& room_type,
                                              const std::string& surface_type, bool adversarial,
                                              const std::vector<bool>* pool = nullptr);
/// The mask over model.Objects() of cfg.object_split (empty = every class). Throws if the
/// split is not "all" and `splits` is null.
std::vector<bool> ClassPool(const PlacementModel& model, const ObjectSplits* splits,
                            const GeneratorConfig& cfg);

/// The chance that `k` weighted draws without replacement from `weights` include index
/// `target` (successive sampling, as Generate() draws a surface's classes). Exact up to the
/// quadrature tolerance (about 1e-9): with exponential clocks T_i ~ Exp(w_i), the target is
/// drawn iff fewer than k others arrive before it, so
///   q = int_0^1 P(#{i != t : T_i < T_t} < k | T_t = -ln(u) / w_t) du.
double InclusionProbability(const std::vector<double>& weights, int target, int k);

/// The exact posterior of the generating process over the surfaces of `h` (its known layout)
/// for the task object: per_object mode ObjectSurfaceDistribution; paper mode, with q_s the
/// chance that `target` was drawn onto surface s and the target occurring exactly once,
/// P(s) = q_s prod_{s' != s} (1 - q_s') / Z, i.e. proportional to q_s / (1 - q_s). Sums to 1
/// (all 0 if the object cannot be placed anywhere). This is the Human-prior reference.
std::vector<double> TargetPosterior(const PlacementModel& model, const GeneratorConfig& cfg,
                                    const core::Household& h, const std::string& target,
                                    bool adversarial, const ObjectSplits* splits = nullptr);

/// Index drawn from unnormalised weights with one 53-bit uniform from rng (portable).
int SampleIndex(const std::vector<double>& weights, core::Rng& rng);
double Uniform01(core::Rng& rng);

}  // namespace coco::generator
