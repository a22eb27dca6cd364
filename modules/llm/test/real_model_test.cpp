// Against the real local model servers from .venv (scripts/setup-llm.sh). Starts
// modules/llm/model_servers/run_model_servers.sh on spare ports and stops it by its pid at the end.
// Skips, saying why, if the venv or the models are not installed.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "coco/llm/gateway.h"

extern char** environ;

namespace coco::llm {
namespace {

bool Exists(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

class RealModel : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string root = COCO_SOURCE_DIR;
    const std::string venv = root + "/.venv";
    if (!Exists(venv + "/bin/python") || !Exists(venv + "/models/gemma-3-270m-q4_k_m.gguf")) {
      skip_ = "no .venv with models at " + venv + ": run scripts/setup-llm.sh";
      return;
    }
    const std::string script = root + "/modules/llm/model_servers/run_model_servers.sh";
    std::vector<std::string> args = {script, "--llm-port", std::to_string(kLlmPort), "--embed-port",
                                     std::to_string(kEmbedPort)};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, script.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
      skip_ = "cannot start " + script;
      pid_ = 0;
    }
  }
  static void TearDownTestSuite() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      int st = 0;
      waitpid(pid_, &st, 0);
    }
  }
  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
    cfg_.completions_base_url = "http://127.0.0.1:" + std::to_string(kLlmPort) + "/v1";
    cfg_.embeddings_base_url = "http://127.0.0.1:" + std::to_string(kEmbedPort) + "/v1";
    cfg_.cache_path = testing::TempDir() + "/llm_real_" + std::to_string(getpid()) + ".sqlite";
    cfg_.max_retries = 0;
    // Wait (bounded) until both servers answer; loading takes a few seconds.
    LlmConfig probe = cfg_;
    probe.cache_path = "";
    Gateway gw(probe);
    for (int i = 0; i < 240; ++i) {
      if (gw.Embedding("ping").ok() &&
          gw.Prior(PriorKind::kRoom, "cup", {"kitchen", "garage"}).ok())
        return;
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    FAIL() << "model servers did not come up on ports " << kLlmPort << "/" << kEmbedPort;
  }
  // Ports from the pid: ctest runs each test in its own process, possibly in parallel.
  static inline const int kLlmPort = 20000 + static_cast<int>(getpid() % 5000) * 2;
  static inline const int kEmbedPort = kLlmPort + 1;
  static inline pid_t pid_ = 0;
  static inline std::string skip_;
  LlmConfig cfg_;
};

TEST_F(RealModel, PriorIsANormalisedDistributionOverExactlyTheOptions) {
  std::remove(cfg_.cache_path.c_str());
  Gateway gw(cfg_);
  const std::vector<std::string> rooms = {"kitchen", "bathroom", "bedroom", "garage",
                                          "living_room"};
  Reply r = gw.Prior(PriorKind::kRoom, "toaster", rooms);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.options, rooms);
  ASSERT_EQ(r.distribution.size(), rooms.size());
  double sum = 0;
  for (double p : r.distribution) {
    EXPECT_GE(p, cfg_.prob_floor / (1 + rooms.size() * cfg_.prob_floor) - 1e-12);
    sum += p;
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
  Reply s = gw.Prior(PriorKind::kSurface, "toaster",
                     {"counter in kitchen", "sink in kitchen", "fridge in kitchen"});
  ASSERT_TRUE(s.ok()) << s.reason;
  EXPECT_EQ(s.distribution.size(), 3u);
  // A repeat is a cache hit with zero HTTP calls.
  const int64_t calls = gw.stats().http_calls;
  Reply again = gw.Prior(PriorKind::kRoom, "toaster", rooms);
  EXPECT_TRUE(again.cached);
  EXPECT_EQ(again.http_calls, 0);
  EXPECT_EQ(gw.stats().http_calls, calls);
  EXPECT_EQ(again.distribution, r.distribution);
}

TEST_F(RealModel, EmbeddingHas384UnitDimensionsAndRepeatsFromCache) {
  std::remove(cfg_.cache_path.c_str());
  Gateway gw(cfg_);
  Reply e = gw.Embedding("A toaster is used to toast bread.");
  ASSERT_TRUE(e.ok()) << e.reason;
  ASSERT_EQ(e.vector.size(), 384u);
  double n = 0;
  for (float v : e.vector) n += double(v) * v;
  EXPECT_NEAR(std::sqrt(n), 1.0, 1e-4);  // L2-normalised as sentence-transformers does
  Reply again = gw.Embedding("A toaster is used to toast bread.");
  EXPECT_TRUE(again.cached);
  EXPECT_EQ(again.http_calls, 0);
  EXPECT_EQ(again.vector, e.vector);
  Reply sim = gw.Similarity("toaster", "kettle");
  EXPECT_NE(sim.status, ReplyStatus::kError) << sim.reason;
  EXPECT_GE(sim.value, -1.0);
  EXPECT_LE(sim.value, 1.0);
}

}  // namespace
}  // namespace coco::llm
