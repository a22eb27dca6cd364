#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "coco/llm/cache.h"

namespace coco::llm {
namespace {

std::string TempPath(const std::string& name) {
  return testing::TempDir() + "/coco_llm_" + std::to_string(getpid()) + "_" + name;
}

TEST(Cache, MissPutHitAndPersistence) {
  const std::string db = TempPath("cache.sqlite");
  std::remove(db.c_str());
  const std::string key = ResponseCache::MakeKey("http://127.0.0.1:1/v1/completions", R"({"a":1})");
  {
    ResponseCache c(db);
    EXPECT_FALSE(c.Get(key).has_value());
    EXPECT_EQ(c.misses(), 1);
    c.Put(key, "completions", "m", R"({"choices":[]})");
    ASSERT_TRUE(c.Get(key).has_value());
    EXPECT_EQ(c.hits(), 1);
    EXPECT_EQ(c.Size(), 1);
  }
  ResponseCache again(db);  // survives reopening
  auto v = again.Get(key);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(*v, R"({"choices":[]})");
  // A different body (e.g. another parameter) is a different key.
  EXPECT_FALSE(
      again.Get(ResponseCache::MakeKey("http://127.0.0.1:1/v1/completions", R"({"a":2})")));
}

TEST(Cache, ExportImportRoundTrip) {
  const std::string db1 = TempPath("c1.sqlite"), db2 = TempPath("c2.sqlite"),
                    file = TempPath("c.jsonl");
  std::remove(db1.c_str());
  std::remove(db2.c_str());
  ResponseCache a(db1);
  a.Put("k1", "completions", "m", "v1\nwith newline");
  a.Put("k2", "embeddings", "e", "v2");
  EXPECT_EQ(a.Export(file), 2);
  ResponseCache b(db2);
  EXPECT_EQ(b.Import(file), 2);
  EXPECT_EQ(b.Size(), 2);
  EXPECT_EQ(*b.Get("k1"), "v1\nwith newline");
  // Malformed import names file and line, and leaves the cache unchanged (one transaction).
  {
    std::ofstream(file) << R"({"key":"k3","endpoint":"e","model":"m","response":"r"})"
                        << "\n{bad\n";
  }
  try {
    b.Import(file);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file + ":2"), std::string::npos) << e.what();
  }
  EXPECT_EQ(b.Size(), 2);
  EXPECT_FALSE(b.Get("k3").has_value());
}

TEST(Cache, UnopenablePathIsAnError) {
  EXPECT_THROW(ResponseCache("/nonexistent-dir/x/y.sqlite"), std::runtime_error);
}

}  // namespace
}  // namespace coco::llm
