// coco_replay_check: feeds the observations (and the LLM answers) recorded in an lcm-logger
// file to a fresh estimator, and checks that it reproduces every belief the estimator node
// published during the recorded run. No network: the log is read from the file.
//
//   coco_replay_check --log build/state/demo-mcqa_comodel/run.lcmlog [--config config/coco.yaml]
// Prints "replayed N observations, matched M beliefs" and exits 0, or names the first
// mismatch (seq, object, field) and exits 1.
#include <CLI/CLI.hpp>

#include <lcm/lcm-cpp.hpp>
#include "coco/core/cli.h"

#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include "coco/core/util.h"
#include "coco/estimator/session.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"
#include "coco/visibility/bullet_visibility.h"
#include "coco_lcm/llm_reply_t.hpp"
#include "coco_lcm/task_t.hpp"

namespace est = coco::estimator;
namespace core = coco::core;
namespace transport = coco::transport;

namespace {

template <class Msg>
bool Decode(const lcm::LogEvent* ev, Msg* m) {
  return m->decode(ev->data, 0, ev->datalen) >= 0;
}

std::string AnswerKey(int kind, const std::string& object, const std::string& other,
                      const std::vector<std::string>& options) {
  std::string k = std::to_string(kind) + "|" + object + "|" + other;
  for (const auto& o : options) k += "|" + o;
  return k;
}

// Compares the belief a fresh estimator exports with the recorded one, field by field.
std::string Compare(const coco_lcm::belief_t& want, const coco_lcm::belief_t& got) {
  if (want.num_objects != got.num_objects) return "num_objects";
  for (int k = 0; k < want.num_objects; ++k) {
    const auto& a = want.objects[k];
    const auto& b = got.objects[k];
    const std::string o = "objects[" + std::to_string(k) + "] (" + a.object + ")";
    if (a.object != b.object) return o + ".object";
    for (int i = 0; i < a.num_rooms; ++i)
      if (std::abs(a.room_prob[i] - b.room_prob[i]) > 1e-12)
        return o + ".room_prob[" + std::to_string(i) + "]";
    for (int i = 0; i < a.num_surfaces; ++i)
      if (std::abs(a.surface_prob_given_room[i] - b.surface_prob_given_room[i]) > 1e-12)
        return o + ".surface_prob_given_room[" + std::to_string(i) + "]";
    if (a.num_particles != b.num_particles) return o + ".num_particles";
    for (int i = 0; i < a.num_particles; ++i) {
      for (int j = 0; j < 3; ++j)
        if (a.particles[i].position[j] != b.particles[i].position[j])
          return o + ".particles[" + std::to_string(i) + "].position";
      if (a.particles[i].weight != b.particles[i].weight)
        return o + ".particles[" + std::to_string(i) + "].weight";
    }
    if (a.found != b.found) return o + ".found";
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coco_replay_check: replay a recorded run's observations into a fresh estimator"};
  std::string log_path;
  app.add_option("--log", log_path, "lcm-logger file")->required()->check(CLI::ExistingFile);
  core::ConfigOptions copts;  // the config the recorded run used
  core::AddConfigOptions(app, &copts);
  COCO_CLI_PARSE(app, argc, argv);
  try {
    core::InitLogging("coco_replay_check", "warn");
    const est::ProcessConfig pc = est::LoadProcessConfig(copts.files);
    if (core::PrintConfigIfAsked(copts)) return 0;
    est::EstimatorConfig cfg = pc.estimator;
    const core::CameraConfig& cam = pc.camera;
    const uint64_t base_seed = pc.base_seed;

    // Pass 1: what the run knew and answered.
    lcm::LogFile log(log_path, "r");
    if (!log.good()) throw std::runtime_error(log_path + ": cannot open as an LCM log");
    std::optional<core::Household> known;
    coco_lcm::task_t task;
    bool have_task = false;
    std::map<std::string, est::LlmAnswer> answers;
    std::vector<coco_lcm::observation_t> observations;
    std::vector<coco_lcm::belief_t> beliefs;
    while (const lcm::LogEvent* ev = log.readNextEvent()) {
      const std::string ch = ev->channel;
      if (ch == transport::kWorld && !known) {
        coco_lcm::world_layout_t m;
        if (Decode(ev, &m)) known = transport::DecodeWorld(m);
      } else if (ch == transport::kTask && !have_task) {
        have_task = Decode(ev, &task);
      } else if (ch == transport::kLlmReply) {
        coco_lcm::llm_reply_t m;
        if (Decode(ev, &m) && m.status != coco_lcm::llm_reply_t::ERROR) {
          est::LlmAnswer a;
          a.distribution = m.distribution;
          a.options = m.options;
          a.value = m.value;
          answers[AnswerKey(m.kind, m.object, m.other_object, m.options)] = a;
        }
      } else if (ch == transport::kObservation) {
        coco_lcm::observation_t m;
        if (Decode(ev, &m)) observations.push_back(m);
      } else if (ch == transport::kBelief) {
        coco_lcm::belief_t m;
        if (Decode(ev, &m)) beliefs.push_back(m);
      }
    }
    if (!known || !have_task || beliefs.empty()) {
      throw std::runtime_error(log_path + ": needs COCO_WORLD, COCO_TASK and COCO_BELIEF messages");
    }
    cfg.method = beliefs.front().method;
    const uint64_t seed =
        cfg.seed > 0 ? static_cast<uint64_t>(cfg.seed) : core::DeriveSeed(base_seed, "estimator");

    // Pass 2: a fresh estimator, the same inputs in the same order.
    est::Session session(
        cfg, cam, seed, [&cam](const core::Household& h) -> std::unique_ptr<core::VisibilityModel> {
          return std::make_unique<coco::visibility::BulletVisibility>(h, cam);
        });
    session.SetWorld(*known);
    session.SetTask({task.target_object}, task.episode_id);
    auto answer_all = [&] {
      for (int round = 0; round < 50; ++round) {
        const auto pending = session.Pending();
        if (pending.empty()) return;
        for (const auto& p : pending) {
          auto it = answers.find(AnswerKey(static_cast<int>(p.query.kind), p.query.object,
                                           p.query.other_object, p.query.options));
          if (it == answers.end()) {
            throw std::runtime_error("the log has no answer to " +
                                     std::string(est::ToString(p.query.kind)) + " " +
                                     p.query.object + " " + p.query.other_object);
          }
          session.OnAnswer(p.request_id, p.query.kind, p.query.object, p.query.other_object,
                           it->second);
        }
      }
    };
    answer_all();
    std::map<int64_t, coco_lcm::belief_t> by_seq;
    for (const auto& b : beliefs) by_seq[b.seq] = b;  // the last published for each seq
    int matched = 0, replayed = 0;
    std::set<int64_t> checked;
    auto check = [&]() -> bool {
      const auto* e = session.estimator();
      if (!e) return true;
      auto it = by_seq.find(e->seq());
      if (it == by_seq.end() || checked.count(e->seq())) return true;
      checked.insert(e->seq());
      const coco_lcm::belief_t mine =
          transport::EncodeBelief(e->Export(cfg.summary_particles), *known, 0, 1 << 20);
      const std::string diff = Compare(it->second, mine);
      if (!diff.empty()) {
        std::cout << "MISMATCH at belief seq " << e->seq() << ": " << diff << std::endl;
        return false;
      }
      ++matched;
      return true;
    };
    if (!check()) return 1;
    for (const auto& m : observations) {
      session.OnObservation(transport::DecodeObservation(m));
      if (!check()) return 1;  // LGBU methods publish once before and once after the answer
      answer_all();
      ++replayed;
      if (!check()) return 1;
    }
    std::cout << "replayed " << replayed << " observations, matched " << matched << " of "
              << by_seq.size() << " recorded beliefs (method " << cfg.method << ")" << std::endl;
    return matched == static_cast<int>(by_seq.size()) ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "coco_replay_check: " << e.what() << std::endl;
    return coco::core::ExitCodeFor(e);
  }
}
