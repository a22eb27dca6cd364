// The derived prior data (llm.prior_data_file, coco_prior_data; docs/llm.md "The derived prior
// data (deployments)"): a file written by PriorData::Save and read by LoadDerived gives
// bit-identical base rates and few-shot examples to the annotations it was derived from, and a
// missing, corrupt or mismatched file is refused naming the file and the field.
#include "coco/llm/prior_data.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <utility>

#include "coco/core/util.h"
#include "coco/llm/gateway.h"
#include "coco/llm/prompts.h"

namespace coco::llm {
namespace {

// Five objects, three room types (a garage that nobody likes), two annotators; ties (b's
// counter and sink), an object with no preferred place anywhere (e), and a dropped receptacle.
std::string DerivedTestCsv() {
  return "object,room,receptacle,a0,a1\n"
         "a,kitchen,counter,1,1\na,kitchen,sink,2,3\na,kitchen,fridge,-1,-1\n"
         "a,bathroom,sink,1,1\na,bathroom,bathtub,-1,0\n"
         "a,garage,shelf,-1,-1\na,garage,workbench,-2,-1\n"
         "b,kitchen,counter,1,2\nb,kitchen,sink,2,1\nb,kitchen,fridge,-1,-1\n"
         "b,bathroom,sink,-1,-1\nb,bathroom,bathtub,1,1\n"
         "b,garage,shelf,0,0\nb,garage,workbench,1,1\n"
         "c,kitchen,counter,-1,-1\nc,kitchen,sink,1,1\nc,kitchen,fridge,2,2\n"
         "c,bathroom,sink,1,2\nc,bathroom,bathtub,2,1\n"
         "c,garage,shelf,1,1\nc,garage,workbench,-1,-1\n"
         "d,kitchen,counter,1,1\nd,kitchen,sink,-1,-1\nd,kitchen,fridge,-2,-1\n"
         "d,bathroom,sink,-1,-1\nd,bathroom,bathtub,1,1\n"
         "d,garage,shelf,-1,-2\nd,garage,workbench,1,1\n"
         "e,kitchen,counter,-1,-1\ne,kitchen,sink,-2,-2\ne,kitchen,fridge,-3,-3\n"
         "e,bathroom,sink,-1,-1\ne,bathroom,bathtub,-2,-2\n"
         "e,garage,shelf,-1,-1\ne,garage,workbench,-2,-2\n";
}

std::string DerivedPath(const std::string& name) {
  return ::testing::TempDir() + "/coco_prior_data_" + std::to_string(::getpid()) + "_" + name;
}

std::vector<std::pair<std::string, std::string>> Pairs(const std::vector<PriorData::Example>& ex) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& e : ex) out.emplace_back(e.object, e.answer);
  return out;
}

// Every base rate and example the two give for these rooms (Humanised, "" = the room prior)
// and options, compared with == (bit for bit).
void ExpectIdentical(const PriorData& a, const PriorData& b, const std::vector<std::string>& rooms,
                     const std::vector<std::vector<std::string>>& surface_options,
                     const std::vector<std::string>& excludes, int seeds) {
  EXPECT_EQ(a.objects(), b.objects());
  EXPECT_EQ(a.RoomBaseRate(rooms), b.RoomBaseRate(rooms));
  for (const auto& opts : surface_options)
    EXPECT_EQ(a.SurfaceBaseRate(opts), b.SurfaceBaseRate(opts));
  std::vector<std::string> asked = rooms;
  asked.push_back("");
  int nonempty = 0;
  for (const std::string& room : asked)
    for (uint64_t seed = 0; seed < static_cast<uint64_t>(seeds); ++seed)
      for (const std::string& ex : excludes)
        for (int k : {1, 3, 8}) {
          const auto pa = Pairs(a.Examples(room, k, seed, ex));
          EXPECT_EQ(pa, Pairs(b.Examples(room, k, seed, ex)))
              << "room '" << room << "' seed " << seed << " exclude " << ex << " k " << k;
          nonempty += pa.empty() ? 0 : 1;
        }
  EXPECT_GT(nonempty, 0) << "the examples compared were all empty";
}

// Examples() as it was when it asked the model itself (before the answers were precomputed):
// the reference the precomputed (and saved) answers must reproduce.
std::vector<std::pair<std::string, std::string>> ModelExamples(
    const housekeep::PlacementModel& m, const std::vector<std::string>& objects,
    const std::string& room, int k, uint64_t seed, const std::string& exclude) {
  std::vector<std::pair<std::string, std::string>> out;
  std::vector<std::string> order = objects;
  core::Rng rng(core::DeriveSeed(seed, "prior-examples/" + room));
  std::shuffle(order.begin(), order.end(), rng);
  const std::string room_type = DataName(room);
  const std::vector<std::string> room_types = m.RoomTypes();
  for (const std::string& o : order) {
    if (static_cast<int>(out.size()) >= k) break;
    if (o == exclude || o == DataName(exclude)) continue;
    std::string best;
    double best_w = 0.0;
    if (room.empty()) {
      const std::vector<double> p = m.RoomTypeDistribution(o, room_types);
      for (size_t i = 0; i < p.size(); ++i)
        if (p[i] > best_w) best_w = p[i], best = room_types[i];
    } else {
      for (const std::string& rec : m.ReceptaclesInFileOrder(room_type)) {
        const auto* e = m.Find(room_type, rec, o);
        if (e && e->weight > best_w) best_w = e->weight, best = rec;
      }
    }
    if (!best.empty()) out.emplace_back(o, Humanize(best));
  }
  return out;
}

void ExpectModelsExamples(const housekeep::PlacementModel& m, const PriorData& d,
                          const std::vector<std::string>& rooms,
                          const std::vector<std::string>& excludes, int seeds) {
  std::vector<std::string> asked = rooms;
  asked.push_back("");
  for (const std::string& room : asked)
    for (uint64_t seed = 0; seed < static_cast<uint64_t>(seeds); ++seed)
      for (const std::string& ex : excludes)
        EXPECT_EQ(Pairs(d.Examples(room, 4, seed, ex)),
                  ModelExamples(m, d.objects(), room, 4, seed, ex))
            << "room '" << room << "' seed " << seed << " exclude " << ex;
}

const std::vector<std::string> kRooms = {"kitchen", "bathroom", "garage", "attic"};
const std::vector<std::vector<std::string>> kSurfaces = {
    {"counter in kitchen", "sink in kitchen", "fridge in kitchen"},
    {"sink in bathroom", "bathtub in bathroom", "sink in kitchen"},
    {"shelf in garage", "workbench in garage", "trampoline in garage", "not an option"}};

TEST(PriorDataFile, SavedAndLoadedGivesBitIdenticalRatesAndExamples) {
  for (const auto norm : {housekeep::Normalisation::kPositive, housekeep::Normalisation::kAbsolute,
                          housekeep::Normalisation::kRoomMinMax}) {
    const auto m = housekeep::PlacementModel::Parse(DerivedTestCsv(), "t.csv", norm);
    const PriorData d(m, {"a", "b", "c", "d", "e", "unknown"});
    const std::string path = DerivedPath("roundtrip.yaml");
    const PriorDataProvenance prov{"t.csv", "splits.yaml", "train", "", "test --out x"};
    d.Save(path, prov);
    const auto l = PriorData::LoadDerived(path, "train", housekeep::ToString(norm));
    ExpectIdentical(d, *l, kRooms, kSurfaces, {"", "a", "b", "c", "d", "e", "x"}, 12);
    ExpectModelsExamples(m, *l, kRooms, {"", "a", "e"}, 12);
    EXPECT_EQ(l->provenance().csv, "t.csv");
    EXPECT_EQ(l->provenance().command, "test --out x");
    EXPECT_EQ(l->provenance().normalisation, housekeep::ToString(norm));
    // The loaded data write the same file again (nothing lost, nothing rounded).
    std::string text;
    ASSERT_TRUE(core::ReadFile(path, &text));
    EXPECT_EQ(l->ToYaml(l->provenance()), text);
    std::remove(path.c_str());
  }
}

TEST(PriorDataFile, AMissingOrCorruptFileNamesTheFileAndTheField) {
  const auto m = housekeep::PlacementModel::Parse(DerivedTestCsv(), "t.csv",
                                                  housekeep::Normalisation::kPositive);
  const std::string text =
      PriorData(m, {"a", "b", "c"}).ToYaml({"t.csv", "s.yaml", "train", "", "t"});
  auto expect_refused = [](const std::string& yaml, const std::vector<std::string>& words) {
    try {
      PriorData::ParseDerived(yaml, "derived.yaml");
      ADD_FAILURE() << "accepted:\n" << yaml;
    } catch (const std::exception& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("derived.yaml"), std::string::npos) << what;
      for (const auto& w : words) EXPECT_NE(what.find(w), std::string::npos) << w << ": " << what;
    }
  };
  auto without = [&](const std::string& line) {
    const size_t at = text.find(line);
    if (at == std::string::npos) ADD_FAILURE() << "not in the file: " << line;
    if (at == std::string::npos) return text;
    return text.substr(0, at) + text.substr(at + line.size());
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    if (at == std::string::npos) ADD_FAILURE() << "not in the file: " << from;
    if (at == std::string::npos) return text;
    return text.substr(0, at) + to + text.substr(at + from.size());
  };
  expect_refused(without("  split: train\n"), {"provenance.split", "missing"});
  expect_refused(without("format_version: 1\n"), {"format_version", "missing"});
  expect_refused(replaced("format_version: 1", "format_version: 2"),
                 {"format_version", "version 2"});
  expect_refused(replaced("  kitchen: 0.", "  kitchen: lots #"), {"room_rates.kitchen"});
  expect_refused(replaced("  kitchen: 0.", "  kitchen: 7 #"), {"room_rates.kitchen"});
  expect_refused(replaced("  a:\n    room: ", "  a:\n    room: cellar #"), {"examples.a.room"});
  {  // object a's whole entry of examples
    const size_t a = text.find("  a:\n    room:"), b = text.find("  b:\n    room:");
    ASSERT_TRUE(a != std::string::npos && b != std::string::npos && a < b);
    expect_refused(text.substr(0, a) + text.substr(b), {"examples.a", "missing"});
  }
  expect_refused(replaced("objects:\n", "object:\n"), {"objects"});
  expect_refused(text.substr(0, text.size() / 2), {"derived.yaml"});  // cut short
  // A file that is not there names the file.
  try {
    PriorData::LoadDerived(DerivedPath("absent.yaml"));
    ADD_FAILURE() << "an absent file was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(DerivedPath("absent.yaml")), std::string::npos)
        << e.what();
  }
}

TEST(PriorDataFile, TheConfigsFileIsReadInsteadOfTheAnnotationsAndMustMatchItsSplit) {
  const auto m = housekeep::PlacementModel::Parse(DerivedTestCsv(), "t.csv",
                                                  housekeep::Normalisation::kPositive);
  const PriorData d(m, {"a", "b", "c", "d"});
  const std::string path = DerivedPath("config.yaml");
  d.Save(path, {"t.csv", "s.yaml", "train", "positive", "t"});
  LlmConfig c;
  c.prior_data_csv = "/nonexistent/housekeep_rankings.csv";  // never opened
  c.prior_data_splits = "/nonexistent/splits.yaml";
  c.prior_data_file = path;
  ExpectIdentical(d, *LoadPriorData(c), kRooms, kSurfaces, {"", "a", "c"}, 4);
  // The gateway's base-rate prior from the file alone.
  c.prior.source = "base_rate";
  c.cache_path = "";
  c.completions_base_url = "http://127.0.0.1:9/v1";  // nothing listens: never asked
  Gateway gw(c);
  const Reply r = gw.Prior(PriorKind::kSurface, "apple", kSurfaces[0]);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.distribution, d.SurfaceBaseRate(kSurfaces[0]));
  auto expect_refused = [&](const LlmConfig& cfg, const std::vector<std::string>& words) {
    try {
      LoadPriorData(cfg);
      ADD_FAILURE() << "accepted " << cfg.prior_data_file;
    } catch (const std::exception& e) {
      for (const auto& w : words)
        EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
    }
  };
  LlmConfig val = c;
  val.prior_data_split = "val";
  expect_refused(val, {path, "provenance.split", "llm.prior_data_split", "'val'", "'train'"});
  EXPECT_THROW(Gateway{val}, std::exception);
  LlmConfig share = c;
  share.prior_data_normalisation = "share";
  expect_refused(share, {path, "provenance.normalisation", "llm.prior_data_normalisation"});
  LlmConfig absent = c;
  absent.prior_data_file = DerivedPath("absent.yaml");
  expect_refused(absent, {"llm.prior_data_file: cannot read '" + absent.prior_data_file + "'"});
  std::remove(path.c_str());
}

// The repository's own data: the derived file of the train split gives what the annotations
// give, for every room type's options, over the receptacles of every room.
TEST(PriorDataFile, TheRealTrainSplitsDerivedFileGivesWhatTheAnnotationsGive) {
  const LlmConfig c;  // ../shared/housekeep, as TheGatewaysBaseRatePriorNeedsNoServer reads it
  const std::string root = std::string(COCO_SOURCE_DIR) + "/";
  const std::string csv = root + c.prior_data_csv, splits = root + c.prior_data_splits;
  std::string probe;
  if (!core::ReadFile(csv, &probe)) GTEST_SKIP() << "no Housekeep annotations at " << csv;
  const auto from_csv =
      PriorData::Load(csv, splits, c.prior_data_split, c.prior_data_normalisation);
  const std::string path = DerivedPath("train.yaml");
  from_csv->Save(path, {csv, splits, c.prior_data_split, c.prior_data_normalisation, "test"});
  const auto derived = PriorData::LoadDerived(path, c.prior_data_split, c.prior_data_normalisation);
  const auto model = housekeep::PlacementModel::Load(
      csv, housekeep::ParseNormalisation(c.prior_data_normalisation));
  std::vector<std::string> rooms;
  std::vector<std::vector<std::string>> surfaces;
  for (const std::string& room : model.RoomTypes()) {
    rooms.push_back(Humanize(room));
    std::vector<std::string> opts;
    for (const std::string& rec : model.ReceptaclesInFileOrder(room))
      opts.push_back(Humanize(rec) + " in " + Humanize(room));
    surfaces.push_back(opts);
  }
  ASSERT_GT(rooms.size(), 10u);
  ASSERT_GT(from_csv->objects().size(), 50u);
  const std::vector<std::string> excludes = {"", from_csv->objects()[0], from_csv->objects()[7],
                                             model.Objects().back()};
  ExpectIdentical(*from_csv, *derived, rooms, surfaces, excludes, 3);
  ExpectModelsExamples(model, *derived, rooms, excludes, 3);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace coco::llm
