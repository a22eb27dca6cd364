// Session: the node's logic without transport (queries, answers, buffering, LGBU, restore).
#include <gtest/gtest.h>

#include "coco/estimator/session.h"
#include "test_support.h"

namespace coco::estimator {
namespace {

Session::VisibilityFactory Analytic(const core::CameraConfig& cam) {
  return [cam](const core::Household& h) {
    return std::make_unique<test::AnalyticVisibility>(h, cam);
  };
}

LlmAnswer Answer(const LlmQuery& q) {
  LlmAnswer a;
  if (q.kind == QueryKind::kPriorRoom || q.kind == QueryKind::kPriorSurface ||
      q.kind == QueryKind::kLgbu) {
    a.distribution.assign(q.options.size(), 0.0);
    a.distribution.back() = 1.0;  // kitchen / table in kitchen
  } else if (q.kind == QueryKind::kSimilarity) {
    a.value = 0.8;
  } else {
    a.value = 0.0;
  }
  return a;
}

void AnswerAll(Session* s) {
  for (const auto& o : s->Pending())
    EXPECT_TRUE(s->OnAnswer(o.request_id, o.query.kind, o.query.object, o.query.other_object,
                            Answer(o.query)));
}

core::Observation BananaOnTable(int64_t id) {
  core::Observation obs;
  obs.command_id = id;
  obs.camera.position = {6.0, 2.5, 1.1};
  core::Detection d;
  d.object_class = "banana";
  d.surface = "table";
  d.position = {7.5, 2.5, 0.74};
  obs.detections.push_back(d);
  return obs;
}

TEST(Session, AsksAppliesBuffersAndRestores) {
  core::CameraConfig cam;
  EstimatorConfig cfg;
  cfg.method = "mcqa_comodel";
  cfg.num_particles = 200;
  Session s(cfg, cam, 5, Analytic(cam), 100);
  EXPECT_FALSE(s.ready());
  s.SetWorld(test::TwoRoomHouse());
  EXPECT_TRUE(s.Pending().empty());
  s.SetTask({"apple"}, "ep1");
  // 2 priors + 4 similarities + 4 toggles.
  const auto pending = s.Pending();
  ASSERT_EQ(pending.size(), 10u);
  EXPECT_EQ(pending.front().request_id, 100);
  EXPECT_NE(s.detail().find("waiting for 10"), std::string::npos);
  // An observation before the answers is buffered, then applied.
  EXPECT_FALSE(s.OnObservation(BananaOnTable(1)).has_value());
  // A reply whose query does not match its id is ignored.
  EXPECT_FALSE(s.OnAnswer(pending[0].request_id, QueryKind::kToggle, "x", "", {}));
  AnswerAll(&s);
  ASSERT_TRUE(s.ready());
  EXPECT_TRUE(s.Pending().empty());
  EXPECT_EQ(s.estimator()->seq(), 1);  // the buffered observation
  EXPECT_GT(s.TakeChanges(), 0);
  // Re-sent observation: not applied twice.
  EXPECT_EQ(s.OnObservation(BananaOnTable(1))->status, UpdateStatus::kDuplicate);
  // A class not in the layout's list: its similarity / toggle are asked for.
  auto obs = BananaOnTable(2);
  obs.detections[0].object_class = "pear";
  const auto rep = s.OnObservation(obs);
  EXPECT_EQ(rep->unknown_classes, std::vector<std::string>{"pear"});
  EXPECT_EQ(s.Pending().size(), 2u);
  AnswerAll(&s);
  EXPECT_TRUE(s.estimator()->semantics().Similarity("apple", "pear").has_value());
  // Bad content names the field.
  auto bad = BananaOnTable(3);
  bad.detections[0].surface = "sofa";
  EXPECT_THROW(s.OnObservation(bad), std::invalid_argument);

  // Restart: a new session restores the snapshot once the world is known.
  const std::string snap = s.estimator()->Snapshot();
  const auto before = s.estimator()->Export(0);
  Session r(cfg, cam, 99, Analytic(cam), 200);
  r.SetPendingSnapshot(snap, "test.snapshot");
  EXPECT_FALSE(r.ready());
  r.SetWorld(test::TwoRoomHouse());
  ASSERT_TRUE(r.ready());
  EXPECT_EQ(r.detail(), "restored belief seq=2 of episode 'ep1' from test.snapshot");
  EXPECT_TRUE(r.Pending().empty());
  EXPECT_EQ(r.estimator()->Export(0).objects[0].room_prob, before.objects[0].room_prob);
  r.SetTask({"apple"}, "ep1");  // the same episode re-announced: kept
  EXPECT_TRUE(r.ready());
  EXPECT_EQ(r.estimator()->seq(), 2);
  r.SetTask({"apple"}, "ep2");  // a new episode: reset, asks again
  EXPECT_FALSE(r.ready());
  EXPECT_EQ(r.Pending().size(), 10u);
}

TEST(Session, SnapshotOfAnotherEpisodeIsNotRestored) {
  core::CameraConfig cam;
  EstimatorConfig cfg;
  cfg.method = "baseline";
  cfg.num_particles = 50;
  Session s(cfg, cam, 5, Analytic(cam));
  s.SetWorld(test::TwoRoomHouse());
  s.SetTask({"apple"}, "ep1");
  ASSERT_TRUE(s.ready());
  const std::string snap = s.estimator()->Snapshot();
  Session r(cfg, cam, 5, Analytic(cam));
  r.SetPendingSnapshot(snap, "x");
  r.SetTask({"apple"}, "ep2");
  r.SetWorld(test::TwoRoomHouse());
  ASSERT_TRUE(r.ready());
  EXPECT_EQ(r.estimator()->tag(), "ep2");
  EXPECT_EQ(r.detail().find("restored"), std::string::npos);
}

TEST(Session, LgbuRoundTrip) {
  core::CameraConfig cam;
  EstimatorConfig cfg;
  cfg.method = "lgbu";
  cfg.num_particles = 100;
  Session s(cfg, cam, 5, Analytic(cam));
  s.SetWorld(test::TwoRoomHouse());
  s.SetTask({"apple"}, "ep");
  ASSERT_TRUE(s.ready());
  s.OnObservation(BananaOnTable(1));
  const auto p = s.Pending();
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].query.kind, QueryKind::kLgbu);
  AnswerAll(&s);
  const auto b = s.estimator()->Export(0).objects[0];
  EXPECT_NEAR(b.room_prob[1], 1.0 / 1.01, 1e-12);  // answer (0, 1) floored at 0.01
  EXPECT_EQ(s.estimator()->seq(), 3);
}

}  // namespace
}  // namespace coco::estimator
