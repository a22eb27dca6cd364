// The household memory: posteriors worked by hand, the move rate learned from surprises, and
// the memory inside the node's snapshot (exact round trip; a corrupt one costs the memory,
// not the process).
#include "coco/estimator/memory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <nlohmann/json.hpp>

#include "coco/estimator/session.h"
#include "test_support.h"

namespace coco::estimator {
namespace {

// Two one-cell surfaces in one room (0.2 m squares: cell_m 0.25 gives one cell each).
core::Household TwoSmallSurfaces() {
  core::Household h;
  h.name = "two_small";
  core::Room r{"kitchen", "kitchen", {}};
  r.bounds.min = {0, 0};
  r.bounds.max = {5, 5};
  h.rooms = {r};
  h.surfaces = {test::MakeSurface("a", "kitchen", 1.0, 1.0, 0.1, 0.1),
                test::MakeSurface("b", "kitchen", 3.0, 1.0, 0.1, 0.1)};
  return h;
}

// S square surfaces of half side `half` in a row in one hall (cell_m 0.25: 0.1 gives one cell
// each, 0.2 a 2 x 2 grid).
core::Household HallOfSurfaces(const std::string& name, int S, double half) {
  core::Household h;
  h.name = name;
  core::Room r{"hall", "hall", {}};
  r.bounds.min = {0, 0};
  r.bounds.max = {2.0 * S + 6.0, 5};
  h.rooms = {r};
  for (int s = 0; s < S; ++s)
    h.surfaces.push_back(
        test::MakeSurface("s" + std::to_string(s), "hall", 1.0 + 2.0 * s, 1.0, half, half));
  return h;
}

TEST(HouseholdMemory, CellsCoverEverySurface) {
  const core::Household h = test::TwoRoomHouse();  // 0.7 m x 0.7 m tops
  HouseholdMemory m(h, MemoryConfig{}, 0.01, 0.01, 0.04);
  for (int s = 0; s < 3; ++s) {
    EXPECT_EQ(m.GridX(s), 3);  // ceil(0.7 / 0.25)
    EXPECT_EQ(m.GridY(s), 3);
    EXPECT_EQ(m.FirstCell(s), 9 * s);
    EXPECT_EQ(m.SamplePoints(s).size(), 36u);  // 2 x 2 per cell
  }
  EXPECT_EQ(m.num_cells(), 27);
  // The corner cell of the table holds a point near its corner; the centre the centre.
  EXPECT_EQ(m.CellAt(2, {7.5 - 0.34, 2.5 - 0.34, 0.74}), 18);
  EXPECT_EQ(m.CellAt(2, {7.5, 2.5, 0.74}), 18 + 4);
  EXPECT_EQ(m.CellAt(2, {100, 100, 0}), 18 + 8);  // clamped onto the top
}

// One remembered miss and one transition step, by hand. Prior (0.5, 0.5); a look at surface a
// with v = 0.8 that did not see the mug (eq. 6): here (1 - v) + v p_fn = 0.208, elsewhere
// 1 - v p_fp = 0.992, so alpha(a) = 0.5 * 0.208 / (0.5 * 0.208 + 0.5 * 0.992) = 0.173333.
// One hour later at a rate of ln 2 per hour the mug stayed with s = 0.5, else moved to a cell
// of the prior: alpha(a) = 0.5 * 0.173333 + 0.5 * 0.5 = 0.336667, alpha(b) = 0.663333.
TEST(HouseholdMemory, OneMissThenOneTransitionByHand) {
  MemoryConfig cfg;
  cfg.coverage_full = 1.0;  // v is the coverage itself
  HouseholdMemory m(TwoSmallSurfaces(), cfg, 0.01, 0.01, 0.04);
  ASSERT_EQ(m.num_cells(), 2);
  m.RecordLook(0.0, "task1", {{0, {0.8}}}, {});
  ASSERT_EQ(m.size(), 1u);
  double ll = 0.0;
  const auto at0 = m.CellBeliefAtRate("mug", {0.5, 0.5}, 0.0, std::log(2.0), &ll);
  EXPECT_NEAR(at0[0], 0.208 / 1.2, 1e-12);
  EXPECT_NEAR(at0[1], 0.992 / 1.2, 1e-12);
  // log of the normaliser relative to "elsewhere": 0.5 (0.208 / 0.992) + 0.5.
  EXPECT_NEAR(ll, std::log(0.5 * 0.208 / 0.992 + 0.5), 1e-12);
  const auto at1h = m.CellBeliefAtRate("mug", {0.5, 0.5}, 3600.0, std::log(2.0));
  EXPECT_NEAR(at1h[0], 0.336667, 1e-6);
  EXPECT_NEAR(at1h[1], 0.663333, 1e-6);
  // Rate 0 (nothing ever moves): the miss counts in full, whenever it was.
  const auto frozen = m.CellBeliefAtRate("mug", {0.5, 0.5}, 1e9, 0.0);
  EXPECT_NEAR(frozen[0], 0.173333, 1e-6);
  // A second look at the same cells in the same task is no new evidence (same entry).
  m.RecordLook(10.0, "task1", {{0, {0.5}}}, {});
  EXPECT_EQ(m.size(), 1u);
  EXPECT_NEAR(m.CellBeliefAtRate("mug", {0.5, 0.5}, 10.0, 0.0)[0], 0.173333, 1e-6);
}

// The miss model saturates: an object shows itself from part of its cell, so a coverage of
// coverage_full (default 0.6) or more is a full look. Coverage 0.3 is v = 0.5: here
// (1 - 0.5) + 0.5 * 0.01 = 0.505, elsewhere 1 - 0.5 * 0.01 = 0.995, alpha(a) = 0.505 / 1.5;
// coverage 0.6 is v = 1: 0.01 / (0.01 + 0.99) = 0.01. With the share itself (coverage_full 1)
// a look at 0.6 would leave 0.4 + 0.006 = 0.406 against 0.994: alpha(a) = 0.406 / 1.4.
TEST(HouseholdMemory, APartialLookCountsInFullFromCoverageFull) {
  HouseholdMemory m(TwoSmallSurfaces(), MemoryConfig{}, 0.01, 0.01, 0.04);
  ASSERT_DOUBLE_EQ(m.config().coverage_full, 0.6);
  m.RecordLook(0.0, "task1", {{0, {0.3}}}, {});
  EXPECT_NEAR(m.CellBeliefAtRate("mug", {0.5, 0.5}, 0.0, 0.0)[0], 0.505 / 1.5, 1e-12);
  HouseholdMemory full(TwoSmallSurfaces(), MemoryConfig{}, 0.01, 0.01, 0.04);
  full.RecordLook(0.0, "task1", {{0, {0.6}}}, {});
  EXPECT_NEAR(full.CellBeliefAtRate("mug", {0.5, 0.5}, 0.0, 0.0)[0], 0.01, 1e-12);
  MemoryConfig linear;
  linear.coverage_full = 1.0;
  HouseholdMemory share(TwoSmallSurfaces(), linear, 0.01, 0.01, 0.04);
  share.RecordLook(0.0, "task1", {{0, {0.6}}}, {});
  EXPECT_NEAR(share.CellBeliefAtRate("mug", {0.5, 0.5}, 0.0, 0.0)[0], 0.406 / 1.4, 1e-12);
}

// A detection, then the robot's own placement: seen on a is (1 - p_fn) / p_fp = 99 times
// likelier there; put on b by the robot, it is on b (a known move, no likelihood).
TEST(HouseholdMemory, ADetectionAndThePlacementByHand) {
  HouseholdMemory m(TwoSmallSurfaces(), MemoryConfig{}, 0.01, 0.01, 0.04);
  m.RecordLook(0.0, "t1", {{0, {1.0}}}, {{"mug", 0, {1.0, 1.0, 0.74}}});
  const auto b = m.CellBeliefAtRate("mug", {0.5, 0.5}, 0.0, 0.1);
  EXPECT_NEAR(b[0], 0.99, 1e-12);
  m.RecordPlaced(5.0, "t1", "mug", 1, {3.0, 1.0, 0.74});
  const auto c = m.CellBeliefAtRate("mug", {0.5, 0.5}, 5.0, 0.1);
  EXPECT_NEAR(c[1], 1.0 - 1e-6 * 0.5, 1e-9);
  // The placement is not a surprise about people: the likelihoods of every rate are equal.
  double l1 = 0, l2 = 0;
  m.CellBeliefAtRate("mug", {0.5, 0.5}, 5.0, 0.001, &l1);
  m.CellBeliefAtRate("mug", {0.5, 0.5}, 5.0, 50.0, &l2);
  EXPECT_NEAR(l1, l2, 1e-9);
}

// The move rate, learned from surprises: 20 objects on 8 one-cell surfaces, a full look at
// every surface every hour, each object moved between looks with probability
// 1 - exp(-lambda* 1 h) to a uniform surface. With a few hundred moves the posterior mean is
// within 15 % of lambda* (its sampling error is about 5 %).
TEST(HouseholdMemory, TheMoveRateConvergesToTheTrueRate) {
  const int S = 8, N = 20;
  const core::Household h = HallOfSurfaces("grid", S, 0.1);
  for (const double truth : {0.05, 0.3, 1.5}) {
    MemoryConfig cfg;
    cfg.move_rate_grid = 121;  // 20 points per decade
    cfg.max_entries = 100000;
    HouseholdMemory m(h, cfg, 0.01, 0.01, 0.04);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<int> where(N);
    for (int k = 0; k < N; ++k) where[k] = k % S;
    const int periods = truth < 0.1 ? 400 : 160;  // a few hundred moves each
    for (int t = 0; t < periods; ++t) {
      if (t > 0)
        for (int k = 0; k < N; ++k)
          if (u(rng) < 1.0 - std::exp(-truth)) where[k] = static_cast<int>(u(rng) * S);
      std::map<int, std::vector<double>> cov;
      std::vector<HouseholdMemory::Detection> seen;
      for (int s = 0; s < S; ++s) cov[s] = {1.0};
      for (int k = 0; k < N; ++k)
        seen.push_back({"obj" + std::to_string(k), where[k], h.surfaces[where[k]].box.center});
      m.RecordLook(3600.0 * t, "task" + std::to_string(t), cov, seen);
    }
    const MoveRateEstimate e = m.MoveRate();
    std::printf("true %.3f: mean %.3f [%.3f, %.3f]\n", truth, e.mean_per_h, e.lo_per_h, e.hi_per_h);
    EXPECT_NEAR(e.mean_per_h, truth, 0.15 * truth) << "true rate " << truth;
    // The 90 % interval holds it, to one grid step (quantiles are grid points).
    EXPECT_LE(e.lo_per_h, truth * std::pow(10.0, 0.05));
    EXPECT_GE(e.hi_per_h, truth / std::pow(10.0, 0.05));
  }
}

// Surface a of 2 x 2 cells (0.4 m square), surface b of one; prior (0.5, 0.5), so each cell
// of a has 0.125. A full look at a (n_view = 4 cells in view) sees the mug in cell a0. A
// spurious detection lands in one of the 4 cells: p_fp / 4 = 0.0025 per cell, so a0 is
// (1 - p_fn) / 0.0025 = 396 times likelier (a look that saw the class touches only its
// cell): alpha(a0) = 0.125 * 396 / (0.125 * 396 + 3 * 0.125 + 0.5) = 49.5 / 50.375 =
// 0.982630. (Read per cell, p_fp = 0.01 gave 99 and 12.375 / 13.25 = 0.933962.)
TEST(HouseholdMemory, ASpuriousDetectionLandsInOneOfTheCellsInView) {
  core::Household h = TwoSmallSurfaces();
  h.surfaces[0].box.half = {0.2, 0.2, h.surfaces[0].box.half.z()};
  HouseholdMemory m(h, MemoryConfig{}, 0.01, 0.01, 0.04);
  ASSERT_EQ(m.CellsOf(0), 4);
  ASSERT_EQ(m.CellsOf(1), 1);
  const Eigen::Vector3d at(0.9, 0.9, 0.74);  // the corner cell of a
  const int a0 = m.CellAt(0, at);
  m.RecordLook(0.0, "t1", {{0, {1.0, 1.0, 1.0, 1.0}}}, {{"mug", 0, at}});
  const auto b = m.CellBelief("mug", {0.5, 0.5}, 0.0);  // one entry, now: no transition
  EXPECT_NEAR(b[a0], 49.5 / 50.375, 1e-12);
  EXPECT_NEAR(b[a0], 0.982630, 1e-6);
  EXPECT_NEAR(b[m.FirstCell(1)], 0.5 / 50.375, 1e-12);
}

// The rate from partial looks: 30 objects on 12 surfaces of 2 x 2 cells, two surfaces looked
// at (fully) per hour, so a moved object is mostly seen again elsewhere before its old place
// is looked at. Each look also makes, per class not in view, a spurious detection with
// probability p_fp in one of its cells (the memory's own model). lambda* = 0.5 per hour, 200
// hours: the posterior mean is within 15 % of it (0.501). With p_fp read per cell it came out
// at 0.383, its 90 % interval [0.355, 0.398] below the truth.
TEST(HouseholdMemory, TheRateIsLearnedFromObjectsSeenElsewhere) {
  const int S = 12, N = 30, C = 4;
  const core::Household h = HallOfSurfaces("grid4", S, 0.2);
  MemoryConfig cfg;
  cfg.move_rate_grid = 121;
  cfg.max_entries = 100000;
  HouseholdMemory m(h, cfg, 0.01, 0.01, 0.04);
  ASSERT_EQ(m.CellsOf(0), C);
  // The centre of cell c of surface s.
  auto centre = [&](int s, int c) {
    const Eigen::Vector3d o = h.surfaces[s].box.center;
    return Eigen::Vector3d(o.x() + (c % 2 ? 0.1 : -0.1), o.y() + (c / 2 ? 0.1 : -0.1), 0.74);
  };
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto pick = [&](int n) { return std::min(n - 1, static_cast<int>(u(rng) * n)); };
  const double truth = 0.5;
  std::vector<std::pair<int, int>> where(N);
  for (auto& w : where) w = {pick(S), pick(C)};
  for (int t = 0; t < 200; ++t) {
    if (t > 0)
      for (auto& w : where)
        if (u(rng) < 1.0 - std::exp(-truth)) w = {pick(S), pick(C)};
    const int s1 = pick(S);
    int s2 = pick(S - 1);
    if (s2 >= s1) ++s2;
    for (const int s : {s1, s2}) {
      std::vector<HouseholdMemory::Detection> seen;
      for (int k = 0; k < N; ++k) {
        const std::string cls = "obj" + std::to_string(k);
        if (where[k].first == s) {
          if (u(rng) < 0.99) seen.push_back({cls, s, centre(s, where[k].second)});
        } else if (u(rng) < 0.01) {
          seen.push_back({cls, s, centre(s, pick(C))});
        }
      }
      m.RecordLook(3600.0 * t + 30.0 * (s == s2), "task" + std::to_string(t),
                   {{s, std::vector<double>(C, 1.0)}}, seen);
    }
  }
  const MoveRateEstimate e = m.MoveRate();
  std::printf("true %.3f: mean %.3f [%.3f, %.3f]\n", truth, e.mean_per_h, e.lo_per_h, e.hi_per_h);
  EXPECT_NEAR(e.mean_per_h, truth, 0.15 * truth);
}

// The prior alone (no surprises yet) is the configured log-normal: its median at the grid
// point nearest move_rate_prior_per_h.
TEST(HouseholdMemory, WithoutSurprisesTheRateIsThePrior) {
  MemoryConfig cfg;
  HouseholdMemory m(TwoSmallSurfaces(), cfg, 0.01, 0.01, 0.04);
  const auto& w = m.RatePosterior();
  const auto& g = m.RateGrid();
  size_t best = 0;
  for (size_t i = 0; i < w.size(); ++i)
    if (w[i] > w[best]) best = i;
  EXPECT_NEAR(std::log10(g[best]), std::log10(cfg.move_rate_prior_per_h), 0.126);
}

TEST(HouseholdMemory, BoundedByFoldingTheOldestIntoTheNextLookThere) {
  MemoryConfig cfg;
  cfg.max_entries = 4;
  HouseholdMemory m(TwoSmallSurfaces(), cfg, 0.01, 0.01, 0.04);
  for (int t = 0; t < 50; ++t)
    m.RecordLook(60.0 * t, "task" + std::to_string(t), {{t % 2, {0.3}}},
                 t == 0 ? std::vector<HouseholdMemory::Detection>{{"mug", 0, {1.0, 1.0, 0.74}}}
                        : std::vector<HouseholdMemory::Detection>{});
  EXPECT_EQ(m.size(), 4u);
  // The mug's old sighting survives the folds (no later look saw its cell well)...
  auto has_mug = [&] {
    for (const auto& e : m.entries())
      for (const auto& s : e.seen)
        if (s.cls == "mug") return true;
    return false;
  };
  EXPECT_TRUE(has_mug());
  // ... until a newer look sees its cell well and not the mug: folded, that look wins.
  for (int t = 50; t < 60; ++t)
    m.RecordLook(60.0 * t, "task" + std::to_string(t), {{0, {0.9}}}, {});
  EXPECT_EQ(m.size(), 4u);
  EXPECT_FALSE(has_mug());
}

Session::VisibilityFactory Analytic(const core::CameraConfig& cam) {
  return [cam](const core::Household& h) {
    return std::make_unique<test::AnalyticVisibility>(h, cam);
  };
}

void AnswerAll(Session* s) {
  for (const auto& o : s->Pending()) {
    LlmAnswer a;
    a.distribution.assign(o.query.options.size(), 1.0 / o.query.options.size());
    s->OnAnswer(o.request_id, o.query.kind, o.query.object, o.query.other_object, a);
  }
}

// A new task for `cls` with every LLM question answered; true when the session is ready.
/// The session tests' estimator config: Baseline (no LLM question), `particles` per surface.
EstimatorConfig BaselineConfig(int particles) {
  EstimatorConfig cfg;
  cfg.method = "baseline";
  cfg.num_particles = particles;
  return cfg;
}

/// A session in the two-room house with the analytic visibility model; `snapshot`, if given,
/// is restored as the node restores its file at start (before the world).
std::unique_ptr<Session> InHouse(const EstimatorConfig& cfg, const std::string& snapshot = "") {
  const core::CameraConfig cam;
  auto s = std::make_unique<Session>(cfg, cam, 5, Analytic(cam), 100);
  if (!snapshot.empty()) s->SetPendingSnapshot(snapshot, "state/estimator.snapshot");
  s->SetWorld(test::TwoRoomHouse());
  return s;
}

bool StartTask(Session* s, const std::string& cls, const std::string& episode, double t) {
  s->SetTask({cls}, episode, t);
  AnswerAll(s);
  return s->ready();
}

core::Observation LookAtTable(int64_t id, double t, bool banana) {
  core::Observation obs;
  obs.command_id = id;
  obs.time_s = t;
  obs.camera.position = {6.0, 2.5, 1.1};
  obs.looked_at_surface = "table";
  if (banana) {
    core::Detection d;
    d.object_class = "banana";
    d.surface = "table";
    d.position = {7.5, 2.5, 0.74};
    obs.detections.push_back(d);
  }
  return obs;
}

// Two tasks in one home: the memory of the first is evidence for the second; the node's
// snapshot holds both and round-trips bit-exactly through a restarted session.
TEST(SessionMemory, TheSecondTaskStartsFromWhatTheFirstSawAndTheSnapshotRoundTrips) {
  EstimatorConfig cfg = BaselineConfig(100);
  const auto s = InHouse(cfg);
  ASSERT_TRUE(StartTask(s.get(), "apple", "ep1", 0.0));
  s->OnObservation(LookAtTable(1, 10.0, true));
  ASSERT_NE(s->memory(), nullptr);
  EXPECT_EQ(s->memory()->size(), 1u);
  // The banana's task, an hour later: the kitchen table holds most of its belief.
  ASSERT_TRUE(StartTask(s.get(), "banana", "ep2", 3610.0));
  const auto b = s->estimator()->Export().objects.at(0);
  EXPECT_GT(b.room_prob[test::kKitchen], 0.8);
  const std::string snap = s->Snapshot();
  const auto r = InHouse(cfg, snap);
  ASSERT_TRUE(r->ready());
  ASSERT_NE(r->memory(), nullptr);
  EXPECT_EQ(r->memory()->size(), 1u);
  EXPECT_EQ(r->Snapshot(), snap);  // bit-exact: doubles as bytes
  EXPECT_TRUE(r->memory_error().empty());
  // A new world (another layout) clears the memory; Forget does on purpose.
  r->Forget("test");
  EXPECT_TRUE(r->memory()->empty());
}

// A remembered sighting places the next task's particles where the object was seen, not
// anywhere on its memory cell: the banana seen 0.1 m off the centre of the table's middle cell
// (0.7 m top, 3 x 3 cells of 0.233 m; the cell spans +-0.117 m around the centre). Uniform in
// the cell the particles' mean would be the cell's centre, 0.14 m from the sighting; drawn
// around the sighting with eq. 13's sigma (0.05 m) it is the sighting, and nearly every
// particle is within 3 sigma of it.
TEST(SessionMemory, ARememberedSightingPutsTheParticlesWhereTheObjectWasSeen) {
  EstimatorConfig cfg = BaselineConfig(400);
  const auto s = InHouse(cfg);
  ASSERT_TRUE(StartTask(s.get(), "apple", "ep1", 0.0));
  core::Observation look = LookAtTable(1, 10.0, true);
  const Eigen::Vector3d seen(7.6, 2.6, 0.74);
  look.detections[0].position = seen;
  s->OnObservation(look);
  ASSERT_TRUE(StartTask(s.get(), "banana", "ep2", 20.0));
  const auto b = s->estimator()->Export().objects.at(0);
  const auto& ps = b.particles.at(2);  // the table
  ASSERT_FALSE(ps.empty());
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double w = 0.0;
  int near = 0;
  for (const auto& p : ps) {
    mean += p.weight * p.position.head<2>();
    w += p.weight;
    near += (p.position.head<2>() - seen.head<2>()).norm() < 3.0 * cfg.measurement_sigma_m;
  }
  mean /= w;
  EXPECT_LT((mean - seen.head<2>()).norm(), 0.03) << mean.transpose();
  EXPECT_GT(near, 0.95 * static_cast<double>(ps.size()));
}

// An object seen in an earlier task and probably still there is an occluder from the next
// task's start (the planner gets it with the belief), with the detector's extent; a look at
// its place that does not see it removes it (people moved it). With occluder_min_p_there
// above 1 nothing remembered occludes.
TEST(SessionMemory, ARememberedObjectOccludesUntilALookSaysItIsGone) {
  EstimatorConfig cfg = BaselineConfig(100);
  const auto s = InHouse(cfg);
  ASSERT_TRUE(StartTask(s.get(), "apple", "ep1", 0.0));
  core::Observation look = LookAtTable(1, 10.0, true);
  look.detections[0].size = {0.1, 0.3, 0.2};
  s->OnObservation(look);
  ASSERT_TRUE(StartTask(s.get(), "mug", "ep2", 20.0));
  const auto occ = s->estimator()->Export().occluders;
  ASSERT_EQ(occ.size(), 1u);
  EXPECT_EQ(occ[0].name, "remembered:banana");
  EXPECT_EQ(occ[0].center, Eigen::Vector3d(7.5, 2.5, 0.74));
  EXPECT_EQ(occ[0].half, Eigen::Vector3d(0.05, 0.15, 0.1));
  // It survives a restart of the estimator as what it is.
  const auto r = InHouse(cfg, s->Snapshot());
  ASSERT_TRUE(r->ready());
  ASSERT_EQ(r->estimator()->Export().occluders.size(), 1u);
  ASSERT_NE(r->memory(), nullptr);
  ASSERT_EQ(r->memory()->entries().at(0).seen.size(), 1u);
  EXPECT_EQ(r->memory()->entries()[0].seen[0].size, Eigen::Vector3d(0.1, 0.3, 0.2));
  // The table in view, no banana: it was moved, it hides nothing any more.
  r->OnObservation(LookAtTable(2, 30.0, false));
  EXPECT_TRUE(r->estimator()->Export().occluders.empty());

  cfg.memory.occluder_min_p_there = 1.5;
  const auto off = InHouse(cfg);
  ASSERT_TRUE(StartTask(off.get(), "apple", "ep1", 0.0));
  off->OnObservation(look);
  ASSERT_TRUE(StartTask(off.get(), "mug", "ep2", 20.0));
  EXPECT_TRUE(off->estimator()->Export().occluders.empty());
}

// A corrupt memory in a snapshot is an error naming the file and the field; the estimator
// keeps its belief and starts without memory.
TEST(SessionMemory, ACorruptMemoryIsNamedAndTheEstimatorStartsWithoutIt) {
  EstimatorConfig cfg = BaselineConfig(100);
  const auto s = InHouse(cfg);
  s->SetTask({"apple"}, "ep1", 0.0);
  AnswerAll(s.get());
  s->OnObservation(LookAtTable(1, 10.0, true));
  const std::string snap = s->Snapshot();
  nlohmann::json j = nlohmann::json::from_cbor(std::vector<uint8_t>(snap.begin(), snap.end()));
  j["memory"]["entries"][0]["coverage"] = nlohmann::json::binary({1, 2, 3});
  const std::vector<uint8_t> bad = nlohmann::json::to_cbor(j);
  const auto r = InHouse(cfg, std::string(bad.begin(), bad.end()));
  EXPECT_TRUE(r->ready());  // the belief came back
  ASSERT_NE(r->memory(), nullptr);
  EXPECT_TRUE(r->memory()->empty());
  EXPECT_NE(r->memory_error().find("state/estimator.snapshot"), std::string::npos)
      << r->memory_error();
  EXPECT_NE(r->memory_error().find("memory.entries[0].coverage"), std::string::npos)
      << r->memory_error();
  HouseholdMemory m(test::TwoRoomHouse(), MemoryConfig{}, 0.01, 0.01, 0.04);
  try {
    m.FromJson(j["memory"]);
    FAIL() << "a corrupt memory was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("memory.entries[0].coverage: 3 bytes"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace coco::estimator
