#include "safevln/agent/etpnav_agent.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "agent_fixtures.h"
#include "safevln/core/error.h"

namespace safevln {
namespace {

using agent_test::AddSolid;
using agent_test::EpisodeRun;
using agent_test::PointGoalEpisode;
using agent_test::Room;
using agent_test::RunEpisode;

using agent_test::ScriptedPredictor;

EtpNavConfig Config(SafeVlnMode mode) {
  EtpNavConfig c;
  c.safe_vln = mode;
  c.track_occupancy = false;
  return c;
}

// A wall segment between the start and the best ghost A; B lies to the side, C and the goal
// ghost G lead around the wall.
class ReselectionTest : public ::testing::Test {
 protected:
  ReselectionTest() : room_(Room(-4, -4, 4, 4)) {
    AddSolid(&room_, Aabb::Of(-1, 0, 0.3f, 1, 2.5f, 0.5f), "wall");
    sim_ = std::make_unique<Simulator>(room_, NavMesh::Build(room_));
    auto at = [&](float x, float z) { return *sim_->navmesh().Snap(Vec3f(x, 0, z)); };
    start_ = at(0, 2);
    a_ = at(0, -1);
    points_ = {a_, at(-2, 0.8f), at(-2, -1.5f), at(0, -2.5f)};
    episode_ = PointGoalEpisode(start_, 0.0f, at(0, -2.5f));
  }
  EpisodeRun Run(SafeVlnMode mode, std::unique_ptr<EtpNavAgent>* keep) {
    return Run(Config(mode), keep);
  }
  EpisodeRun Run(const EtpNavConfig& config, std::unique_ptr<EtpNavAgent>* keep) {
    *keep = std::make_unique<EtpNavAgent>(config, std::make_unique<TeacherPlanner>(),
                                          std::make_unique<ScriptedPredictor>(sim_.get(), points_));
    return RunEpisode(*sim_, **keep, episode_, 7);
  }
  Mesh room_;
  std::unique_ptr<Simulator> sim_;
  Vec3f start_, a_;
  std::vector<Vec3f> points_;
  Episode episode_;
};

TEST_F(ReselectionTest, ReselectionBlocksTheWaypointBehindTheWallAndTakesTheNextGhost) {
  std::unique_ptr<EtpNavAgent> with, without;
  const EpisodeRun r = Run(SafeVlnMode::kReselect, &with);
  const EpisodeRun n = Run(SafeVlnMode::kOff, &without);

  // With re-selection: A (the teacher's first choice) is blocked from the start node after
  // the stall and the agent goes to B instead, and reaches the goal around the wall. (Later
  // sightings of A from other nodes may reopen it: rule 2 of reselection.h.)
  const auto& d = with->decisions();
  ASSERT_FALSE(d.empty());
  ASSERT_GE(d[0].targets.size(), 2u);
  const int ghost_a = d[0].targets[0];
  EXPECT_LT((with->graph().node(ghost_a).position - a_).norm(), 0.3f);
  EXPECT_EQ(d[0].blocked, std::vector<int>{ghost_a});
  const std::vector<int>& fronts = with->graph().node(ghost_a).blocked_fronts;
  EXPECT_NE(std::find(fronts.begin(), fronts.end(), d[0].current_node), fronts.end());
  for (size_t k = 1; k < d[0].targets.size(); ++k) EXPECT_NE(d[0].targets[k], ghost_a);
  {
    // With the ghost blocked for every route (rules 1 and 2 off), A is never chosen again.
    EtpNavConfig legacy = Config(SafeVlnMode::kReselect);
    legacy.reselection.block_pairs = false;
    legacy.graph.unblock_on_new_front = false;
    std::unique_ptr<EtpNavAgent> agent;
    Run(legacy, &agent);
    const auto& ld = agent->decisions();
    ASSERT_FALSE(ld.empty());
    const int a_id = ld[0].targets[0];
    EXPECT_TRUE(agent->graph().node(a_id).blocked);
    for (size_t i = 0; i < ld.size(); ++i) {
      for (size_t k = i == 0 ? 1 : 0; k < ld[i].targets.size(); ++k) {
        EXPECT_NE(ld[i].targets[k], a_id);
      }
    }
  }
  EXPECT_GE(r.stats["reselections"].get<int>(), 1);
  EXPECT_TRUE(r.stopped);
  EXPECT_LT((r.positions.back() - episode_.goals[0].position).norm(), 1.5f);

  // Without it the agent keeps walking into the wall.
  EXPECT_EQ(n.stats["reselections"].get<int>(), 0);
  EXPECT_GE(n.stats["stalls"].get<int>(), 1);  // detected, but not acted on
  const double nc_with = static_cast<double>(r.collisions) / r.steps;
  const double nc_without = static_cast<double>(n.collisions) / n.steps;
  EXPECT_GT(n.collisions, 2 * r.collisions);
  EXPECT_LT(nc_with, nc_without);
  EXPECT_LE(r.collisions, 3);  // two colliding steps detect the stall
  std::printf("N-C with re-selection %.3f (%d/%d), without %.3f (%d/%d)\n", nc_with, r.collisions,
              r.steps, nc_without, n.collisions, n.steps);
}

// Re-selection rule 4: the stall leaves the agent at the wall, 1.4 m from the node where it
// decided; the route to the next ghost starts by walking back to that node.
TEST_F(ReselectionTest, AfterAStallTheRouteStartsBackAtTheDecisionNode) {
  auto min_distance_to_start_after_first_collision = [&](const EpisodeRun& r) {
    float best = 1e9f;
    bool after = false;
    for (size_t i = 1; i < r.positions.size(); ++i) {
      after = after || (r.positions[i] - r.positions[i - 1]).norm() < 0.2f;
      if (after && i + 1 < r.positions.size()) {
        best = std::min(best, PlanarDistance(r.positions[i], start_));
      }
    }
    return best;
  };
  std::unique_ptr<EtpNavAgent> agent;
  EtpNavConfig c = Config(SafeVlnMode::kReselect);
  ASSERT_GT(c.reselection.return_after_stall_m, 0.0f);
  const EpisodeRun back = Run(c, &agent);
  EXPECT_LT(min_distance_to_start_after_first_collision(back), 0.2f);
  EXPECT_GE(agent->reselections(), 1);
  c.reselection.return_after_stall_m = 0.0f;
  const EpisodeRun straight = Run(c, &agent);
  EXPECT_GT(min_distance_to_start_after_first_collision(straight), 0.5f);
  EXPECT_LT((back.positions.back() - episode_.goals[0].position).norm(), 1.5f);
}

// The released code's trigger: head-on into the wall (sliding on) the motion Tryout finds the
// agent trapped; A is deleted, not blocked, and the agent goes to the next ghost, once.
TEST_F(ReselectionTest, TrappedTriggerConsumesTheGhostAndRetriesOncePerDecision) {
  EtpNavConfig c = Config(SafeVlnMode::kReselect);
  c.controller.tryout = TryoutMode::kMotion;
  c.reselection.trigger = ReselectTrigger::kTrapped;
  c.reselection.max_per_planning_step = 1;
  std::unique_ptr<EtpNavAgent> agent;
  const EpisodeRun r = Run(c, &agent);
  const auto& d = agent->decisions();
  ASSERT_FALSE(d.empty());
  ASSERT_EQ(d[0].targets.size(), 2u);
  const GraphNode& a = agent->graph().node(d[0].targets[0]);
  EXPECT_LT((a.position - a_).norm(), 0.3f);
  EXPECT_TRUE(a.removed);
  EXPECT_FALSE(a.blocked);
  EXPECT_TRUE(d[0].blocked.empty());
  for (const DecisionRecord& rec : d) EXPECT_LE(rec.targets.size(), 2u);
  EXPECT_GE(r.stats["trapped"].get<int>(), 1);
  EXPECT_EQ(r.stats["consumed_waypoints"].get<int>(), r.stats["reselections"].get<int>());
  EXPECT_GE(r.stats["reselections"].get<int>(), 1);
  EXPECT_TRUE(r.stopped);
  EXPECT_LT((r.positions.back() - episode_.goals[0].position).norm(), 1.5f);

  // Safe-VLN off with the same Tryout: trapped too, but nothing is re-selected.
  c.safe_vln = SafeVlnMode::kOff;
  const EpisodeRun off = Run(c, &agent);
  EXPECT_GE(off.stats["trapped"].get<int>(), 1);
  EXPECT_EQ(off.stats["reselections"].get<int>(), 0);
  EXPECT_FALSE(off.stats.contains("consumed_waypoints"));
}

TEST_F(ReselectionTest, TrappedTriggerWithoutTryoutIsRefused) {
  EtpNavConfig c = Config(SafeVlnMode::kReselect);
  c.reselection.trigger = ReselectTrigger::kTrapped;  // Tryout auto: off with sliding
  std::unique_ptr<EtpNavAgent> agent;
  EXPECT_THROW(Run(c, &agent), ConfigError);
}

TEST(ReselectTrigger, ParsesItsNames) {
  for (ReselectTrigger t : {ReselectTrigger::kStall, ReselectTrigger::kTrapped}) {
    EXPECT_EQ(ParseReselectTrigger(ReselectTriggerName(t)), t);
  }
  EXPECT_FALSE(ParseReselectTrigger("tryout"));
}

// The "ETPNav w/ JPS" row: the JPS controller plans around the wall on the egocentric grid
// instead of walking into it, and its planning time is part of the decision time.
TEST_F(ReselectionTest, JpsControllerWalksAroundTheWall) {
  std::unique_ptr<EtpNavAgent> jps_agent, straight_agent;
  EtpNavConfig c = Config(SafeVlnMode::kOff);
  const EpisodeRun straight = Run(c, &straight_agent);
  c.low_level = LowLevelController::kJps;
  const EpisodeRun jps = Run(c, &jps_agent);
  EXPECT_EQ(jps.stats["controller"], "jps");
  EXPECT_TRUE(jps.stopped);
  EXPECT_LT((jps.positions.back() - episode_.goals[0].position).norm(), 1.5f);
  EXPECT_LT(jps.collisions, straight.collisions);
  EXPECT_GT(jps.stats["decision_ms_median"].get<double>(),
            straight.stats["decision_ms_median"].get<double>());
}

TEST(LowLevelController, ParsesItsNames) {
  for (const char* s : {"straight", "jps"}) {
    ASSERT_TRUE(ParseLowLevelController(s));
    EXPECT_STREQ(LowLevelControllerName(*ParseLowLevelController(s)), s);
  }
  EXPECT_FALSE(ParseLowLevelController("astar"));
}

class DynamicTest : public ::testing::Test {
 protected:
  DynamicTest() : room_(Room(-4, -4, 4, 4)) {
    sim_ = std::make_unique<Simulator>(room_, NavMesh::Build(room_));
    start_ = *sim_->navmesh().Snap(Vec3f(0, 0, 2));
    a_ = *sim_->navmesh().Snap(Vec3f(0, 0, -1));
    episode_ = PointGoalEpisode(start_, 0.0f, *sim_->navmesh().Snap(Vec3f(0, 0, -3.5f)));
  }
  std::unique_ptr<EtpNavAgent> Agent(DynamicMode mode) {
    EtpNavConfig c = Config(SafeVlnMode::kOff);
    c.dynamic.enabled = true;
    c.dynamic.probability = 1.0;
    c.dynamic.mode = mode;
    return std::make_unique<EtpNavAgent>(
        c, std::make_unique<TeacherPlanner>(),
        std::make_unique<ScriptedPredictor>(sim_.get(), std::vector<Vec3f>{a_}));
  }
  float DepthAhead() {
    const Panorama p = sim_->ObserveAt({start_, QuatFromYaw(0)});
    const ImageF& v = p.depth[0];
    return v.at(v.width / 2, v.height / 2);
  }
  Mesh room_;
  std::unique_ptr<Simulator> sim_;
  Vec3f start_, a_;
  Episode episode_;
};

TEST_F(DynamicTest, PhysicalObstacleAppearsAfterSelectionAndIsGoneAfterReset) {
  auto agent = Agent(DynamicMode::kPhysical);
  sim_->Reset(start_, QuatFromYaw(0));
  agent->Reset(*sim_, {&episode_, 3});
  const float free_depth = DepthAhead();
  EXPECT_NEAR(free_depth, 0.6f, 0.01f);  // the far wall 6 m ahead
  EXPECT_TRUE(sim_->navmesh().IsNavigable(a_));
  agent->Act(*sim_);  // first decision selects the waypoint A
  ASSERT_EQ(agent->dynamic().events().size(), 1u);
  EXPECT_FALSE(sim_->navmesh().IsNavigable(a_));
  // The person-sized cylinder (r 0.25) stands 3 m ahead: its front at 2.75 m.
  EXPECT_NEAR(DepthAhead(), 0.275f, 0.01f);
  sim_->Reset(start_, QuatFromYaw(0));
  agent->Reset(*sim_, {&episode_, 3});
  EXPECT_TRUE(agent->dynamic().events().empty());
  EXPECT_TRUE(sim_->navmesh().IsNavigable(a_));
  EXPECT_NEAR(DepthAhead(), free_depth, 1e-4f);
}

TEST_F(DynamicTest, PhysicalEventCausesCollisionsAndIsCounted) {
  auto agent = Agent(DynamicMode::kPhysical);
  const EpisodeRun r = RunEpisode(*sim_, *agent, episode_, 3);
  EXPECT_GE(r.stats["dynamic_events"].get<int>(), 1);
  EXPECT_GE(r.collisions, 1);
  ASSERT_TRUE(r.stats.contains("dynamic_route_increase_m"));
  EXPECT_EQ(r.stats["dynamic_route_increase_m"].size(), r.stats["dynamic_events"].get<size_t>());
}

TEST_F(DynamicTest, LogicalEventOnlyMarksTheWaypoint) {
  auto agent = Agent(DynamicMode::kLogical);
  sim_->Reset(start_, QuatFromYaw(0));
  agent->Reset(*sim_, {&episode_, 3});
  agent->Act(*sim_);
  ASSERT_GE(agent->dynamic().events().size(), 1u);
  EXPECT_EQ(agent->dynamic().events()[0].obstacle_id, -1);
  EXPECT_TRUE(sim_->navmesh().IsNavigable(a_));  // no geometry
  const DecisionRecord& d = agent->decisions().front();
  ASSERT_FALSE(d.targets.empty());
  EXPECT_EQ(d.blocked, std::vector<int>{d.targets[0]});  // told the move failed
  EXPECT_TRUE(agent->graph().node(d.targets[0]).blocked);
  EXPECT_FALSE(agent->EpisodeStats().contains("dynamic_route_increase_m"));
}

// Re-selection rule 5: a person appears on the first ghost A, straight ahead, when the agent
// selects it; the agent ends that leg beside the person (A counts as reached, as in ETPNav).
// The ghost F near the goal, proposed only from within 3 m of it, lies behind the person, so
// the leg to F runs into it.
class DetourTest : public DynamicTest {
 protected:
  EpisodeRun Run(float beyond_m, std::unique_ptr<EtpNavAgent>* keep) {
    EtpNavConfig c = Config(SafeVlnMode::kReselect);
    c.dynamic.enabled = true;
    c.dynamic.probability = 1.0;
    c.reselection.detour_beyond_m = beyond_m;
    const Vec3f a = *sim_->navmesh().Snap(Vec3f(0, 0, -0.5f));
    const Vec3f f = *sim_->navmesh().Snap(Vec3f(0, 0, -2.5f));
    goal_ = *sim_->navmesh().Snap(Vec3f(0, 0, -3.0f));
    ep_ = PointGoalEpisode(start_, 0.0f, goal_);
    *keep = std::make_unique<EtpNavAgent>(
        c, std::make_unique<TeacherPlanner>(),
        std::make_unique<ScriptedPredictor>(sim_.get(), std::vector<Vec3f>{a, f}));
    return RunEpisode(*sim_, **keep, ep_, 3);
  }
  static int Blocked(const EtpNavAgent& agent) {
    int n = 0;
    for (const DecisionRecord& d : agent.decisions()) n += static_cast<int>(d.blocked.size());
    return n;
  }
  Vec3f goal_;
  Episode ep_;
};

TEST_F(DetourTest, AStallAtThePersonDetoursPastItAndCarriesOnAsPlanned) {
  std::unique_ptr<EtpNavAgent> agent;
  const EpisodeRun r = Run(0.5f, &agent);
  ASSERT_GE(agent->dynamic().events().size(), 1u);
  const Vec3f person = agent->dynamic().events()[0].position;
  EXPECT_EQ(r.stats["stalls"].get<int>(), 1);
  EXPECT_EQ(r.stats["detours"].get<int>(), 1);
  EXPECT_EQ(r.stats["detours_reached"].get<int>(), 1);
  // The detour replaced the stall's block and re-selection.
  EXPECT_EQ(Blocked(*agent), 0);
  EXPECT_EQ(r.stats["reselections"].get<int>(), 0);
  // The agent got past the person and stopped at the goal.
  bool past = false;
  for (const Vec3f& p : r.positions) past = past || p.z() < person.z() - 0.3f;
  EXPECT_TRUE(past);
  EXPECT_TRUE(r.stopped);
  EXPECT_LT(PlanarDistance(r.positions.back(), goal_), 0.6f);
  std::printf("detour: %d steps, %d collisions, final distance %.2f m\n", r.steps, r.collisions,
              PlanarDistance(r.positions.back(), goal_));

  // Rule 5 off: the stall blocks F from that front, and the agent re-plans beside the person.
  std::unique_ptr<EtpNavAgent> plain;
  const EpisodeRun n = Run(0.0f, &plain);
  EXPECT_FALSE(n.stats.contains("detours"));  // only reported with rule 5 on
  EXPECT_GE(n.stats["stalls"].get<int>(), 1);
  EXPECT_GE(Blocked(*plain), 1);
  // The detour ends nearer the goal, with fewer collisions.
  EXPECT_LT(PlanarDistance(r.positions.back(), goal_), PlanarDistance(n.positions.back(), goal_));
  EXPECT_LT(r.collisions, n.collisions);
  std::printf("no detour: %d steps, %d collisions, final distance %.2f m\n", n.steps, n.collisions,
              PlanarDistance(n.positions.back(), goal_));
}

TEST(ReselectionConfig, RejectsBadDetourSettings) {
  auto valid = [](float beyond_m, float radius_m, int actions) {
    ReselectionConfig c;
    c.detour_beyond_m = beyond_m;
    c.detour_radius_m = radius_m;
    c.detour_max_actions = actions;
    try {
      c.Validate();
      return true;
    } catch (const ConfigError&) {
      return false;
    }
  };
  EXPECT_TRUE(valid(0.0f, 0.5f, 40));  // off
  EXPECT_TRUE(valid(0.5f, 0.5f, 40));
  EXPECT_TRUE(valid(3.0f, 0.25f, 1));
  EXPECT_FALSE(valid(-0.1f, 0.5f, 40));
  EXPECT_FALSE(valid(3.5f, 0.5f, 40));   // off the JPS grid
  EXPECT_FALSE(valid(0.25f, 0.5f, 40));  // the point would count as reached at once
  EXPECT_FALSE(valid(0.5f, 0.0f, 40));
  EXPECT_FALSE(valid(0.5f, 0.5f, 0));
}

DynamicObstacleConfig FiringAtEverySelection() {
  DynamicObstacleConfig c;
  c.enabled = true;
  c.probability = 1.0;
  return c;
}

TEST(DynamicObstacleInjector, NeverBlocksNearTheGoal) {
  const Mesh room = Room(-4, -4, 4, 4);
  Simulator sim(room, NavMesh::Build(room));
  DynamicObstacleConfig c = FiringAtEverySelection();
  DynamicObstacleInjector inj(c);
  inj.Reset(sim);
  Rng rng(1);
  const Vec3f wp = *sim.navmesh().Snap(Vec3f(0, 0, 0));
  EXPECT_FALSE(inj.OnSelect(sim, rng, wp, Vec3f(0, 0, 3), wp + Vec3f(0.9f, 0, 0)));
  EXPECT_TRUE(inj.OnSelect(sim, rng, wp, Vec3f(0, 0, 3), wp + Vec3f(1.1f, 0, 0)));
  EXPECT_FALSE(sim.navmesh().IsNavigable(wp));
  inj.Reset(sim);
  EXPECT_TRUE(sim.navmesh().IsNavigable(wp));
}

// Two 3 x 3 m rooms joined by a 0.6 m door in the wall at z = 0 (door x in [-0.3, 0.3]).
Mesh TwoRoomsWithDoor() {
  Mesh m = Room(-1.5f, -3.0f, 1.5f, 3.0f);
  AddSolid(&m, Aabb::Of(-1.5f, 0, -0.05f, -0.3f, 2.5f, 0.05f), "wall");
  AddSolid(&m, Aabb::Of(0.3f, 0, -0.05f, 1.5f, 2.5f, 0.05f), "wall");
  return m;
}

TEST(DynamicObstacleInjector, NeverCutsTheAgentOffFromTheGoal) {
  const Mesh house = TwoRoomsWithDoor();
  Simulator sim(house, NavMesh::Build(house));
  const Vec3f agent = *sim.navmesh().Snap(Vec3f(0, 0, 2.0f));
  const Vec3f goal = *sim.navmesh().Snap(Vec3f(0, 0, -2.5f));
  const Vec3f door = *sim.navmesh().Snap(Vec3f(0, 0, 0.2f));
  const Vec3f open = *sim.navmesh().Snap(Vec3f(-0.8f, 0, 1.0f));
  ASSERT_TRUE(std::isfinite(sim.navmesh().GeodesicDistance(agent, goal)));
  DynamicObstacleConfig c = FiringAtEverySelection();
  for (bool keep : {true, false}) {
    c.keep_goal_reachable = keep;
    DynamicObstacleInjector inj(c);
    inj.Reset(sim);
    Rng rng(1);
    // A person in the doorway seals the goal room: with the guard the event does not fire and
    // nothing is left in the scene.
    EXPECT_EQ(inj.OnSelect(sim, rng, door, agent, goal).has_value(), !keep);
    EXPECT_EQ(inj.unreachable_skips(), keep ? 1 : 0);
    EXPECT_EQ(std::isfinite(sim.navmesh().GeodesicDistance(agent, goal)), keep);
    inj.Reset(sim);
    // In the open part of the room the goal stays reachable, so the event fires either way.
    EXPECT_TRUE(inj.OnSelect(sim, rng, open, agent, goal).has_value());
    EXPECT_FALSE(sim.navmesh().IsNavigable(open));
    EXPECT_TRUE(std::isfinite(sim.navmesh().GeodesicDistance(agent, goal)));
    inj.Reset(sim);
  }
}

// A person on the straight line from the agent to the goal in an open room, 0.6 m and 1.2 m
// from them, 1 m from the wall.
class PersonOnTheWay : public ::testing::Test {
 protected:
  PersonOnTheWay() : room_(Room(-4, -4, 4, 4)), sim_(room_, NavMesh::Build(room_)) {
    agent_ = *sim_.navmesh().Snap(Vec3f(3, 0, 0.6f));
    wp_ = *sim_.navmesh().Snap(Vec3f(3, 0, 0));
    goal_ = *sim_.navmesh().Snap(Vec3f(3, 0, -1.2f));
  }
  Mesh room_;
  Simulator sim_;
  Vec3f agent_, wp_, goal_;
};

// The route record of an event: the person lengthens the route by the tangent-arc-tangent
// detour around the disc that the navmesh erosion grows to r + agent radius (0.35 m; without
// the erosion the detour would be 0.105 m shorter); its clearance is its distance to the
// eroded wall.
TEST_F(PersonOnTheWay, RecordsWhatThePersonDidToTheRoute) {
  DynamicObstacleConfig c = FiringAtEverySelection();
  DynamicObstacleInjector inj(c);
  inj.Reset(sim_);
  Rng rng(1);
  const auto e = inj.OnSelect(sim_, rng, wp_, agent_, goal_);
  ASSERT_TRUE(e.has_value());
  const float r = c.radius_m + sim_.navmesh().settings().agent_radius;
  auto tangent_arc = [r](float d) { return std::sqrt(d * d - r * r) - r * std::acos(r / d); };
  const float detour = tangent_arc(0.6f) + tangent_arc(1.2f) + r * static_cast<float>(kPi);
  EXPECT_NEAR(e->route_before_m, 1.8f, 0.02f);
  EXPECT_NEAR(e->route_after_m, detour, 0.04f);  // the carved disc is a polygon
  EXPECT_NEAR(e->clearance_m, 4.0f - sim_.navmesh().settings().agent_radius - 3.0f, 0.06f);
  nlohmann::json stats;
  AddDynamicRouteStats(inj.events(), &stats);
  ASSERT_EQ(stats["dynamic_route_increase_m"].size(), 1u);
  EXPECT_FLOAT_EQ(stats["dynamic_route_increase_m"][0].get<float>(),
                  e->route_after_m - e->route_before_m);
  EXPECT_FLOAT_EQ(stats["dynamic_route_before_m"][0].get<float>(), e->route_before_m);
  EXPECT_FLOAT_EQ(stats["dynamic_clearance_m"][0].get<float>(), e->clearance_m);
}

// The route limit: the person lengthens the route by about 0.21 m (the test above), so a
// limit of 0.1 m takes it away and one of 0.5 m keeps it.
TEST_F(PersonOnTheWay, TakesAwayAPersonThatLengthensTheRouteBeyondTheLimit) {
  for (float limit : {0.1f, 0.5f}) {
    DynamicObstacleConfig c = FiringAtEverySelection();
    c.max_route_increase_m = limit;
    DynamicObstacleInjector inj(c);
    inj.Reset(sim_);
    Rng rng(1);
    const bool keep = limit > 0.3f;
    EXPECT_EQ(inj.OnSelect(sim_, rng, wp_, agent_, goal_).has_value(), keep) << limit;
    EXPECT_EQ(inj.long_route_skips(), keep ? 0 : 1);
    EXPECT_EQ(inj.unreachable_skips(), 0);
    EXPECT_EQ(sim_.navmesh().IsNavigable(wp_), !keep);  // nothing left behind when taken away
    inj.Reset(sim_);
    EXPECT_EQ(inj.long_route_skips(), 0);
  }
  DynamicObstacleConfig bad = FiringAtEverySelection();
  bad.max_route_increase_m = -1.0f;
  EXPECT_THROW(bad.Validate(), ConfigError);
}

TEST(DynamicObstacleInjector, RouteStatsMarkACutOffAndSkipLogicalEvents) {
  const Mesh house = TwoRoomsWithDoor();
  Simulator sim(house, NavMesh::Build(house));
  const Vec3f agent = *sim.navmesh().Snap(Vec3f(0, 0, 2.0f));
  const Vec3f goal = *sim.navmesh().Snap(Vec3f(0, 0, -2.5f));
  const Vec3f door = *sim.navmesh().Snap(Vec3f(0, 0, 0.2f));
  DynamicObstacleConfig c = FiringAtEverySelection();
  c.keep_goal_reachable = false;
  DynamicObstacleInjector physical(c);
  physical.Reset(sim);
  Rng rng(1);
  nlohmann::json none_yet = nlohmann::json::object();
  AddDynamicRouteStats(physical.events(), &none_yet);
  ASSERT_TRUE(none_yet.contains("dynamic_route_increase_m"));  // a physical run always has them
  EXPECT_TRUE(none_yet["dynamic_route_increase_m"].empty());
  ASSERT_TRUE(physical.OnSelect(sim, rng, door, agent, goal).has_value());
  nlohmann::json stats = nlohmann::json::object();
  AddDynamicRouteStats(physical.events(), &stats);
  ASSERT_EQ(stats["dynamic_route_increase_m"].size(), 1u);
  EXPECT_TRUE(stats["dynamic_route_increase_m"][0].is_null());  // sealed off: no route
  EXPECT_NEAR(stats["dynamic_route_before_m"][0].get<float>(), 4.5f, 0.05f);
  physical.Reset(sim);
  c.mode = DynamicMode::kLogical;
  DynamicObstacleInjector logical(c);
  ASSERT_TRUE(logical.OnSelect(sim, rng, door, agent, goal).has_value());
  nlohmann::json skipped = nlohmann::json::object();
  AddDynamicRouteStats(logical.events(), &skipped);
  EXPECT_TRUE(skipped["dynamic_route_before_m"].empty());
}

TEST(SafeVlnMode, ParsesItsNames) {
  for (const char* s : {"off", "mask", "reselect", "full"}) {
    ASSERT_TRUE(ParseSafeVlnMode(s));
    EXPECT_STREQ(SafeVlnModeName(*ParseSafeVlnMode(s)), s);
  }
  EXPECT_FALSE(ParseSafeVlnMode("on"));
  EXPECT_TRUE(MaskOn(SafeVlnMode::kFull) && ReselectOn(SafeVlnMode::kFull));
  EXPECT_FALSE(MaskOn(SafeVlnMode::kReselect) || ReselectOn(SafeVlnMode::kMask));
}

}  // namespace
}  // namespace safevln
