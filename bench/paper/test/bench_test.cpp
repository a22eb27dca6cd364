// Statistics and CSV bookkeeping of coco_bench, against values worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "coco/bench/bench.h"

namespace coco::bench {
namespace {

TEST(BenchStats, TQuantileIsExact) {
  // Student t, two-sided 95 % (the 0.975 quantile), to the tables' 4-5 digits.
  EXPECT_NEAR(TQuantile975(1), 12.7062, 1e-4);
  EXPECT_NEAR(TQuantile975(2), 4.30265, 1e-5);
  EXPECT_NEAR(TQuantile975(4), 2.77645, 1e-5);
  EXPECT_NEAR(TQuantile975(30), 2.04227, 1e-5);
  EXPECT_NEAR(TQuantile975(49), 2.00958, 1e-5);  // 50 households: df 49 (the old table: 2.021)
  EXPECT_NEAR(TQuantile975(99), 1.98422, 1e-5);  // (the old table: 2.000)
  EXPECT_NEAR(TQuantile975(100000), 1.95998, 1e-5);
  EXPECT_TRUE(std::isnan(TQuantile975(0)));
}

TEST(BenchStats, MeanWithCiByHand) {
  // x = 1,2,3,4: mean 2.5, sample sd sqrt(5/3) = 1.290994, t(3) = 3.182446,
  // half width = 3.182446 * 1.290994 / 2 = 2.054260.
  const MeanCi c = MeanWithCi({1, 2, 3, 4});
  EXPECT_EQ(c.n, 4);
  EXPECT_DOUBLE_EQ(c.mean, 2.5);
  EXPECT_NEAR(c.half_width, 3.182446 * std::sqrt(5.0 / 3.0) / 2.0, 1e-6);
  EXPECT_NEAR(c.half_width, 2.054260, 1e-6);
  EXPECT_TRUE(std::isnan(MeanWithCi({7}).half_width));
}

TEST(BenchStats, PairedDifferenceUsesCommonHouseholdsOnly) {
  // Households 1,2,3 in both: d = 2, 4, 6 -> mean 4, sd 2, t(2) = 4.302653, hw = 4.968276.
  const std::map<uint64_t, double> m = {{1, 12}, {2, 14}, {3, 16}, {9, 1000}};
  const std::map<uint64_t, double> ref = {{1, 10}, {2, 10}, {3, 10}};
  const MeanCi d = PairedDifference(m, ref);
  EXPECT_EQ(d.n, 3);
  EXPECT_DOUBLE_EQ(d.mean, 4.0);
  EXPECT_NEAR(d.half_width, 4.302653 * 2.0 / std::sqrt(3.0), 1e-6);
}

TEST(BenchStats, BestMethodIsLowestMeanFirstOnTies) {
  const std::map<std::string, std::map<uint64_t, double>> by = {
      {"baseline", {{1, 5}, {2, 7}}}, {"mcqa", {{1, 6}, {2, 6}}}, {"oracle", {{1, 1}, {2, 2}}}};
  EXPECT_EQ(BestMethod(by, {"baseline", "mcqa"}), "baseline");  // both mean 6: first wins
  EXPECT_EQ(BestMethod(by, {"baseline", "mcqa", "oracle"}), "oracle");
}

TEST(BenchCsv, RoundTripAndCutRowIsDropped) {
  const std::string dir = ::testing::TempDir() + "/bench_csv_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/episodes.csv";
  EpisodeRow a{"6r12s", 18089641301062367183ull, "mcqa", true, 3, 0.25, 100.5, 4, 12.5, 1};
  EpisodeRow b = a;
  b.method = "baseline";
  {
    EpisodeWriter w(path);
    w.Append(a);
    w.Append(b);
  }
  auto rows = ReadEpisodes(path);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].household_seed, 18089641301062367183ull);
  EXPECT_EQ(rows[0].replans, 3);
  EXPECT_DOUBLE_EQ(rows[0].time_s(), 100.75);
  EXPECT_EQ(rows[1].method, "baseline");
  // A kill mid-row: the partial line is ignored by the reader and removed by the writer.
  { std::ofstream(path, std::ios::app) << "6r12s,123,lg"; }
  EXPECT_EQ(ReadEpisodes(path).size(), 2u);
  {
    EpisodeWriter w(path);
    b.method = "lgbu";
    w.Append(b);
  }
  rows = ReadEpisodes(path);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2].method, "lgbu");
}

TEST(BenchCsv, WrongHeaderNamesTheFile) {
  const std::string path = ::testing::TempDir() + "/bench_bad_header.csv";
  { std::ofstream(path) << "a,b,c\n"; }
  try {
    ReadEpisodes(path);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":1"), std::string::npos) << e.what();
  }
}

TEST(BenchSummary, TablesHaveEveryMethodAndZeroForTheBest) {
  std::vector<EpisodeRow> rows;
  for (uint64_t s = 1; s <= 3; ++s) {
    rows.push_back({"4r8s", s, "baseline", true, static_cast<int>(2 * s), 0, 10.0 * s, 1, 0, 0});
    rows.push_back({"4r8s", s, "mcqa", true, static_cast<int>(s), 0, 5.0 * s, 1, 0, 0});
  }
  const std::string md = SummaryMarkdown(rows, {"4r8s"}, {"baseline", "mcqa"}, false);
  // Replans: baseline - mcqa = 1,2,3 -> 2.0 ± 4.302653 * 1 / sqrt(3) = 2.484.
  EXPECT_NE(md.find("| **Baseline** | 2.0 ± 2.5 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| **MCQA** | 0 |"), std::string::npos) << md;
  // Time: baseline - mcqa = 5,10,15 -> 10.0 ± 4.302653 * 5 / sqrt(3) = 12.42.
  EXPECT_NE(md.find("| **Baseline** | 10.0 ± 12.4 |"), std::string::npos) << md;
  // Reduction against Baseline: 1 - 10/20 = 50%.
  EXPECT_NE(md.find("| MCQA | 50.0 | 1 |"), std::string::npos) << md;
}

TEST(BenchSummary, StarMarksStatisticallySuperiorBest) {
  // Replans baseline 3,5,7 vs mcqa 1,2,3: d = 2,3,4 -> mean 3, sd 1, hw 4.302653/sqrt(3) = 2.484;
  // 3 - 2.484 > 0: the best (MCQA) is statistically superior to Baseline.
  std::vector<EpisodeRow> rows;
  for (uint64_t s = 1; s <= 3; ++s) {
    rows.push_back({"4r8s", s, "baseline", true, static_cast<int>(1 + 2 * s), 0, 1, 1, 0, 0});
    rows.push_back({"4r8s", s, "mcqa", true, static_cast<int>(s), 0, 1, 1, 0, 0});
  }
  const std::string md = SummaryMarkdown(rows, {"4r8s"}, {"baseline", "mcqa"}, false);
  EXPECT_NE(md.find("| **Baseline** | 3.0 ± 2.5 * |"), std::string::npos) << md;
}

TEST(BenchSummary, OracleIsAReferenceNotTheBest) {
  // Oracle replans 0 everywhere, MCQA 1,2,3: MCQA is the best (0), Oracle's row is
  // 0 - (1,2,3) -> -2.0 ± 2.5.
  std::vector<EpisodeRow> rows;
  for (uint64_t s = 1; s <= 3; ++s) {
    rows.push_back({"4r8s", s, "mcqa", true, static_cast<int>(s), 0, 1, 1, 0, 0});
    rows.push_back({"4r8s", s, "oracle", true, 0, 0, 1, 1, 0, 0});
  }
  const std::string md = SummaryMarkdown(rows, {"4r8s"}, {"mcqa", "oracle"}, false);
  EXPECT_NE(md.find("| **MCQA** | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| **Oracle (reference)** | -2.0 ± 2.5 |"), std::string::npos) << md;
}

TEST(BenchSummary, CsvHasTheNumbersBehindTheTables) {
  // Baseline 10, 20, 30 s; MCQA 8, 14, 26 s: d = -2, -6, -4 -> mean -4, sd 2,
  // CI 4.302653 * 2 / sqrt(3) = 4.968276; reduction 1 - 16 / 20 = 0.2.
  std::vector<EpisodeRow> rows;
  const double base[] = {10, 20, 30}, mcqa[] = {8, 14, 26};
  for (uint64_t s = 1; s <= 3; ++s) {
    rows.push_back({"4r8s", s, "baseline", true, 2, 0, base[s - 1], 1, 0, 0});
    rows.push_back({"4r8s", s, "mcqa@standin_q1", s != 2, 1, 0, mcqa[s - 1], 1, 0, 1});
  }
  const std::string csv = SummaryCsv(rows, {"4r8s"}, {"baseline", "mcqa@standin_q1"});
  EXPECT_NE(csv.find("4r8s,baseline,Baseline,0,3,3,0,20,24.84"), std::string::npos) << csv;
  EXPECT_NE(csv.find("4r8s,mcqa@standin_q1,MCQA [standin_q1],1,3,2,3,16,"), std::string::npos)
      << csv;
  EXPECT_NE(csv.find(",-4,4.96828,-1,0,0.2\n"), std::string::npos) << csv;
  EXPECT_TRUE(IsReference("mcqa@standin_q1"));
  EXPECT_FALSE(IsReference("mcqa@uncalibrated"));
  EXPECT_TRUE(IsReference("human_answers"));
  const std::string md = SummaryMarkdown(rows, {"4r8s"}, {"baseline", "mcqa@standin_q1"}, false);
  EXPECT_NE(md.find("| MCQA [standin_q1] (reference) | -4.0 ± 5.0 |"), std::string::npos) << md;
}

// A row answered by the stand-in is a reference by the model that answered it, whatever its
// label: plain "mcqa" rows of a stand-in run are never the best method and are marked.
TEST(BenchSummary, AStandinRowIsAReferenceByItsModelNotItsLabel) {
  // Baseline 10, 20, 30 s; stand-in "mcqa" 5, 6, 7 s (mean 6: the lowest).
  std::vector<EpisodeRow> rows;
  for (uint64_t s = 1; s <= 3; ++s) {
    EpisodeRow b{"4r8s", s, "baseline", true, 2, 0, 10.0 * s, 1, 0, 0};
    b.llm = "gemma-3-270m-q4_k_m@http://127.0.0.1:18081/v1";
    rows.push_back(b);
    EpisodeRow m{"4r8s", s, "mcqa", true, 1, 0, 4.0 + s, 1, 0, 0};
    m.llm = "annotator-standin-q1.00@http://127.0.0.1:18085/v1";
    rows.push_back(m);
  }
  EXPECT_TRUE(IsStandinLlm("annotator-standin-q0.50@http://127.0.0.1:18085/v1"));
  EXPECT_FALSE(IsStandinLlm("gemma-3-270m-q4_k_m@http://127.0.0.1:18081/v1"));
  EXPECT_EQ(ReferenceLabels(rows), std::set<std::string>{"mcqa"});
  const std::string md = SummaryMarkdown(rows, {"4r8s"}, {"baseline", "mcqa"}, false);
  EXPECT_NE(md.find("| **Baseline** | 0 |"), std::string::npos) << md;  // not the stand-in
  // d = 5-10, 6-20, 7-30 = -5, -14, -23: mean -14.
  EXPECT_NE(md.find("| **MCQA (reference)** | -14.0 ±"), std::string::npos) << md;
  const std::string csv = SummaryCsv(rows, {"4r8s"}, {"baseline", "mcqa"});
  EXPECT_NE(csv.find("4r8s,mcqa,MCQA,1,3,"), std::string::npos) << csv;
}

// Table II's best method is one of the paper's methods as they are, never a @variant.
TEST(BenchSummary, BestMethodIsNeverAVariant) {
  std::vector<EpisodeRow> rows;
  for (uint64_t s = 1; s <= 3; ++s) {
    rows.push_back({"4r8s", s, "mcqa", true, 1, 0, 20.0, 1, 0, 0});
    rows.push_back({"4r8s", s, "mcqa@gemma_raw", true, 1, 0, 10.0, 1, 0, 0});
  }
  const std::string md = SummaryMarkdown(rows, {"4r8s"}, {"mcqa", "mcqa@gemma_raw"}, false);
  EXPECT_NE(md.find("| **MCQA** | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| **MCQA [gemma_raw]** | -10.0 ± 0.0 |"), std::string::npos) << md;
}

// The columns of living-in-a-home runs round-trip; a file of the first version (10 columns)
// is read with them at their defaults; appending to it is refused.
TEST(BenchCsv, NewColumnsRoundTripAndTheOldHeaderIsRead) {
  const std::string dir = ::testing::TempDir() + "/bench_csv_v2_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/episodes.csv";
  EpisodeRow a{"6r12s", 7, "mcqa_comodel", true, 3, 0.25, 100.5, 4, 12.5, 0};
  a.llm = "gemma-3-270m-q4_k_m@http://127.0.0.1:18081/v1";
  a.task_index = 7;
  a.memory = true;
  a.target = "alarm_clock";
  a.target_known = true;
  a.moves_before_found = 1;
  a.move_rate_per_h = 0.0731234;
  a.move_rate_lo_per_h = 0.0316228;
  a.move_rate_hi_per_h = 0.125893;
  a.true_move_rate_per_h = 0.105361;
  {
    EpisodeWriter w(path);
    w.Append(a);
  }
  const auto rows = ReadEpisodes(path);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].llm, a.llm);
  EXPECT_EQ(rows[0].task_index, 7);
  EXPECT_TRUE(rows[0].memory);
  EXPECT_EQ(rows[0].target, "alarm_clock");
  EXPECT_TRUE(rows[0].target_known);
  EXPECT_EQ(rows[0].moves_before_found, 1);
  EXPECT_DOUBLE_EQ(rows[0].move_rate_per_h, 0.0731234);
  EXPECT_DOUBLE_EQ(rows[0].true_move_rate_per_h, 0.105361);
  EXPECT_EQ(ToCsvLine(rows[0]), ToCsvLine(a));
  // No rate (memory off, single tasks): empty fields, read back as NaN.
  EpisodeRow none = a;
  none.move_rate_per_h = none.move_rate_lo_per_h = none.move_rate_hi_per_h =
      none.true_move_rate_per_h = std::numeric_limits<double>::quiet_NaN();
  const std::string line = ToCsvLine(none);
  EXPECT_EQ(line.substr(line.size() - 4), ",,,,");
  // A file of the version before the rate columns is read with them empty.
  const std::string v2 = dir + "/v2.csv";
  std::ofstream(v2) << "layout,household_seed,method,success,replans,planning_s,execution_s,"
                       "detects,base_distance,fallbacks,llm,task_index,memory,target,"
                       "target_known,moves_before_found\n"
                       "6r12s,7,baseline,1,3,0.25,100.5,4,12.5,0,,2,1,mug,1,1\n";
  const auto r2 = ReadEpisodes(v2);
  ASSERT_EQ(r2.size(), 1u);
  EXPECT_EQ(r2[0].task_index, 2);
  EXPECT_TRUE(std::isnan(r2[0].move_rate_per_h));
  const std::string old = dir + "/old.csv";
  std::ofstream(old) << "layout,household_seed,method,success,replans,planning_s,execution_s,"
                        "detects,base_distance,fallbacks\n4r8s,5,baseline,1,2,0.5,10,3,4.5,0\n";
  const auto o = ReadEpisodes(old);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].replans, 2);
  EXPECT_EQ(o[0].task_index, 1);
  EXPECT_FALSE(o[0].memory);
  EXPECT_THROW(EpisodeWriter{old}, std::runtime_error);
  EpisodeRow bad = a;
  bad.target = "a,b";
  EXPECT_THROW(ToCsvLine(bad), std::invalid_argument);
}

// living.md's learned-rate table, by hand: three households, two tasks, memory on. At task 2
// the memory had learned 0.05 [0.04, 0.08], 0.1 [0.08, 0.126] and 0.2 [0.1, 0.3] against the
// benchmark's 0.105: median 0.1, two intervals hold it, one lies below it.
TEST(LivingSummary, TheLearnedRateAgainstTheBenchmarksByHand) {
  std::vector<EpisodeRow> rows;
  const double rate[3][3] = {{0.05, 0.04, 0.08}, {0.1, 0.08, 0.126}, {0.2, 0.1, 0.3}};
  for (int h = 0; h < 3; ++h)
    for (const bool mem : {false, true})
      for (int t = 1; t <= 2; ++t) {
        EpisodeRow r{"6r12s", static_cast<uint64_t>(h + 1), "baseline", true, 1, 0.0, 100.0, 1, 1.0,
                     0};
        r.task_index = t;
        r.memory = mem;
        if (mem && t == 2) {
          r.move_rate_per_h = rate[h][0];
          r.move_rate_lo_per_h = rate[h][1];
          r.move_rate_hi_per_h = rate[h][2];
          r.true_move_rate_per_h = 0.105;
        }
        rows.push_back(r);
      }
  const std::string md = LivingMarkdown(rows, {"6r12s"}, {"baseline"});
  EXPECT_NE(md.find("moved things at 0.105 per hour"), std::string::npos) << md;
  EXPECT_NE(md.find("| 6r12s | Baseline | 0.1 | 2 of 3 | 1 of 3 |"), std::string::npos) << md;
  // Nothing moved (p = 0): no interval can hold a rate of 0, and the table says so.
  for (auto& r : rows)
    if (!std::isnan(r.move_rate_per_h)) r.true_move_rate_per_h = 0.0;
  EXPECT_NE(
      LivingMarkdown(rows, {"6r12s"}, {"baseline"}).find("| 6r12s | Baseline | 0.1 | - | - |"),
      std::string::npos);
  // Without rates (memory off, or an older file) there is no such table.
  for (auto& r : rows) r.move_rate_per_h = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(LivingMarkdown(rows, {"6r12s"}, {"baseline"}).find("Learned move rate"),
            std::string::npos);
}

}  // namespace
}  // namespace coco::bench
