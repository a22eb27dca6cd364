// Episode rows on disk (coco/bench/bench.h): the episodes.csv header and line format (every
// version it has had), reading a file back, and the appending writer.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "coco/bench/bench.h"

namespace coco::bench {

namespace {
// The header of the first versions (before the llm, task and memory columns).
const char* kHeaderV1 =
    "layout,household_seed,method,success,replans,planning_s,execution_s,detects,"
    "base_distance,fallbacks";
// ... and of the versions before the learned move rate.
const std::string& HeaderV2() {
  static const std::string h =
      std::string(kHeaderV1) + ",llm,task_index,memory,target,target_known,moves_before_found";
  return h;
}
constexpr size_t kFieldsV1 = 10, kFieldsV2 = 16, kFields = 20;

// A rate field: empty for NaN (none), else %.6g ("inf" for a process that moves everything).
std::string RateField(double v) {
  if (std::isnan(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}
double ReadRate(const std::string& f) {
  return f.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(f);
}
}  // namespace

const std::string& CsvHeader() {
  static const std::string h =
      HeaderV2() + ",move_rate_per_h,move_rate_lo_per_h,move_rate_hi_per_h,true_move_rate_per_h";
  return h;
}

std::string ToCsvLine(const EpisodeRow& r) {
  for (const std::string* f : {&r.layout, &r.method, &r.llm, &r.target})
    if (f->find_first_of(",\n\r") != std::string::npos)
      throw std::invalid_argument("episodes.csv: field '" + *f + "' holds a comma or a newline");
  char buf[512];
  std::snprintf(buf, sizeof(buf), "%s,%llu,%s,%d,%d,%.6f,%.6f,%d,%.4f,%d,", r.layout.c_str(),
                static_cast<unsigned long long>(r.household_seed), r.method.c_str(),
                r.success ? 1 : 0, r.replans, r.planning_s, r.execution_s, r.detects,
                r.base_distance, r.fallbacks);
  return buf + r.llm + "," + std::to_string(r.task_index) + "," + (r.memory ? "1" : "0") + "," +
         r.target + "," + (r.target_known ? "1" : "0") + "," +
         std::to_string(r.moves_before_found) + "," + RateField(r.move_rate_per_h) + "," +
         RateField(r.move_rate_lo_per_h) + "," + RateField(r.move_rate_hi_per_h) + "," +
         RateField(r.true_move_rate_per_h);
}

namespace {

std::vector<std::string> SplitComma(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(line);
  while (std::getline(in, cur, ',')) out.push_back(cur);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

}  // namespace

std::vector<EpisodeRow> ReadEpisodes(const std::string& path) {
  std::vector<EpisodeRow> rows;
  std::ifstream in(path);
  if (!in) return rows;  // absent: nothing done yet
  std::string line;
  int n = 0;
  size_t fields = kFields;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (n == 1) {
      if (line == kHeaderV1) {
        fields = kFieldsV1;
      } else if (line == HeaderV2()) {
        fields = kFieldsV2;
      } else if (line != CsvHeader()) {
        throw std::runtime_error(path + ":1: header is '" + line + "', expected '" + CsvHeader() +
                                 "'");
      }
      continue;
    }
    const auto f = SplitComma(line);
    // A row cut short by a killed run (no newline yet) is dropped: it is re-run on resume.
    if (f.size() != fields) {
      if (in.peek() == EOF) break;
      throw std::runtime_error(path + ":" + std::to_string(n) + ": " + std::to_string(f.size()) +
                               " fields, expected " + std::to_string(fields) + " (" +
                               (fields == kFields     ? CsvHeader()
                                : fields == kFieldsV2 ? HeaderV2()
                                                      : std::string(kHeaderV1)) +
                               ")");
    }
    try {
      EpisodeRow r;
      r.layout = f[0];
      r.household_seed = std::stoull(f[1]);
      r.method = f[2];
      r.success = std::stoi(f[3]) != 0;
      r.replans = std::stoi(f[4]);
      r.planning_s = std::stod(f[5]);
      r.execution_s = std::stod(f[6]);
      r.detects = std::stoi(f[7]);
      r.base_distance = std::stod(f[8]);
      r.fallbacks = std::stoi(f[9]);
      if (fields >= kFieldsV2) {
        r.llm = f[10];
        r.task_index = std::stoi(f[11]);
        r.memory = std::stoi(f[12]) != 0;
        r.target = f[13];
        r.target_known = std::stoi(f[14]) != 0;
        r.moves_before_found = std::stoi(f[15]);
      }
      if (fields == kFields) {
        r.move_rate_per_h = ReadRate(f[16]);
        r.move_rate_lo_per_h = ReadRate(f[17]);
        r.move_rate_hi_per_h = ReadRate(f[18]);
        r.true_move_rate_per_h = ReadRate(f[19]);
      }
      rows.push_back(r);
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": bad number (" + e.what() + ")");
    }
  }
  return rows;
}

EpisodeWriter::EpisodeWriter(const std::string& path) {
  bool need_header = true;
  {
    std::ifstream in(path, std::ios::binary);
    if (in) {
      std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      in.close();
      if (!content.empty() && content.back() != '\n') {
        // A row cut short by a killed run: drop it (ReadEpisodes skipped it, so it is re-run).
        const size_t keep = content.rfind('\n') == std::string::npos ? 0 : content.rfind('\n') + 1;
        std::filesystem::resize_file(path, keep);
        content.resize(keep);
      }
      need_header = content.empty();
      const std::string first = content.substr(0, content.find('\n'));
      if (!need_header && first != CsvHeader())
        throw std::runtime_error(path + ":1: header is '" + first +
                                 "' (an earlier version's?), "
                                 "expected '" +
                                 CsvHeader() + "': write to a new --out folder");
    }
  }
  out_.open(path, std::ios::app);
  if (!out_) throw std::runtime_error("cannot open " + path + " for appending");
  if (need_header) out_ << CsvHeader() << '\n';
  out_.flush();
}

void EpisodeWriter::Append(const EpisodeRow& r) {
  std::lock_guard<std::mutex> lock(mu_);
  out_ << ToCsvLine(r) << '\n';
  out_.flush();
}

}  // namespace coco::bench
