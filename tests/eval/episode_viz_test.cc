#include "safevln/eval/episode_viz.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "safevln/core/apng.h"
#include "safevln/core/file_io.h"
#include "safevln/eval/episode_video.h"
#include "safevln/eval/safe_vln_demo.h"
#include "safevln/eval/step_recorder.h"
#include "safevln/render/ray_scene.h"
#include "safevln/scene/loader.h"
#include "walled_room.h"

namespace safevln {
namespace {

bool Is(const ImageU8& img, Point2 p, Rgb c) {
  const int x = static_cast<int>(p.x), y = static_cast<int>(p.y);
  return img.at(x, y, 0) == c.r && img.at(x, y, 1) == c.g && img.at(x, y, 2) == c.b;
}

const Rgb kMagenta{200, 0, 200}, kPurple{130, 0, 200};

class EpisodeFigure : public ::testing::Test {
 protected:
  EpisodeFigure()
      : room_(test_support::WalledRoom(0, 0, 6, 4)), nav_(NavMesh::Build(room_)), scene_(room_) {
    episode_.episode_id = 7;
    episode_.start_position = Vec3f(1, 0, 2);
    episode_.goals = {{Vec3f(5, 0, 2), 3.0f}};
    episode_.reference_path = {Vec3f(1, 0, 2), Vec3f(5, 0, 2)};
    result_.trace.positions = {Vec3f(1, 0, 2), Vec3f(1.25f, 0, 2), Vec3f(1.5f, 0, 2),
                               Vec3f(1.5f, 0, 2.5f)};
    result_.trace.collided = {false, true, false};
    result_.trace.obstacles = {NavObstacle::Cylinder(Vec3f(3, 0, 1), 0.25f, 1.7f)};
    result_.metrics.collisions = 1;
    result_.metrics.steps = 3;
  }

  Canvas Draw(const EpisodeFigureOptions& o, EpisodeFigureLayout* layout,
              std::vector<int> reselections = {2}) {
    const EpisodeDrawing d{&episode_, &result_, reselections};
    return DrawEpisodeFigure(scene_, nav_, room_, NavGraph(), d, o, layout);
  }

  Point2 At(const EpisodeFigureLayout& l, const Vec3f& p) const {
    const float x0 = room_.Bounds().min.x(), z0 = room_.Bounds().min.z();
    return {l.map_x + (p.x() - x0) / l.metres_per_pixel,
            l.map_y + (p.z() - z0) / l.metres_per_pixel};
  }

  Mesh room_;
  NavMesh nav_;
  RayScene scene_;
  Episode episode_;
  EpisodeResult result_;
};

TEST_F(EpisodeFigure, WidthIsTheRequestedOne) {
  for (int w : {400, 1000, 1600}) {
    EpisodeFigureOptions o;
    o.width_px = w;
    EXPECT_EQ(Draw(o, nullptr).raster().width, w);
  }
}

TEST_F(EpisodeFigure, DynamicObstaclesAreDrawnToScaleWhereTheyStand) {
  EpisodeFigureLayout l;
  const Canvas c = Draw(EpisodeFigureOptions(), &l);
  EXPECT_TRUE(Is(c.raster(), At(l, Vec3f(3, 0, 1)), kMagenta));
  EXPECT_TRUE(Is(c.raster(), At(l, Vec3f(3.2f, 0, 1)), kMagenta));    // inside the 0.25 m radius
  EXPECT_FALSE(Is(c.raster(), At(l, Vec3f(3.35f, 0, 1)), kMagenta));  // outside it
  result_.trace.obstacles.clear();
  const Canvas none = Draw(EpisodeFigureOptions(), &l);
  EXPECT_FALSE(Is(none.raster(), At(l, Vec3f(3, 0, 1)), kMagenta));
}

TEST_F(EpisodeFigure, ReselectionIsMarkedAtThePoseItStartedFrom) {
  EpisodeFigureLayout l;
  const Canvas with = Draw(EpisodeFigureOptions(), &l);
  EXPECT_TRUE(Is(with.raster(), At(l, Vec3f(1.5f, 0, 2)), kPurple));
  const Canvas without = Draw(EpisodeFigureOptions(), &l, {});
  EXPECT_FALSE(Is(without.raster(), At(l, Vec3f(1.5f, 0, 2)), kPurple));
}

TEST(ScaleBarChoice, RoundLengthNearTheTarget) {
  const ScaleBar a = ChooseScaleBar(0.01, 200);  // 2 m wanted
  EXPECT_DOUBLE_EQ(a.metres, 2.0);
  EXPECT_DOUBLE_EQ(a.pixels, 200.0);
  const ScaleBar b = ChooseScaleBar(0.04, 100);  // 4 m wanted: 5 m is closer in ratio
  EXPECT_DOUBLE_EQ(b.metres, 5.0);
  EXPECT_DOUBLE_EQ(b.pixels, 125.0);
}

TEST_F(EpisodeFigure, ScaleBarIsMetresTimesPixelsPerMetreLong) {
  EpisodeFigureLayout l;
  const Canvas c = Draw(EpisodeFigureOptions(), &l);
  EXPECT_NEAR(l.scale_bar.pixels, l.scale_bar.metres / l.metres_per_pixel, 1e-6);
  // The bar's middle row: black from its left end for `pixels` pixels (end ticks included).
  const int y = l.scale_bar_y + 1;
  int run = 0;
  while (Is(c.raster(), {l.scale_bar_x + run + 0.5, y + 0.5}, {0, 0, 0})) ++run;
  EXPECT_NEAR(run, l.scale_bar.pixels, 1.0);
}

TEST_F(EpisodeFigure, SvgHasTitleNumbersAndEveryLegendEntry) {
  EpisodeFigureOptions o;
  o.run_label = "etpnav, safe-vln full";
  const std::string svg = Draw(o, nullptr).Svg(o.dpi);
  for (const char* s :
       {"Episode 7 - etpnav, safe-vln full", "1 collision in 3 steps", ">start<", ">goal<",
        ">success radius (3 m)<", ">reference path<", ">trajectory<", ">colliding step (1)<",
        ">re-selection (1)<", ">dynamic obstacle (1, to scale)<", ">end point<", " m</text>"}) {
    EXPECT_NE(svg.find(s), std::string::npos) << s;
  }
}

TEST(StepRecordingTest, ReselectionStepsAreWhereTheCountGrows) {
  StepRecording r;
  for (int n : {0, 0, 1, 1, 3, 3}) r.steps.push_back({AgentState(), n, ImageU8()});
  EXPECT_EQ(r.ReselectionSteps(), (std::vector<int>{2, 4}));
}

EpisodeResult Result(int id, double success, double collision_rate, double collisions = 0) {
  EpisodeResult r;
  r.episode_id = id;
  r.metrics.success = success;
  r.metrics.collision_rate = collision_rate;
  r.metrics.collisions = collisions;
  return r;
}

TEST(DemoPictures, LargestReductionThenGainedThenLost) {
  RunResult off, full;
  off.episodes = {Result(1, 0, 0.5), Result(2, 1, 0.2), Result(3, 0, 0.1), Result(4, 1, 0.3)};
  full.episodes = {Result(1, 0, 0.1), Result(2, 0, 0.2), Result(3, 1, 0.1), Result(4, 1, 0.1)};
  const std::vector<PicturedEpisode> p = ChooseDemoEpisodes(off, full, 4);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].episode_id, 1);  // N-C 50% -> 10%
  EXPECT_EQ(p[1].episode_id, 3);  // success gained
  EXPECT_EQ(p[2].episode_id, 2);  // success lost
  EXPECT_EQ(p[3].episode_id, 4);  // the next N-C reduction
  EXPECT_EQ(p[0].why, "largest N-C reduction (N-C 50.0% -> 10.0%, success 0 -> 0)");
  EXPECT_NE(p[1].why.find("success gained"), std::string::npos);
  EXPECT_NE(p[2].why.find("success lost"), std::string::npos);
  EXPECT_EQ(p[3].why, "next largest N-C reduction (N-C 30.0% -> 10.0%, success 1 -> 1)");
  EXPECT_EQ(ChooseDemoEpisodes(off, full, 1).size(), 1u);
  // Equal runs: nothing is called a reduction.
  const std::vector<PicturedEpisode> same = ChooseDemoEpisodes(off, off, 2);
  ASSERT_EQ(same.size(), 2u);
  EXPECT_EQ(same[0].why.rfind("no N-C reduction left", 0), 0u) << same[0].why;
}

TEST(VideoChoice, MostCollidingFirstTiesByLowerId) {
  RunResult run;
  run.episodes = {Result(1, 0, 0, 2), Result(2, 0, 0, 5), Result(3, 0, 0, 2)};
  EXPECT_EQ(MostCollidingEpisodes(run, 2), (std::vector<int>{2, 1}));
}

// One episode in a room saved as a scene file, run by the oracle.
class RoomEpisode : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/episode_viz_test";
    MakeDirs(dir_);
    SavePly(test_support::WalledRoom(0, 0, 6, 4), dir_ + "/room.ply");
    Episode e;
    e.episode_id = 5;
    e.scene_id = "room.ply";
    e.start_position = Vec3f(1, 0, 2);
    e.goals = {{Vec3f(4.5f, 0, 2.5f), 3.0f}};
    e.reference_path = {e.start_position, e.goals[0].position};
    file_.episodes = {e};
    scenes_.scenes_dir = dir_;
    oracle_ = [] { return MakeBaselineAgent("oracle"); };
  }
  std::string dir_;
  EpisodeFile file_;
  SceneResolver scenes_;
  AgentFactory oracle_;
};

TEST_F(RoomEpisode, RecordingChangesNothingTheAgentDoes) {
  RunConfig cfg;
  cfg.progress = false;
  const EpisodeResult plain =
      RunSingleEpisode(file_, file_.episodes[0], nullptr, scenes_, oracle_, cfg);
  auto rec = std::make_shared<StepRecording>();
  const EpisodeResult recorded = RunSingleEpisode(file_, file_.episodes[0], nullptr, scenes_,
                                                  RecordingFactory(oracle_, rec, {64, 48}), cfg);
  EXPECT_EQ(plain.trace.positions, recorded.trace.positions);
  ASSERT_EQ(rec->steps.size(), plain.trace.collided.size());
  for (size_t i = 0; i < rec->steps.size(); ++i) {
    EXPECT_EQ(rec->steps[i].state.position, plain.trace.positions[i]);
    EXPECT_EQ(rec->steps[i].rgb.width, 64);
    EXPECT_EQ(rec->steps[i].rgb.height, 48);
  }
}

TEST_F(RoomEpisode, VideoHasOneFramePerActionPlusTheHeldEnd) {
  EpisodeVideoOptions o;
  o.view_px = 96;
  o.frame_delay_ms = 250;
  RunConfig cfg;
  int frames = 0;
  const std::string path = dir_ + "/video.png";
  const EpisodeResult r =
      WriteEpisodeVideo(file_, 5, nullptr, scenes_, oracle_, cfg, o, path, &frames);
  const int actions = static_cast<int>(r.trace.collided.size());
  ASSERT_GT(actions, 5);
  EXPECT_EQ(frames, actions + 1000 / 250);
  const ApngInfo info = ReadApngInfo(ReadFileBytes(path), path);
  EXPECT_EQ(info.declared_frames, frames);
  EXPECT_EQ(static_cast<int>(info.frames.size()), frames);
  EXPECT_EQ(info.frames[0].width, info.width);
  EXPECT_EQ(info.frames[0].delay_num, 250);
  // Status line, then the 96 x 72 view (with its 3-line key below) beside the map, which fits a
  // box 96 px high and 144 px wide: the 6.4 x 4.4 m room at 1.001 x 4.4 / 96 m/px is 140 x 96.
  EXPECT_EQ(info.width, 96 + 8 + 140);
  EXPECT_EQ(info.height, 30 + 72 + 6 + 3 * 12);
  // Fewer frames when asked: every k-th action.
  o.max_frames = 4;
  WriteEpisodeVideo(file_, 5, nullptr, scenes_, oracle_, cfg, o, path, &frames);
  EXPECT_LE(frames, 4 + 1000 / 250);
}

}  // namespace
}  // namespace safevln
