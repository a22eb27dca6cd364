// Posteriors worked out by hand from the paper's equations for the house of Sec. IV-B:
// living_room {coffee_table, bench}, kitchen {table}; uniform prior
//   bel(x_r) = (0.5, 0.5), bel(x_s | x_r) = (0.5, 0.5 | 1).
// p_fn = p_fp = 0.01. FractionVisibility fixes v_s exactly.
#include <gtest/gtest.h>

#include "coco/estimator/estimator.h"
#include "test_support.h"

namespace coco::estimator {
namespace {

using test::kBench;
using test::kCoffee;
using test::kKitchen;
using test::kLiving;
using test::kTable;
constexpr double kTol = 1e-9;

struct Fixture {
  explicit Fixture(const std::string& method, const std::string& transform = "identity")
      : house(test::TwoRoomHouse()), vis(house) {
    cfg.method = method;
    cfg.similarity_transform = transform;
    cfg.num_particles = 1000;
    cam.max_range_m = 20.0;  // every surface in range: FractionVisibility decides
    est = std::make_unique<Estimator>(house, cfg, cam, &vis, 7);
  }
  void Init(SemanticInputs in = {}) { est->Initialize({"apple"}, in); }
  core::Observation Look(const std::string& surface, int64_t id) {
    core::Observation o;
    o.command_id = id;
    o.camera.position = {5.0, 2.5, 1.1};
    o.looked_at_surface = surface;
    return o;
  }
  static core::Detection Det(const std::string& cls, const std::string& surface,
                             const Eigen::Vector3d& p) {
    core::Detection d;
    d.object_class = cls;
    d.object_id = cls;
    d.surface = surface;
    d.position = p;
    return d;
  }
  const core::ObjectBelief& Apple() {
    belief = est->Export();
    return belief.objects.at(0);
  }
  core::Household house;
  test::FractionVisibility vis;
  EstimatorConfig cfg;
  core::CameraConfig cam;
  std::unique_ptr<Estimator> est;
  core::BeliefState belief;
};

TEST(HandWorked, UniformPrior) {
  Fixture f("baseline");
  f.Init();
  const auto& a = f.Apple();
  EXPECT_NEAR(a.room_prob[kLiving], 0.5, kTol);
  EXPECT_NEAR(a.surface_given_room[kCoffee], 0.5, kTol);
  EXPECT_NEAR(a.surface_given_room[kTable], 1.0, kTol);
}

TEST(HandWorked, DetectionOnCoffeeTable) {
  // v_coffee = 1, others 0. Surface level (Case 1/2, Det.):
  //   coffee: (1-p_fn) v = 0.99; bench: p_fp v = 0.01; table: 0.01
  //   living: 0.5*0.99 / (0.5*0.99 + 0.5*0.01) = 0.99, bench 0.01; kitchen: table 1.
  // Room level, eq. 3: v_living = (1000 + 0) / (1000 + 1000) = 0.5:
  //   living: 0.99*0.5 = 0.495, kitchen: 0.01*0.5 = 0.005 -> 0.99 / 0.01.
  Fixture f("baseline");
  f.Init();
  f.vis.Set("coffee_table", 1.0);
  auto obs = f.Look("coffee_table", 1);
  obs.detections.push_back(Fixture::Det("apple", "coffee_table", {2.0, 2.0, 0.74}));
  const auto rep = f.est->Update(obs);
  ASSERT_EQ(rep.detected_task_objects.size(), 1u);
  const auto& a = f.Apple();
  EXPECT_NEAR(a.surface_given_room[kCoffee], 0.99, kTol);
  EXPECT_NEAR(a.surface_given_room[kBench], 0.01, kTol);
  EXPECT_NEAR(a.surface_given_room[kTable], 1.0, kTol);
  EXPECT_NEAR(a.room_prob[kLiving], 0.99, kTol);
  EXPECT_NEAR(a.room_prob[kKitchen], 0.01, kTol);
  EXPECT_NEAR(a.SurfaceJoint(f.house, kCoffee), 0.9801, kTol);
  EXPECT_TRUE(a.found);
  EXPECT_EQ(a.found_surface, kCoffee);
  EXPECT_NEAR(a.surface_visibility[kCoffee], 1.0, kTol);
}

TEST(HandWorked, MissAtFullVisibility) {
  // v_coffee = 1, no detection.
  //   coffee: Case 1 (1-v) + v p_fn = 0.01; bench: Case 2 1 - v p_fp = 0.99
  //   -> coffee 0.01 / (0.01+0.99) = 0.01, bench 0.99.
  // Rooms: v_living = 0.5: living (1-0.5) + 0.5*0.01 = 0.505, kitchen 1 - 0.5*0.01 = 0.995
  //   -> living 0.505 / 1.5 = 0.336666..., kitchen 0.995 / 1.5 = 0.663333...
  Fixture f("baseline");
  f.Init();
  f.vis.Set("coffee_table", 1.0);
  f.est->Update(f.Look("coffee_table", 1));
  const auto& a = f.Apple();
  EXPECT_NEAR(a.surface_given_room[kCoffee], 0.01, kTol);
  EXPECT_NEAR(a.surface_given_room[kBench], 0.99, kTol);
  EXPECT_NEAR(a.room_prob[kLiving], 0.505 / 1.5, kTol);
  EXPECT_NEAR(a.room_prob[kKitchen], 0.995 / 1.5, kTol);
  EXPECT_FALSE(a.found);
}

TEST(HandWorked, MissAtPartialVisibility) {
  // v_coffee = 0.3 (300 of 1000 particles seen).
  //   coffee: 0.7 + 0.3*0.01 = 0.703; bench: 1 - 0.3*0.01 = 0.997
  //   -> coffee 0.703 / 1.7 = 0.413529..., bench 0.997 / 1.7 = 0.586470...
  // Rooms: v_living = (300 + 0) / 2000 = 0.15: living 0.85 + 0.0015 = 0.8515,
  //   kitchen 1 - 0.0015 = 0.9985 -> living 0.8515 / 1.85 = 0.460270..., kitchen 0.539729...
  Fixture f("baseline");
  f.Init();
  f.vis.Set("coffee_table", 0.3);
  f.est->Update(f.Look("coffee_table", 1));
  const auto& a = f.Apple();
  EXPECT_NEAR(a.surface_visibility[kCoffee], 0.3, kTol);
  EXPECT_NEAR(a.surface_given_room[kCoffee], 0.703 / 1.7, kTol);
  EXPECT_NEAR(a.surface_given_room[kBench], 0.997 / 1.7, kTol);
  EXPECT_NEAR(a.room_prob[kLiving], 0.8515 / 1.85, kTol);
  EXPECT_NEAR(a.room_prob[kKitchen], 0.9985 / 1.85, kTol);
}

TEST(HandWorked, MissOnTheRoomsLikelySurfaceLowersTheRoom) {
  // A peaked prior: room answer (0.5, 0.5), surface answer (0.45, 0.05, 0.5) -> living room
  // (coffee 0.9, bench 0.1), kitchen (table 1). Miss on the coffee table at v = 1.
  //   Surface level as above: coffee 0.9*0.01 / (0.009 + 0.1*0.99) = 0.009 / 0.108.
  //   room_visibility belief_weighted: v_living = 0.9*1 + 0.1*0 = 0.9: living (1 - 0.9) +
  //   0.9*0.01 = 0.109, kitchen 1 - 0.9*0.01 = 0.991 -> living 0.109 / 1.1 = 0.0990909...
  //   room_visibility mean (eq. 3 with n_{s,0} = N): v_living = 0.5 -> living 0.505 / 1.5 =
  //   0.3366..., as with a uniform prior.
  //   Exact Bayes over the three surfaces: (0.45*0.01 + 0.05*0.99) / (0.0045 + 0.0495 +
  //   0.5*0.99) = 0.054 / 0.549 = 0.0984: the weighted v_r is the hierarchy's exact marginal.
  for (const std::string mode : {"belief_weighted", "mean"}) {
    Fixture f("mcqa");
    f.cfg.room_visibility = mode;
    f.est = std::make_unique<Estimator>(f.house, f.cfg, f.cam, &f.vis, 7);
    SemanticInputs in;
    in.room_prior["apple"] = {0.5, 0.5};
    in.surface_prior["apple"] = {0.45, 0.05, 0.5};
    f.Init(in);
    ASSERT_NEAR(f.Apple().surface_given_room[kCoffee], 0.9, kTol);
    f.vis.Set("coffee_table", 1.0);
    f.est->Update(f.Look("coffee_table", 1));
    const auto& a = f.Apple();
    EXPECT_NEAR(a.surface_given_room[kCoffee], 0.009 / 0.108, kTol) << mode;
    if (mode == "mean") {
      EXPECT_NEAR(a.room_prob[kLiving], 0.505 / 1.5, kTol);
    } else {
      EXPECT_NEAR(a.room_prob[kLiving], 0.109 / 1.1, kTol);
      EXPECT_NEAR(a.room_prob[kLiving], 0.054 / 0.549, 1e-3);
    }
  }
}

SemanticInputs Sim(double s) {
  SemanticInputs in;
  in.similarity[{"apple", "banana"}] = s;
  return in;
}

TEST(HandWorked, CoLocatedDetectionSimilar) {
  // comodel, identity transform, sim(apple, banana) = 0.8; the apple is not in view (v = 0
  // everywhere, so the Case 1/2 factors are all 1); a banana is detected on the table.
  // Rooms (R = 2), eq. 9: C(kitchen | kitchen) = 0.8 + 0.2/2 = 0.9, C(kitchen | living) = 0.1.
  // Eq. 7 with Case 1/2 for the banana: P(z^j | x^k) = v_j [0.98 C + 0.01]:
  //   kitchen 0.98*0.9 + 0.01 = 0.892, living 0.98*0.1 + 0.01 = 0.108; sum 1.0
  //   -> kitchen 0.892, living 0.108.
  // Surfaces (S = 3): C(table | coffee) = C(table | bench) = 0.2/3 -> living unchanged 0.5/0.5.
  Fixture f("comodel");
  f.Init(Sim(0.8));
  auto obs = f.Look("table", 1);
  obs.detections.push_back(Fixture::Det("banana", "table", {7.5, 2.5, 0.74}));
  f.est->Update(obs);
  const auto& a = f.Apple();
  EXPECT_NEAR(a.room_prob[kKitchen], 0.892, kTol);
  EXPECT_NEAR(a.room_prob[kLiving], 0.108, kTol);
  EXPECT_NEAR(a.surface_given_room[kCoffee], 0.5, kTol);
  EXPECT_NEAR(a.surface_given_room[kBench], 0.5, kTol);
}

TEST(HandWorked, CoLocatedDetectionSimilarSameRoom) {
  // Banana on the coffee table, sim 0.8. Surfaces: C(coffee | coffee) = 0.8 + 0.2/3 =
  // 0.866667 -> 0.98*0.866667 + 0.01 = 0.859333; C(coffee | bench) = 0.066667 -> 0.075333;
  // living: coffee 0.859333 / 0.934667 = 0.919401, bench 0.080599.
  // Rooms as above with living and kitchen swapped: living 0.892.
  Fixture f("comodel");
  f.Init(Sim(0.8));
  auto obs = f.Look("coffee_table", 1);
  obs.detections.push_back(Fixture::Det("banana", "coffee_table", {2.0, 2.0, 0.74}));
  f.est->Update(obs);
  const auto& a = f.Apple();
  const double lc = 0.98 * (0.8 + 0.2 / 3) + 0.01, lb = 0.98 * (0.2 / 3) + 0.01;
  EXPECT_NEAR(lc, 0.859333333, 1e-8);
  EXPECT_NEAR(a.surface_given_room[kCoffee], lc / (lc + lb), kTol);
  EXPECT_NEAR(a.surface_given_room[kCoffee], 0.919401, 1e-6);
  EXPECT_NEAR(a.room_prob[kLiving], 0.892, kTol);
}

TEST(HandWorked, CoLocatedDetectionDissimilar) {
  // sim = -0.5, banana on the table. Rooms, eq. 9 (sim <= 0):
  //   C(kitchen | kitchen) = 0.5*0 + 0.5*0.5 = 0.25 -> 0.98*0.25 + 0.01 = 0.255
  //   C(kitchen | living) = 0.5*1/(2-1) + 0.25 = 0.75 -> 0.98*0.75 + 0.01 = 0.745
  //   -> living 0.745, kitchen 0.255.
  Fixture f("comodel");
  f.Init(Sim(-0.5));
  auto obs = f.Look("table", 1);
  obs.detections.push_back(Fixture::Det("banana", "table", {7.5, 2.5, 0.74}));
  f.est->Update(obs);
  const auto& a = f.Apple();
  EXPECT_NEAR(a.room_prob[kLiving], 0.745, kTol);
  EXPECT_NEAR(a.room_prob[kKitchen], 0.255, kTol);
  // Surfaces: C(table | coffee) = C(table | bench) -> living unchanged.
  EXPECT_NEAR(a.surface_given_room[kCoffee], 0.5, kTol);
}

TEST(HandWorked, CoLocatedDetectionDissimilarSameRoom) {
  // sim = -0.5, banana on the coffee table. Surfaces (S = 3):
  //   C(coffee | coffee) = 0 + 0.5/3 = 0.166667 -> 0.98*0.166667 + 0.01 = 0.173333
  //   C(coffee | bench) = 0.5*1/2 + 0.5/3 = 0.416667 -> 0.418333
  //   -> coffee 0.173333 / 0.591667 = 0.292958, bench 0.707042.
  Fixture f("comodel");
  f.Init(Sim(-0.5));
  auto obs = f.Look("coffee_table", 1);
  obs.detections.push_back(Fixture::Det("banana", "coffee_table", {2.0, 2.0, 0.74}));
  f.est->Update(obs);
  const auto& a = f.Apple();
  EXPECT_NEAR(a.surface_given_room[kCoffee], 0.292958, 1e-6);
  EXPECT_NEAR(a.surface_given_room[kBench], 0.707042, 1e-6);
  EXPECT_NEAR(a.room_prob[kLiving], 0.255, kTol);
}

TEST(HandWorked, CoLocatedMissAndDetectionTogether) {
  // Sec. IV-B: the apple is hidden on the table (v_table = 0.3, missed), a banana (sim 0.8)
  // is detected on the table. Rooms: v_kitchen = 0.3 (one surface).
  //   kitchen: Case 1 miss 0.7 + 0.003 = 0.703, times 0.892 = 0.627076
  //   living:  Case 2 miss 1 - 0.003 = 0.997, times 0.108 = 0.107676
  //   -> kitchen 0.627076 / 0.734752 = 0.853452...
  Fixture f("comodel");
  f.Init(Sim(0.8));
  f.vis.Set("table", 0.3);
  auto obs = f.Look("table", 1);
  obs.detections.push_back(Fixture::Det("banana", "table", {7.5, 2.5, 0.74}));
  f.est->Update(obs);
  const auto& a = f.Apple();
  EXPECT_NEAR(a.room_prob[kKitchen], 0.627076 / 0.734752, kTol);
}

TEST(HandWorked, BaselineIgnoresCoDetections) {
  Fixture f("baseline");
  f.Init(Sim(0.8));
  auto obs = f.Look("table", 1);
  obs.detections.push_back(Fixture::Det("banana", "table", {7.5, 2.5, 0.74}));
  f.est->Update(obs);
  EXPECT_NEAR(f.Apple().room_prob[kKitchen], 0.5, kTol);
}

TEST(HandWorked, TogglerSwitchesCoLocationOff) {
  Fixture f("comodel");
  auto in = Sim(0.8);
  in.toggle["banana"] = 0.9;  // "spread through the house"
  f.Init(in);
  auto obs = f.Look("table", 1);
  obs.detections.push_back(Fixture::Det("banana", "table", {7.5, 2.5, 0.74}));
  f.est->Update(obs);
  EXPECT_NEAR(f.Apple().room_prob[kKitchen], 0.5, kTol);
}

TEST(HandWorked, AffineClampTransform) {
  // Reference parameters a = 2, b = 0.57, c = 0.9:
  // raw 0.8 -> clamp(2 (0.8 - 0.57), -0.9, 0.9) = 0.46; rooms: C(k|k) = 0.46 + 0.54/2 = 0.73
  //   -> 0.98*0.73 + 0.01 = 0.7254; C(k|l) = 0.27 -> 0.2746; sum 1 -> kitchen 0.7254.
  Fixture f("comodel", "affine_clamp");
  f.cfg.sim_offset = 0.57;
  f.est = std::make_unique<Estimator>(f.house, f.cfg, f.cam, &f.vis, 7);
  f.Init(Sim(0.8));
  auto obs = f.Look("table", 1);
  obs.detections.push_back(Fixture::Det("banana", "table", {7.5, 2.5, 0.74}));
  f.est->Update(obs);
  EXPECT_NEAR(f.Apple().room_prob[kKitchen], 0.7254, kTol);
}

TEST(HandWorked, McqaPriorFlooredAndConditioned) {
  // Room answer (0.9, 0.1); surface answer over all surfaces (0.6, 0.0, 0.4): conditioned
  // per room -> living room (1.0, 0.0), kitchen (1.0); floored at 0.01 within the room and
  // renormalised: coffee 1/1.01, bench 0.01/1.01, table 1 (as an LGBU answer is, below).
  Fixture f("mcqa");
  SemanticInputs in;
  in.room_prior["apple"] = {0.9, 0.1};
  in.surface_prior["apple"] = {0.6, 0.0, 0.4};
  f.Init(in);
  const auto& a = f.Apple();
  EXPECT_NEAR(a.room_prob[kLiving], 0.9, kTol);
  EXPECT_NEAR(a.surface_given_room[kCoffee], 1.0 / 1.01, kTol);
  EXPECT_NEAR(a.surface_given_room[kBench], 0.01 / 1.01, kTol);
  EXPECT_NEAR(a.surface_given_room[kTable], 1.0, kTol);
}

TEST(HandWorked, RoomPriorFromTheSurfaceAnswer) {
  // prior_room_from_surfaces: room answer (0.5, 0.5) times the surface answer's room masses
  // (coffee 0.6 + bench 0.0 = 0.6 living room, table 0.4 kitchen) -> (0.3, 0.2) / 0.5 =
  // (0.6, 0.4); the surface conditionals are as without it.
  Fixture plain("mcqa");
  Fixture f("mcqa");
  f.cfg.prior.room_from_surfaces = true;
  f.est = std::make_unique<Estimator>(f.house, f.cfg, f.cam, &f.vis, 7);
  SemanticInputs in;
  in.room_prior["apple"] = {0.5, 0.5};
  in.surface_prior["apple"] = {0.6, 0.0, 0.4};
  f.Init(in);
  plain.Init(in);
  EXPECT_NEAR(f.Apple().room_prob[kLiving], 0.6, kTol);
  EXPECT_NEAR(f.Apple().room_prob[kKitchen], 0.4, kTol);
  EXPECT_NEAR(plain.Apple().room_prob[kLiving], 0.5, kTol);
  EXPECT_NEAR(f.Apple().surface_given_room[kCoffee], 1.0 / 1.01, kTol);
  // A room answer of 0 and no surface mass elsewhere: the floor keeps it possible.
  in.room_prior["apple"] = {1.0, 0.0};
  in.surface_prior["apple"] = {0.0, 0.0, 1.0};
  f.Init(in);
  EXPECT_NEAR(f.Apple().room_prob[kKitchen], 0.01 / 1.01, kTol);
}

TEST(HandWorked, LgbuReplacesTheBelief) {
  // LGBU: the Bayes update is skipped, the LLM's answer (floored at 0.01, normalised) replaces
  // the belief: rooms (1.0, 0.0) -> (1.0, 0.01)/1.01.
  Fixture f("lgbu");
  f.Init();
  f.vis.Set("coffee_table", 1.0);
  auto obs = f.Look("coffee_table", 1);
  obs.detections.push_back(Fixture::Det("banana", "coffee_table", {2.0, 2.0, 0.74}));
  const auto rep = f.est->Update(obs);
  EXPECT_NEAR(f.Apple().room_prob[kLiving], 0.5, kTol);  // Bayes-free
  ASSERT_EQ(rep.lgbu_queries.size(), 2u);
  const auto rebuilt = f.est->BuildLgbuQueries(obs);
  ASSERT_EQ(rebuilt.size(), 2u);
  EXPECT_EQ(rebuilt[0].context, rep.lgbu_queries[0].context);
  const auto& qr = rep.lgbu_queries[0];
  EXPECT_EQ(qr.kind, QueryKind::kLgbu);
  EXPECT_EQ(qr.options, (std::vector<std::string>{"living room", "kitchen"}));
  EXPECT_NE(qr.context.find("\"observation_location\":\"living room\""), std::string::npos)
      << qr.context;
  EXPECT_NE(qr.context.find("\"result\":\"not found\""), std::string::npos);
  EXPECT_NE(qr.context.find("\"co_detected\":[\"banana\"]"), std::string::npos);
  EXPECT_NE(qr.context.find("\"visibility\":0.5"), std::string::npos) << qr.context;
  const auto& qs = rep.lgbu_queries[1];
  // The surface question covers the inspected room only: bel(x_s | living room).
  EXPECT_EQ(qs.options,
            (std::vector<std::string>{"coffee table in living room", "bench in living room"}));
  EXPECT_NE(qs.context.find("\"belief\":\"coffee table in living room: 0.50, bench in living "
                            "room: 0.50\""),
            std::string::npos)
      << qs.context;
  EXPECT_NE(qs.context.find("\"visibility\":1.0"), std::string::npos) << qs.context;
  LlmAnswer ans;
  ans.distribution = {1.0, 0.0};
  const int64_t seq = f.est->seq();
  f.est->ApplyLgbu(qr, ans);
  EXPECT_EQ(f.est->seq(), seq + 1);
  EXPECT_NEAR(f.Apple().room_prob[kLiving], 1.0 / 1.01, kTol);
  // Surface answer in shuffled option order, matched by text: (0.0, 0.8) floored -> (0.01,
  // 0.8) / 0.81; the kitchen's conditional is untouched.
  LlmAnswer as;
  as.options = {"bench in living room", "coffee table in living room"};
  as.distribution = {0.0, 0.8};
  f.est->ApplyLgbu(qs, as);
  EXPECT_NEAR(f.Apple().surface_given_room[kCoffee], 0.8 / 0.81, kTol);
  EXPECT_NEAR(f.Apple().surface_given_room[kBench], 0.01 / 0.81, kTol);
  EXPECT_NEAR(f.Apple().surface_given_room[kTable], 1.0, kTol);
  // An answer over another room's surfaces is refused, naming the option.
  LlmAnswer wrong;
  wrong.options = {"table in kitchen"};
  wrong.distribution = {1.0};
  EXPECT_THROW(f.est->ApplyLgbu(qs, wrong), std::invalid_argument);
}

TEST(HandWorked, DuplicateCommandIsNotAppliedTwice) {
  Fixture f("baseline");
  f.Init();
  f.vis.Set("coffee_table", 1.0);
  EXPECT_EQ(f.est->Update(f.Look("coffee_table", 5)).status, UpdateStatus::kApplied);
  EXPECT_EQ(f.est->Update(f.Look("coffee_table", 5)).status, UpdateStatus::kDuplicate);
  EXPECT_EQ(f.est->seq(), 1);
  EXPECT_NEAR(f.Apple().room_prob[kLiving], 0.505 / 1.5, kTol);
}

TEST(HandWorked, BadObservationsNameTheField) {
  Fixture f("baseline");
  f.Init();
  auto obs = f.Look("coffee_table", 1);
  obs.detections.push_back(Fixture::Det("apple", "coffee_table", {NAN, 2.0, 0.74}));
  try {
    f.est->Update(obs);
    FAIL() << "NaN accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("detections[0].position"), std::string::npos);
  }
  obs.detections[0].position = {2, 2, 0.74};
  obs.detections[0].surface = "sofa";
  EXPECT_NE(ValidateObservation(f.house, obs).find("detections[0].surface"), std::string::npos);
  obs.detections[0].surface = "";  // inferred from the position: the coffee table
  EXPECT_EQ(ValidateObservation(f.house, obs), "");
  f.est->Update(obs);
  EXPECT_EQ(f.Apple().found_surface, kCoffee);
  obs.command_id = 2;
  obs.detections[0].position = {4.5, 4.5, 0.74};  // on no surface
  EXPECT_THROW(f.est->Update(obs), std::invalid_argument);
  EXPECT_EQ(f.est->seq(), 1);
}

}  // namespace
}  // namespace coco::estimator
