#include "coco/llm/cache.h"

#include <sqlite3.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace coco::llm {
namespace {

struct Stmt {
  sqlite3_stmt* s = nullptr;
  Stmt(sqlite3* db, const char* sql) {
    if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("llm cache: cannot prepare: ") + sqlite3_errmsg(db));
  }
  ~Stmt() { sqlite3_finalize(s); }
  void Bind(int i, const std::string& v) {
    sqlite3_bind_text(s, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
};

std::string Column(sqlite3_stmt* s, int i) {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(s, i));
  return p ? std::string(p, static_cast<size_t>(sqlite3_column_bytes(s, i))) : std::string();
}

}  // namespace

ResponseCache::ResponseCache(const std::string& path) : path_(path) {
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("llm cache: cannot open '" + path + "': " + msg +
                             " (set llm.cache_path)");
  }
  sqlite3_busy_timeout(db_, 5000);  // [ms] another process may hold the write lock briefly
  Exec("PRAGMA journal_mode=WAL");
  Exec(
      "CREATE TABLE IF NOT EXISTS responses (key TEXT PRIMARY KEY, endpoint TEXT NOT NULL, "
      "model TEXT NOT NULL, response TEXT NOT NULL, created_utc INTEGER NOT NULL)");
}

ResponseCache::~ResponseCache() { sqlite3_close(db_); }

void ResponseCache::Exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : "?";
    sqlite3_free(err);
    throw std::runtime_error("llm cache '" + path_ + "': " + msg + " in: " + sql);
  }
}

std::string ResponseCache::MakeKey(const std::string& url, const std::string& canonical_body) {
  return url + "\n" + canonical_body;
}

std::optional<std::string> ResponseCache::Get(const std::string& key) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt st(db_, "SELECT response FROM responses WHERE key = ?1");
  st.Bind(1, key);
  if (sqlite3_step(st.s) == SQLITE_ROW) {
    ++hits_;
    return Column(st.s, 0);
  }
  ++misses_;
  return std::nullopt;
}

void ResponseCache::Put(const std::string& key, const std::string& endpoint,
                        const std::string& model, const std::string& response) {
  std::lock_guard<std::mutex> lock(mu_);
  Exec("BEGIN IMMEDIATE");
  try {
    Stmt st(db_,
            "INSERT OR REPLACE INTO responses (key, endpoint, model, response, created_utc) "
            "VALUES (?1, ?2, ?3, ?4, strftime('%s','now'))");
    st.Bind(1, key);
    st.Bind(2, endpoint);
    st.Bind(3, model);
    st.Bind(4, response);
    if (sqlite3_step(st.s) != SQLITE_DONE)
      throw std::runtime_error("llm cache '" + path_ + "': insert failed: " + sqlite3_errmsg(db_));
    Exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

int64_t ResponseCache::Size() {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt st(db_, "SELECT COUNT(*) FROM responses");
  sqlite3_step(st.s);
  return sqlite3_column_int64(st.s, 0);
}

int64_t ResponseCache::Export(const std::string& path) {
  std::lock_guard<std::mutex> lock(mu_);
  std::ofstream out(path);
  if (!out) throw std::runtime_error("llm cache export: cannot write '" + path + "'");
  Stmt st(db_, "SELECT key, endpoint, model, response FROM responses ORDER BY key");
  int64_t n = 0;
  while (sqlite3_step(st.s) == SQLITE_ROW) {
    nlohmann::json j = {{"key", Column(st.s, 0)},
                        {"endpoint", Column(st.s, 1)},
                        {"model", Column(st.s, 2)},
                        {"response", Column(st.s, 3)}};
    out << j.dump() << "\n";
    ++n;
  }
  out.flush();
  if (!out) throw std::runtime_error("llm cache export: write to '" + path + "' failed");
  return n;
}

int64_t ResponseCache::Import(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("llm cache import: cannot read '" + path + "'");
  std::lock_guard<std::mutex> lock(mu_);
  Exec("BEGIN IMMEDIATE");
  int64_t n = 0;
  try {
    Stmt st(db_,
            "INSERT OR REPLACE INTO responses (key, endpoint, model, response, created_utc) "
            "VALUES (?1, ?2, ?3, ?4, strftime('%s','now'))");
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      if (line.empty()) continue;
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(line);
        for (const char* f : {"key", "endpoint", "model", "response"})
          if (!j.contains(f) || !j[f].is_string())
            throw std::runtime_error(std::string("missing string field '") + f + "'");
      } catch (const std::exception& e) {
        throw std::runtime_error("llm cache import: " + path + ":" + std::to_string(lineno) + ": " +
                                 e.what());
      }
      sqlite3_reset(st.s);
      st.Bind(1, j["key"].get<std::string>());
      st.Bind(2, j["endpoint"].get<std::string>());
      st.Bind(3, j["model"].get<std::string>());
      st.Bind(4, j["response"].get<std::string>());
      if (sqlite3_step(st.s) != SQLITE_DONE)
        throw std::runtime_error("llm cache import: insert failed: " +
                                 std::string(sqlite3_errmsg(db_)));
      ++n;
    }
    Exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  return n;
}

}  // namespace coco::llm
