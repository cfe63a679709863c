// The plant side of a scenario: the wind model and the plant that owns the dynamics. The
// in-process runner and the plant process (windhover-plant) build it the same way, so both
// fly the same physics for the same flags.
#pragma once

#include <memory>

#include "sitl/plant.hpp"
#include "sitl/wind_profile.hpp"
#include "tools/lib/scenario/scenario.hpp"

namespace windhover::tools {

class PlantRig {
 public:
  explicit PlantRig(const Scenario& scenario);
  [[nodiscard]] sitl::Plant& plant() noexcept { return *plant_; }
  /// The paper's wind model, or null when the scenario has no wind.
  [[nodiscard]] const sitl::PaperWind* wind() const noexcept { return paper_wind_.get(); }

 private:
  std::unique_ptr<sitl::PaperWind> paper_wind_;
  sitl::CalmAir calm_;
  std::unique_ptr<sitl::Plant> plant_;
};

}  // namespace windhover::tools
