// Persistent response cache in SQLite: key = base URL + endpoint + the canonical JSON request
// body (which holds model, prompt and every parameter); value = the raw HTTP response body.
// Caching raw bodies (not parsed answers) means a change in parsing or scoring re-uses the
// cache. Thread-safe (one connection behind a mutex); each write is its own transaction.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

struct sqlite3;

namespace coco::llm {

class ResponseCache {
 public:
  /// Opens (creates) the database at `path` (":memory:" for an in-memory cache). Throws
  /// std::runtime_error naming the path if it cannot be opened.
  explicit ResponseCache(const std::string& path);
  ~ResponseCache();
  ResponseCache(const ResponseCache&) = delete;
  ResponseCache& operator=(const ResponseCache&) = delete;

  static std::string MakeKey(const std::string& url, const std::string& canonical_body);

  std::optional<std::string> Get(const std::string& key);
  void Put(const std::string& key, const std::string& endpoint, const std::string& model,
           const std::string& response);
  int64_t Size();

  /// Writes every entry as JSON lines {"key","endpoint","model","response"}. Returns the count.
  int64_t Export(const std::string& path);
  /// Reads a file written by Export in one transaction (existing keys are replaced). Throws
  /// std::runtime_error naming the file and line on malformed input.
  int64_t Import(const std::string& path);

  int64_t hits() const { return hits_; }
  int64_t misses() const { return misses_; }
  const std::string& path() const { return path_; }

 private:
  void Exec(const std::string& sql);
  std::string path_;
  sqlite3* db_ = nullptr;
  std::mutex mu_;
  int64_t hits_ = 0;
  int64_t misses_ = 0;
};

}  // namespace coco::llm
