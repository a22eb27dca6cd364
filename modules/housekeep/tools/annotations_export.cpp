// coco_annotations: the Housekeep placement weights as JSON, the table the stand-in for a
// hosted model answers from (modules/llm/model_servers/standin_server.py, docs/llm.md).
//
//   coco_annotations --housekeep housekeep_rankings.csv [--normalisation positive] [--out F]
//
// Output (names as in the CSV, snake_case):
//   {"normalisation": "positive", "source": CSV,
//    "objects": {OBJ: {"rooms": {ROOM: mean weight of the room's kept receptacles},
//                      "receptacles": {ROOM: {RECEPTACLE: weight}}}}}
// "rooms" holds what PlacementModel::RoomTypeDistribution normalises (unnormalised; 0 for a
// room type with no kept receptacle for the object); "receptacles" holds Weight(room,
// receptacle, object) for every triple of the data (0 for dropped ones). Data go to stdout or
// --out, messages to stderr; errors exit 1 naming the file.
#include <CLI/CLI.hpp>

#include "coco/core/cli.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "coco/housekeep/placement_model.h"

namespace {

using coco::housekeep::PlacementModel;
using json = nlohmann::ordered_json;

json Export(const PlacementModel& m, const std::string& source) {
  json out;
  out["normalisation"] = coco::housekeep::ToString(m.normalisation());
  out["source"] = source;
  json objects = json::object();
  const std::vector<std::string> rooms = m.RoomTypes();
  for (const std::string& obj : m.Objects()) {
    json room_w = json::object(), recs = json::object();
    for (const std::string& room : rooms) {
      double sum = 0.0;
      int kept = 0;
      bool any = false;
      json in_room = json::object();
      for (const std::string& rec : m.ReceptaclesInFileOrder(room)) {
        const coco::housekeep::PlacementEntry* e = m.Find(room, rec, obj);
        if (e == nullptr) continue;
        any = true;
        in_room[rec] = m.Weight(room, rec, obj);
        if (e->dropped) continue;
        sum += e->weight;
        ++kept;
      }
      // As RoomTypeDistribution: the mean over kept receptacles, 0 if none is kept.
      room_w[room] = kept > 0 ? sum / kept : 0.0;
      if (any) recs[room] = std::move(in_room);
    }
    objects[obj] = {{"rooms", std::move(room_w)}, {"receptacles", std::move(recs)}};
  }
  out["objects"] = std::move(objects);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Write the Housekeep placement weights as JSON (the stand-in model's table)"};
  std::string csv, norm = "positive", out_path;
  app.add_option("--housekeep", csv, "housekeep_rankings.csv")->required();
  app.add_option("--normalisation", norm, "positive | absolute | room_minmax | share");
  app.add_option("--out", out_path, "output file (default: stdout)");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    const PlacementModel m = PlacementModel::Load(csv, coco::housekeep::ParseNormalisation(norm));
    const std::string text = Export(m, csv).dump(1) + "\n";
    if (out_path.empty()) {
      std::cout << text;
      std::cout.flush();
      if (!std::cout) throw std::runtime_error("stdout: write failed");
    } else {
      const std::string tmp = out_path + ".tmp";
      {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        if (!f) throw std::runtime_error(out_path + ": cannot open for writing");
        f << text;
        f.close();
        if (!f) throw std::runtime_error(out_path + ": write failed");
      }
      if (std::rename(tmp.c_str(), out_path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw std::runtime_error(out_path + ": cannot move " + tmp + " into place");
      }
      std::cerr << "coco_annotations: " << m.Objects().size() << " objects, "
                << m.RoomTypes().size() << " room types (" << norm << ") from " << csv << " -> "
                << out_path << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "coco_annotations: " << e.what() << "\n";
    return coco::core::ExitCodeFor(e);
  }
}
