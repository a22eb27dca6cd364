// The gateway's response cache on a full disk. The chaos soak's gateway, restarted while the
// state disk was full, exited at once ("disk I/O error in: PRAGMA journal_mode=WAL") and so
// restarted in a loop until the supervisor gave up: the node now comes up without its cache,
// says so (cache_problem, the heartbeat) and opens it again when it can. A write that fails
// (answer not cached) never fails the answer and is counted and reported.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "coco/llm/cache.h"
#include "coco/llm/gateway.h"
#include "fake_server.h"

namespace coco::llm {
namespace {

LlmConfig CachedConfig(const std::string& url, const std::string& cache) {
  LlmConfig c;
  c.completions_base_url = url;
  c.embeddings_base_url = url;
  c.cache_path = cache;
  c.prior.source = "model";
  c.prior_examples = 0;
  c.max_retries = 0;
  c.request_timeout_s = 5.0;
  c.cache_retry_s = 0.2;
  return c;
}

test::FakeResponse CacheCloze(const test::FakeRequest&) {
  return {200, test::ContentFormReply({{" kitchen", -1.0}, {" bath", -3.0}, {" garage", -5.0}}), "",
          0};
}

const std::vector<std::string> kCacheRooms = {"kitchen", "bathroom", "garage"};

TEST(CacheFailure, AGatewayWhoseCacheCannotBeOpenedAnswersWithoutItAndOpensItLater) {
  test::FakeServer srv(CacheCloze);
  const std::string dir = ::testing::TempDir() + "/llm_cache_later_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  const std::string path = dir + "/llm_cache.sqlite";  // its folder does not exist yet
  EXPECT_THROW(Gateway(CachedConfig(srv.base_url(), path)), std::runtime_error);  // tools: loud
  Gateway gw(CachedConfig(srv.base_url(), path), Gateway::CacheMode::kOptional);
  EXPECT_NE(gw.cache_problem().find("cache unavailable"), std::string::npos) << gw.cache_problem();
  EXPECT_NE(gw.cache_problem().find(path), std::string::npos) << gw.cache_problem();
  const Reply a = gw.Prior(PriorKind::kRoom, "toaster", kCacheRooms);
  EXPECT_EQ(a.status, ReplyStatus::kOk) << a.reason;
  std::filesystem::create_directories(dir);
  usleep(300000);  // past cache_retry_s
  const Reply b = gw.Prior(PriorKind::kRoom, "kettle", kCacheRooms);
  EXPECT_EQ(b.status, ReplyStatus::kOk) << b.reason;
  EXPECT_EQ(gw.cache_problem(), "");
  ASSERT_NE(gw.cache(), nullptr);
  EXPECT_GT(gw.cache()->Size(), 0);  // the second answer was cached
  std::filesystem::remove_all(dir);
}

TEST(CacheFailure, AFailedCacheWriteIsCountedAndReportedNotAFailedAnswer) {
  test::FakeServer srv([](const test::FakeRequest&) {  // 200 kB: more than the disk has left
    std::string body =
        test::ContentFormReply({{" kitchen", -1.0}, {" bath", -3.0}, {" garage", -5.0}});
    body.insert(body.rfind('}'), ", \"pad\": \"" + std::string(200000, 'x') + "\"");
    return test::FakeResponse{200, body, "", 0};
  });
  const std::string dir = ::testing::TempDir() + "/llm_cache_full_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/llm_cache.sqlite";
  { ResponseCache warm(path); }  // created and in WAL mode while writes still work
  const pid_t child = ::fork();
  if (child == 0) {  // a nearly full disk: 64 kB per file (the cache's index of 32 kB fits)
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit lim{64 * 1024, RLIM_INFINITY};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    Gateway gw(CachedConfig(srv.base_url(), path), Gateway::CacheMode::kOptional);
    const Reply r = gw.Prior(PriorKind::kRoom, "toaster", kCacheRooms);
    int code = 0;
    if (r.status != ReplyStatus::kOk)
      code = 10;
    else if (gw.stats().cache_write_errors < 1)
      code = 11;
    else if (gw.cache_problem().find("cache writes failing") == std::string::npos)
      code = 12;
    std::_Exit(code);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "10: the answer failed, 11: not counted, 12: not reported";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace coco::llm
