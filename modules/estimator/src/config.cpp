#include "coco/estimator/config.h"

#include <stdexcept>

namespace coco::estimator {

const char* ToString(PriorSource p) {
  switch (p) {
    case PriorSource::kUniform:
      return "uniform";
    case PriorSource::kLlm:
      return "llm";
    case PriorSource::kGiven:
      return "given";
  }
  return "?";
}

const std::vector<std::string>& MethodNames() {
  static const std::vector<std::string> k = {"baseline",     "comodel",   "lgbu",   "mcqa",
                                             "mcqa_comodel", "mcqa_lgbu", "oracle", "human_prior"};
  return k;
}

MethodSpec ParseMethod(const std::string& name, bool human_prior_colocation) {
  MethodSpec m;
  m.name = name;
  if (name == "baseline") {
  } else if (name == "comodel") {
    m.colocation = true;
  } else if (name == "lgbu") {
    m.lgbu = true;
  } else if (name == "mcqa") {
    m.prior = PriorSource::kLlm;
  } else if (name == "mcqa_comodel") {
    m.prior = PriorSource::kLlm;
    m.colocation = true;
  } else if (name == "mcqa_lgbu") {
    m.prior = PriorSource::kLlm;
    m.lgbu = true;
  } else if (name == "oracle") {
    m.prior = PriorSource::kGiven;
  } else if (name == "human_prior") {
    m.prior = PriorSource::kGiven;
    m.colocation = human_prior_colocation;
  } else {
    std::string all;
    for (const auto& n : MethodNames()) all += (all.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown estimator method '" + name + "' (valid: " + all + ")");
  }
  return m;
}

void EstimatorConfig::Read(core::ConfigReader& r) {
  r.GetChoice("method", &method, MethodNames());
  r.Get("p_fn", &p_fn, core::Range::Between(0.0, 0.5));
  r.Get("p_fp", &p_fp, core::Range::Between(0.0, 0.5));
  r.GetChoice("room_visibility", &room_visibility, {"mean", "belief_weighted"});
  r.GetChoice("similarity_transform", &similarity_transform,
              {"identity", "affine_clamp", "calibrated"});
  r.Get("colocation_map", &colocation_map);
  r.Get("sim_scale", &sim_scale, core::Range::Positive());
  r.Get("sim_offset", &sim_offset, core::Range::Between(-1.0, 1.0));
  r.Get("sim_clamp", &sim_clamp, core::Range::Unit());
  r.Get("same_class_sim", &same_class_sim, core::Range::Between(-1.0, 1.0));
  r.Get("toggle_threshold", &toggle_threshold, core::Range::Unit());
  r.Get("num_particles", &num_particles, core::Range::Between(1, 1e7));
  r.Get("particle_height_m", &particle_height_m, core::Range::NonNegative());
  r.Get("measurement_sigma_m", &measurement_sigma_m, core::Range::Positive());
  r.Get("colocation_lambda_m", &colocation_lambda_m, core::Range::Positive());
  r.Get("jitter_sigma_m", &jitter_sigma_m, 3, core::Presence::kOptional,
        core::Range::NonNegative());
  r.Get("lgbu_floor", &lgbu_floor, core::Range::Between(0.0, 0.5));
  r.Get("prior_floor", &prior_floor, core::Range::Between(0.0, 0.5));
  r.Get("human_prior_colocation", &human_prior_colocation);
  r.Get("colocation_once_per_object", &colocation_once_per_object);
  r.Get("summary_particles", &summary_particles, core::Range::Between(0, 1e7));
  r.Get("detected_object_half_m", &detected_object_half_m, core::Range::Positive());
  r.Get("seed", &seed, core::Range::NonNegative());
  r.Get("node_resend_period_s", &node_resend_period_s, core::Range::Positive());
  r.Get("node_publish_period_s", &node_publish_period_s, core::Range::Positive());
  r.Get("node_memory_period_s", &node_memory_period_s, core::Range::Positive());
  if (auto m = r.OptionalSection("memory")) {
    memory.Read(*m);
    m->Finish();
  }
  if (p_fn + p_fp >= 1.0) r.Fail("p_fp", "p_fn + p_fp must be < 1");
}

ProcessConfig LoadProcessConfig(const std::vector<std::string>& files, const std::string& method) {
  ProcessConfig c;
  auto root = core::ConfigReader::FromFiles(files);
  core::ReadSection(root, "estimator", &c.estimator);
  core::ReadSection(root, "prior", &c.estimator.prior);
  core::ReadSection(root, "detect_cost", &c.estimator.detect_cost);
  core::ReadSection(root, "camera", &c.camera);
  root.Get("seed", &c.base_seed);
  root.FinishSections(core::KnownConfigSections());
  if (!method.empty()) {
    ParseMethod(method);  // throws listing the valid names
    c.estimator.method = method;
  }
  return c;
}

}  // namespace coco::estimator
