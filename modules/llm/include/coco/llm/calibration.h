// Prior calibration (llm.prior_source: calibrated, docs/priors.md): how much of the model's
// answer and of the train split's base rate a prior takes, fitted per level (room, surface) on
// val-split data of the world where the prior is used, by the log-likelihood of the true
// location. Within one group of options (the rooms; or one room's surfaces, since the
// estimator keeps bel(x_s | x_r)):
//
//   q_i = model_i^a  base_i^b / sum_j (...)          a >= 0, b free in sign
//   p_i = (1 - w) q_i + w / n                       w in [0, 1)  (mixing with uniform)
//
// then floored at prob_floor and renormalised. a = 1, b = 0, w = 0 is the model's answer as it
// is; a weak model fits to a ~ 0 (it costs nothing), a strong one to a ~ 1. b < 0 divides by
// the base rate: in the benchmark's paper-mode households every surface holds the same number
// of objects, so a popular receptacle holds any one object less often (docs/priors.md).
//
// Files under config/priors/ hold one calibration each (room, surface, and the provenance of
// the fit); LoadPriorCalibration rejects unknown keys and bad values naming file:line:col.
#pragma once

#include <string>
#include <vector>

namespace coco::core {
class ConfigReader;
}

namespace coco::llm {

struct LevelCalibration {
  double model_exponent = 1.0;      ///< a >= 0: 0 ignores the model, 1 takes it as it is
  double base_rate_exponent = 0.0;  ///< b: exponent on the train-split base rate (any sign)
  double uniform_weight = 0.0;      ///< w in [0, 1): share of uniform mixed in
  void Read(core::ConfigReader& r);
  bool operator==(const LevelCalibration& o) const {
    return model_exponent == o.model_exponent && base_rate_exponent == o.base_rate_exponent &&
           uniform_weight == o.uniform_weight;
  }
  /// The calibrated distribution over one group of options (sizes must match; throws
  /// std::invalid_argument otherwise). `base` may be empty when base_rate_exponent is 0.
  std::vector<double> Apply(const std::vector<double>& model, const std::vector<double>& base,
                            double floor) const;
};

/// Where a calibration was fitted (written by the fitting tools, read for the reader's sake).
struct CalibrationProvenance {
  std::string world;    ///< "benchmark" (generated households) | "housekeep" (per-object)
  std::string split;    ///< the objects it was fitted on (val)
  std::string model;    ///< llm.model and its mode when fitted
  std::string command;  ///< the command that wrote the file
  int room_questions = 0, surface_questions = 0;
  /// Mean log-likelihood per question of the true location [nats]: calibrated, the model's
  /// answer as it is, and uniform.
  double room_ll = 0, room_ll_model = 0, room_ll_uniform = 0;
  double surface_ll = 0, surface_ll_model = 0, surface_ll_uniform = 0;
  void Read(core::ConfigReader& r);
};

struct PriorCalibration {
  LevelCalibration room, surface;
  /// lambda in [0, 1]: both levels' answers are finally mixed with uniform by this much,
  /// (1 - lambda) p + lambda / n. The likelihood fit leaves it 0; it is chosen on val
  /// episodes (bench/quality/choose_shrink.py), because the planner's DetectCost = c_a / bel
  /// turns small belief differences into long drives: the best belief for the likelihood of
  /// the true location is not always the one that finds it fastest.
  double shrink = 0.0;
  std::string shrink_note;  ///< how shrink was chosen
  CalibrationProvenance fit;
  void Read(core::ConfigReader& r);
  /// The prior of one question: the level's calibration (room or surface), then the shrink
  /// (lambda 1: exactly uniform, Baseline's belief).
  std::vector<double> Apply(bool room, const std::vector<double>& model,
                            const std::vector<double>& base, double floor) const;
};

/// Reads a calibration file. Throws core::ConfigError naming file:line:col and the key. With
/// `expected_model` (CalibrationModelTag of the config that will use it), also checks that
/// the file was fitted on train or val data (fit.split) for that model (fit.model).
PriorCalibration LoadPriorCalibration(const std::string& path,
                                      const std::string& expected_model = "");
/// The splits a calibration may be fitted on: train and val (never test, nor all, which
/// holds the test objects).
bool IsFitSplit(const std::string& split);
/// What fit.model says of the model a calibration is fitted for: "MODEL (MODE, examples N)".
std::string CalibrationModelTag(const std::string& model, const std::string& prior_mode,
                                int prior_examples);
PriorCalibration ParsePriorCalibration(const std::string& yaml_text, const std::string& source);
/// The file text (round-trips through ParsePriorCalibration).
std::string PriorCalibrationToYaml(const PriorCalibration& c);

/// Groups of options that are calibrated (and normalised) together: surface options written
/// "surface in room" by room, in first-appearance order; anything else one group.
std::vector<std::vector<size_t>> OptionGroups(const std::vector<std::string>& options,
                                              bool by_room);

/// One question of a fit: one group of options, the model's and the base rate's answers over
/// it (each normalised or not: only ratios count) and the reference distribution (one-hot at
/// the true option, or the annotators' distribution). `evidence` (optional): what the
/// calibrated answer is multiplied by before it is used, then floored and normalised again
/// (a room answer times the surface answer's room masses, estimator.prior_room_from_surfaces).
struct CalibrationItem {
  std::vector<double> model, base, reference;
  std::vector<double> evidence;
};
struct LevelFit {
  LevelCalibration cal;
  int questions = 0;
  double ll = 0, ll_model = 0, ll_uniform = 0;  ///< mean per question [nats]
};
/// Maximises sum over items of sum_i reference_i log p_i (p = cal.Apply(model, base, floor))
/// over a in [0, 8], b in [-4, 4], w in [0, 0.95]: a grid (steps 0.5, 0.5, 0.1), then a
/// pattern search from its best point refined to 0.001. Deterministic. Throws std::invalid_argument
/// on an empty or inconsistent item.
LevelFit FitLevel(const std::vector<CalibrationItem>& items, double floor);
/// The calibration of a room fit and a surface fit, with the provenance `fit` (world, split,
/// model, command) completed by the fits' question counts and log-likelihoods.
PriorCalibration FromFits(const LevelFit& room, const LevelFit& surface, CalibrationProvenance fit);

}  // namespace coco::llm
