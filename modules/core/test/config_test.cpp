#include "coco/core/config.h"

#include <gtest/gtest.h>

namespace coco::core {
namespace {

struct DemoEstimatorConfig {
  double p_fn = 0.01;
  double p_fp = 0.01;
  int particles = 1000;
  std::string method = "baseline";
  void Read(ConfigReader& r) {
    r.Get("p_fn", &p_fn, Range::Unit(), Presence::kRequired);
    r.Get("p_fp", &p_fp, Range::Unit());
    r.Get("particles", &particles, Range::Positive());
    r.GetChoice("method", &method, {"baseline", "comodel"});
  }
};

std::string ErrorOf(const std::string& yaml) {
  try {
    ConfigReader root = ConfigReader::FromString(yaml, "config/x.yaml");
    DemoEstimatorConfig cfg;
    ReadSection(root, "estimator", &cfg);
    root.FinishSections(KnownConfigSections());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, ReadsValuesAndKeepsDefaults) {
  ConfigReader root = ConfigReader::FromString("estimator:\n  p_fn: 0.2\n", "x.yaml");
  DemoEstimatorConfig cfg;
  ReadSection(root, "estimator", &cfg);
  EXPECT_DOUBLE_EQ(cfg.p_fn, 0.2);
  EXPECT_DOUBLE_EQ(cfg.p_fp, 0.01);
  EXPECT_EQ(cfg.particles, 1000);
}

TEST(Config, WrongTypeNamesFileLineColumnAndKey) {
  // Line 12, column 3: the key p_fn of the estimator section.
  std::string yaml;
  for (int i = 0; i < 10; ++i) yaml += "# comment\n";
  yaml += "estimator:\n  p_fn: high\n";
  EXPECT_EQ(ErrorOf(yaml),
            "config/x.yaml:12:3: key 'estimator.p_fn': expected a number in [0,1], got \"high\"");
}

TEST(Config, OutOfRange) {
  EXPECT_EQ(ErrorOf("estimator:\n  p_fn: 1.5\n"),
            "config/x.yaml:2:3: key 'estimator.p_fn': expected a number in [0,1], got 1.5");
}

TEST(Config, TypoedKeyIsUnknownWithSuggestion) {
  EXPECT_EQ(ErrorOf("estimator:\n  p_fn: 0.1\n  p_fpp: 0.2\n"),
            "config/x.yaml:3:3: key 'estimator.p_fpp': unknown key (did you mean 'p_fp'?)");
}

TEST(Config, MissingRequiredKey) {
  EXPECT_EQ(ErrorOf("estimator:\n  p_fp: 0.1\n"),
            "config/x.yaml:2:3: key 'estimator.p_fn': missing required key");
}

TEST(Config, UnknownSection) {
  EXPECT_EQ(ErrorOf("estimator:\n  p_fn: 0.1\nplaner:\n  x: 1\n"),
            "config/x.yaml:3:1: key 'planer': unknown section (did you mean 'planner'?)");
}

TEST(Config, ChoiceAndInteger) {
  EXPECT_EQ(ErrorOf("estimator:\n  p_fn: 0.1\n  method: comodle\n"),
            "config/x.yaml:3:3: key 'estimator.method': expected one of baseline, comodel, got "
            "\"comodle\" (did you mean 'comodel'?)");
  EXPECT_EQ(ErrorOf("estimator:\n  p_fn: 0.1\n  particles: 2.5\n"),
            "config/x.yaml:3:3: key 'estimator.particles': expected an integer > 0, got 2.5");
}

TEST(Config, SixtyFourBitIntegersAreExact) {
  // 2^53 + 1 and a seed above 2^63 do not survive a trip through double.
  ConfigReader root = ConfigReader::FromString(
      "a: 9007199254740993\nb: 13993675533462999173\nc: -5\nd: 1e3\ne: 2.5\n"
      "f: 18446744073709551616\ng: 9223372036854775808\nh: 1e17\n",
      "s.yaml");
  int64_t a = 0, d = 0;
  uint64_t b = 0;
  root.Get("a", &a);
  EXPECT_EQ(a, 9007199254740993);
  root.Get("b", &b);
  EXPECT_EQ(b, 13993675533462999173ull);
  root.Get("d", &d);  // exponent form of a small integer still reads
  EXPECT_EQ(d, 1000);
  auto error = [&](auto fn) {
    try {
      fn();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  uint64_t u = 7;
  int64_t i = 7;
  EXPECT_EQ(error([&] { root.Get("c", &u); }),
            "s.yaml:3:1: key 'c': expected an integer >= 0 (decimal digits), got -5");
  EXPECT_EQ(error([&] { root.Get("f", &u); }),
            "s.yaml:6:1: key 'f': integer above 18446744073709551615, got 18446744073709551616");
  EXPECT_EQ(error([&] { root.Get("g", &i); }),
            "s.yaml:7:1: key 'g': integer out of the 64-bit range, got 9223372036854775808");
  EXPECT_EQ(error([&] { root.Get("e", &i); }), "s.yaml:5:1: key 'e': expected an integer, got 2.5");
  EXPECT_EQ(error([&] { root.Get("h", &i); }),
            "s.yaml:8:1: key 'h': write large integers without exponent or fraction, got 1e17");
  EXPECT_EQ(error([&] { root.Get("c", &i, Range::NonNegative()); }),
            "s.yaml:3:1: key 'c': expected an integer >= 0, got -5");
  EXPECT_EQ(u, 7u);
  EXPECT_EQ(i, 7);
}

TEST(Config, YamlSyntaxErrorNamesFile) {
  const std::string e = ErrorOf("estimator:\n  p_fn: [1, 2\n");
  EXPECT_EQ(e.rfind("config/x.yaml:", 0), 0u) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

TEST(Config, MissingFile) {
  EXPECT_THROW(ConfigReader::FromFile("/nonexistent/coco.yaml"), ConfigError);
}

TEST(Config, ListsAndVectors) {
  ConfigReader root = ConfigReader::FromString(
      "v: [1, 2, 3]\nnames: [a, b]\nitems:\n  - {k: 1}\n  - {k: 2}\n", "x.yaml");
  std::vector<double> v;
  std::vector<std::string> names;
  root.Get("v", &v, 3);
  root.Get("names", &names);
  int sum = 0;
  for (auto& item : root.List("items")) {
    int k = 0;
    item.Get("k", &k);
    item.Finish();
    sum += k;
  }
  root.Finish();
  EXPECT_EQ(v, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(names, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(sum, 3);
  std::vector<double> two;
  try {
    root.Get("v", &two, 2);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "x.yaml:1:1: key 'v': expected a list of 2 numbers, got 3 elements");
  }
}

TEST(Config, ShippedConfigLoads) {
  // config/coco.yaml has only known sections.
  ConfigReader root = ConfigReader::FromFile(std::string(COCO_SOURCE_DIR) + "/config/coco.yaml");
  EXPECT_NO_THROW(root.FinishSections(KnownConfigSections()));
}

}  // namespace
}  // namespace coco::core

namespace coco::core {
namespace {

// Stacked files (--config a.yaml --config b.yaml): docs/configuration.md.
const char* kBase =
    "seed: 3\n"
    "estimator:\n"
    "  p_fn: 0.05\n"
    "  p_fp: 0.02\n"
    "  method: comodel\n";

TEST(ConfigStack, LaterFilesOverrideKeyByKey) {
  auto root =
      ConfigReader::FromStrings({{"base.yaml", kBase}, {"lab.yaml", "estimator:\n  p_fp: 0.2\n"}});
  DemoEstimatorConfig cfg;
  ReadSection(root, "estimator", &cfg);
  EXPECT_DOUBLE_EQ(cfg.p_fn, 0.05);  // the base's: a mapping merges
  EXPECT_DOUBLE_EQ(cfg.p_fp, 0.2);   // the overlay's
  EXPECT_EQ(cfg.method, "comodel");
  EXPECT_EQ(root.Section("estimator").SourceOf("p_fp"), "lab.yaml");
  EXPECT_EQ(root.Section("estimator").SourceOf("p_fn"), "base.yaml");
}

// An overlay may set what the first file leaves out: a key of a section the first file has, and
// a whole section (config/standin.yaml first, then config/bench.yaml: bench.yaml's prior.world
// and estimator section were dropped, so stand-in runs silently used the deployment's world).
TEST(ConfigStack, AnOverlayAddsKeysAndSectionsTheFirstFileLacks) {
  auto root = ConfigReader::FromStrings(
      {{"standin.yaml", "seed: 3\nprior:\n  calibration: x\n"},
       {"bench.yaml",
        "prior:\n  world: benchmark\nestimator:\n  p_fn: 0.05\n  p_fp: 0.2\n  method: comodel\n"},
       {"shrink.yaml", "prior:\n  calibration: y\n"}});
  ConfigReader prior = root.Section("prior");
  std::string world = "housekeep", calibration;
  prior.Get("world", &world);
  prior.Get("calibration", &calibration);
  EXPECT_EQ(world, "benchmark");
  EXPECT_EQ(calibration, "y");
  EXPECT_EQ(prior.SourceOf("world"), "bench.yaml");
  DemoEstimatorConfig cfg;
  ReadSection(root, "estimator", &cfg);
  EXPECT_DOUBLE_EQ(cfg.p_fp, 0.2);
  EXPECT_EQ(root.Section("estimator").SourceOf("p_fp"), "bench.yaml");
}

TEST(ConfigStack, ABadValueInAnOverlayNamesTheOverlay) {
  auto root = ConfigReader::FromStrings(
      {{"config/coco.yaml", kBase}, {"homes/lab.yaml", "# our robot\nestimator:\n  p_fp: 2.5\n"}});
  DemoEstimatorConfig cfg;
  try {
    ReadSection(root, "estimator", &cfg);
    FAIL() << "p_fp 2.5 is out of [0,1]";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("homes/lab.yaml:3:", 0), 0u) << what;  // the overlay's line 3
    EXPECT_NE(what.find("'estimator.p_fp'"), std::string::npos) << what;
    EXPECT_NE(what.find("2.5"), std::string::npos) << what;
  }
}

TEST(ConfigStack, AnUnknownKeyInAnOverlayNamesTheOverlay) {
  auto root = ConfigReader::FromStrings(
      {{"config/coco.yaml", kBase}, {"lab.yaml", "estimator:\n  p_fx: 0.1\n"}});
  DemoEstimatorConfig cfg;
  try {
    ReadSection(root, "estimator", &cfg);
    FAIL() << "p_fx is no key";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("lab.yaml:2:", 0), 0u) << what;
    EXPECT_NE(what.find("did you mean"), std::string::npos) << what;
  }
}

TEST(ConfigStack, NoFileIsEveryDefault) {
  auto root = ConfigReader::FromFiles({});
  DemoEstimatorConfig cfg;
  cfg.p_fn = 0.3;
  root.OptionalSection("estimator");  // absent: nothing read, nothing required
  EXPECT_DOUBLE_EQ(cfg.p_fn, 0.3);
  EXPECT_NO_THROW(root.FinishSections(KnownConfigSections()));
}

TEST(ConfigRecord, ListsEachValueWithTheFileThatSetItOrDefault) {
  auto root =
      ConfigReader::FromStrings({{"base.yaml", kBase}, {"lab.yaml", "estimator:\n  p_fp: 0.25\n"}});
  auto record = std::make_shared<ConfigRecord>();
  root.Record(record);
  uint64_t seed = 0;
  root.Get("seed", &seed);
  DemoEstimatorConfig cfg;
  ReadSection(root, "estimator", &cfg);
  struct Other {
    int n = 7;
    void Read(ConfigReader& r) { r.Get("n", &n); }
  } other;
  ReadSection(root, "planner", &other);  // absent: recorded at its default
  EXPECT_EQ(record->Listing(),
            "seed: 3  # base.yaml:1:7\n"
            "estimator.p_fn: 0.05  # base.yaml:3:9\n"
            "estimator.p_fp: 0.25  # lab.yaml:2:9\n"
            "estimator.particles: 1000  # default\n"
            "estimator.method: comodel  # base.yaml:5:11\n"
            "planner.n: 7  # default\n");
}

}  // namespace
}  // namespace coco::core
