#include "tools/lib/runner/plant_rig.hpp"

#include <memory>

namespace windhover::tools {

PlantRig::PlantRig(const Scenario& sc) {
  sitl::PlantConfig pcfg;
  pcfg.airframe = sc.plant;
  pcfg.period_s = control::kTs_s;  // the plant advances one control period per command
  pcfg.payload = sc.payload;
  pcfg.sensor_noise = sc.sensor_noise;
  pcfg.sensor_noise.seed = sc.seed ^ 0x5E45'0125'0000'0000ULL;  // not the wind's sequence
  pcfg.sensors = sc.sensors;
  pcfg.sensors.seed = sc.seed ^ 0x5E45'0522'0000'0000ULL;  // the sensor models' own streams
  pcfg.sensor_faults = sitl::sensor_faults_of(sc.faults);  // injected by the sensor models
  sitl::WindModel* air = &calm_;
  if (sc.wind.profile != sitl::WindProfile::kNone) {
    sitl::WindParams wp = sc.wind;
    wp.seed = sc.seed;
    paper_wind_ = std::make_unique<sitl::PaperWind>(wp);
    air = paper_wind_.get();
  }
  plant_ = std::make_unique<sitl::Plant>(pcfg, *air);
}

}  // namespace windhover::tools
