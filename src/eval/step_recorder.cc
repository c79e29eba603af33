#include "safevln/eval/step_recorder.h"

#include "safevln/render/render.h"

namespace safevln {
namespace {

class RecordingAgent : public NavigationAgent {
 public:
  RecordingAgent(std::unique_ptr<NavigationAgent> inner, std::shared_ptr<StepRecording> recording,
                 const FirstPersonCamera& camera)
      : inner_(std::move(inner)), recording_(std::move(recording)), camera_(camera) {}

  void Reset(Simulator& sim, const EpisodeContext& context) override {
    recording_->steps.clear();
    inner_->Reset(sim, context);
  }

  Action Act(Simulator& sim) override {
    RecordedStep step;
    step.state = sim.state();
    if (camera_.width > 0) step.rgb = Render(sim);
    const Action a = inner_->Act(sim);
    const nlohmann::json stats = inner_->EpisodeStats();
    if (stats.contains("reselections") && stats["reselections"].is_number()) {
      step.reselections = stats["reselections"].get<int>();
    }
    recording_->steps.push_back(std::move(step));
    return a;
  }

  nlohmann::json EpisodeStats() const override { return inner_->EpisodeStats(); }

 private:
  ImageU8 Render(const Simulator& sim) const {
    PinholeCamera cam;
    cam.width = camera_.width;
    cam.height = camera_.height;
    cam.hfov_rad = static_cast<float>(camera_.hfov_deg * kPi / 180.0);
    cam.position = sim.state().position + Vec3f(0, camera_.height_m, 0);
    cam.yaw_rad = sim.state().Yaw();
    RenderConfig cfg;
    cfg.num_threads = 1;
    return RenderView(sim.ray_scene(), cam, kModalityRgb, cfg).rgb;
  }

  std::unique_ptr<NavigationAgent> inner_;
  std::shared_ptr<StepRecording> recording_;
  FirstPersonCamera camera_;
};

}  // namespace

std::vector<int> StepRecording::ReselectionSteps() const {
  std::vector<int> out;
  int before = 0;
  for (size_t i = 0; i < steps.size(); ++i) {
    if (steps[i].reselections > before) out.push_back(static_cast<int>(i));
    before = steps[i].reselections;
  }
  return out;
}

AgentFactory RecordingFactory(const AgentFactory& inner, std::shared_ptr<StepRecording> recording,
                              const FirstPersonCamera& camera) {
  return [inner, recording, camera]() -> std::unique_ptr<NavigationAgent> {
    return std::make_unique<RecordingAgent>(inner(), recording, camera);
  };
}

}  // namespace safevln
