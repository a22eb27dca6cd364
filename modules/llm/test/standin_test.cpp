// The gateway's MCQA prior through the real OpenAI protocol, against the stand-in for a hosted
// model (modules/llm/model_servers/standin_server.py) on 127.0.0.1: the server is started on a free
// port with a synthetic annotation table written to the test's temp dir, and stopped by its
// pid at the end. Skips, saying why, only if /usr/bin/python3 is missing.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "coco/llm/gateway.h"

extern char** environ;

namespace coco::llm {
namespace {

constexpr const char* kPython = "/usr/bin/python3";

bool Exists(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

// apple: rooms kitchen 0.6, bathroom 0, living_room 0.2; receptacles in the kitchen.
constexpr const char* kTable = R"json({
  "normalisation": "positive", "source": "synthetic (standin_test.cpp)",
  "objects": {
    "apple": {"rooms": {"kitchen": 0.6, "bathroom": 0.0, "living_room": 0.2},
              "receptacles": {"kitchen": {"counter": 0.9, "sink": 0.1}}},
    "towel": {"rooms": {"kitchen": 0.1, "bathroom": 0.8, "living_room": 0.1},
              "receptacles": {"bathroom": {"rack": 0.9, "sink": 0.1}}}
  }
})json";

class Standin : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!Exists(kPython)) {
      skip_ = std::string(kPython) + " is missing: the stand-in server needs Python 3";
      return;
    }
    dir_ = testing::TempDir() + "/llm_standin_" + std::to_string(getpid());
    mkdir(dir_.c_str(), 0755);
    const std::string table = dir_ + "/annotations.json";
    std::ofstream(table) << kTable;
    log_ = dir_ + "/server.log";
    const std::string script =
        std::string(COCO_SOURCE_DIR) + "/modules/llm/model_servers/standin_server.py";
    std::vector<std::string> args = {kPython, script,    "--host", "127.0.0.1", "--port",
                                     "0",     "--table", table,    "--verbose"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    const int rc = posix_spawn(&pid_, kPython, &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
      pid_ = 0;
      start_error_ = "cannot start " + script;
      return;
    }
    // The server prints "standin_server: listening on 127.0.0.1:PORT" once it listens.
    const std::regex re("standin_server: listening on 127\\.0\\.0\\.1:([0-9]+)");
    for (int i = 0; i < 200 && port_ == 0; ++i) {
      std::ifstream in(log_);
      std::stringstream ss;
      ss << in.rdbuf();
      const std::string text = ss.str();
      std::smatch m;
      if (std::regex_search(text, m, re)) {
        port_ = std::stoi(m[1]);
        break;
      }
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = 0;
        start_error_ = "standin_server exited at start: " + text;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (port_ == 0) start_error_ = "standin_server printed no port within 10 s (log " + log_ + ")";
  }
  static void TearDownTestSuite() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      int st = 0;
      waitpid(pid_, &st, 0);
      pid_ = 0;
    }
  }
  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << skip_;
    ASSERT_TRUE(start_error_.empty()) << start_error_;
  }

  static LlmConfig Config(const std::string& model, int orders) {
    LlmConfig c;
    c.completions_base_url = "http://127.0.0.1:" + std::to_string(port_) + "/v1";
    c.embeddings_base_url = c.completions_base_url;
    c.model = model;
    c.prior.source = "model";
    c.prior_mode = "mcqa";
    c.mcqa_endpoint = "chat";
    c.mcqa_top_logprobs = 20;
    c.mcqa_orders = orders;
    c.prior_examples = 0;
    c.cache_path = "";
    c.max_retries = 0;
    return c;
  }

  static inline pid_t pid_ = 0;
  static inline int port_ = 0;
  static inline std::string skip_, start_error_, dir_, log_;
};

const std::vector<std::string> kRooms = {"kitchen", "bathroom", "living_room"};

TEST_F(Standin, QualityOneGivesTheTableOverTheOfferedRooms) {
  const std::vector<double> table = {0.6, 0.0, 0.2};
  for (int orders : {1, 3}) {
    Gateway gw(Config("annotator-standin-q1.00", orders));
    const Reply r = gw.ModelPrior(PriorKind::kRoom, "apple", kRooms);
    ASSERT_TRUE(r.ok()) << r.reason;
    EXPECT_EQ(gw.stats().fallbacks, 0);
    EXPECT_EQ(r.http_calls, orders);
    ASSERT_EQ(r.distribution.size(), kRooms.size());
    for (size_t i = 0; i < kRooms.size(); ++i)
      EXPECT_NEAR(r.distribution[i], table[i] / 0.8, 0.02) << kRooms[i] << " orders " << orders;
  }
  // Two of the three rooms: renormalised over what is offered.
  Gateway gw(Config("annotator-standin-q1.00", 2));
  const Reply r = gw.ModelPrior(PriorKind::kRoom, "apple", {"living_room", "kitchen"});
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_NEAR(r.distribution[0], 0.25, 0.02);
  EXPECT_NEAR(r.distribution[1], 0.75, 0.02);
}

TEST_F(Standin, QualityZeroIsUniform) {
  for (int orders : {1, 3}) {
    Gateway gw(Config("annotator-standin-q0.00", orders));
    const Reply r = gw.ModelPrior(PriorKind::kRoom, "apple", kRooms);
    ASSERT_TRUE(r.ok()) << r.reason;
    EXPECT_EQ(gw.stats().fallbacks, 0);
    for (double p : r.distribution) EXPECT_NEAR(p, 1.0 / 3.0, 1e-9);
  }
}

TEST_F(Standin, SurfaceQuestionGivesTheReceptacleWeights) {
  for (int orders : {1, 2}) {
    Gateway gw(Config("annotator-standin-q1.00", orders));
    const Reply r =
        gw.ModelPrior(PriorKind::kSurface, "apple", {"counter in kitchen", "sink in kitchen"});
    ASSERT_TRUE(r.ok()) << r.reason;
    EXPECT_EQ(gw.stats().fallbacks, 0);
    ASSERT_EQ(r.distribution.size(), 2u);
    EXPECT_NEAR(r.distribution[0], 0.9, 0.02);
    EXPECT_NEAR(r.distribution[1], 0.1, 0.02);
  }
}

TEST_F(Standin, IntermediateQualityIsADeterministicDistribution) {
  std::vector<double> first;
  for (int run = 0; run < 2; ++run) {
    Gateway gw(Config("annotator-standin-q0.50", 3));
    const Reply r = gw.ModelPrior(PriorKind::kRoom, "towel", kRooms);
    ASSERT_TRUE(r.ok()) << r.reason;
    double sum = 0;
    for (double p : r.distribution) sum += p;
    EXPECT_NEAR(sum, 1.0, 1e-9);
    if (run == 0)
      first = r.distribution;
    else
      EXPECT_EQ(r.distribution, first);
  }
}

TEST_F(Standin, UnknownModelIsAFallbackNamingTheCause) {
  LlmConfig c = Config("gpt-4o", 1);
  Gateway gw(c);
  const Reply r = gw.ModelPrior(PriorKind::kRoom, "apple", kRooms);
  EXPECT_EQ(r.status, ReplyStatus::kFallback);
  EXPECT_NE(r.reason.find("404"), std::string::npos) << r.reason;
  for (double p : r.distribution) EXPECT_NEAR(p, 1.0 / 3.0, 1e-9);
}

}  // namespace
}  // namespace coco::llm
