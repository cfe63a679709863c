// Scenario files: the paper's experiments and the shipped examples read back as the built-in
// scenarios they describe; every file of the corpus of bad files is refused with an error that
// names the file, the line and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tools/lib/campaign/campaign.hpp"
#include "tools/lib/cli/sensor_gate.hpp"
#include "tools/lib/runner/plant_rig.hpp"
#include "tools/lib/scenario/scenario_file.hpp"

namespace {

using namespace windhover;
using tools::ScenarioFileError;

const std::string kBad = std::string(WINDHOVER_SOURCE_DIR) + "/tests/tools/scenario_files/bad/";
const std::string kScenarios = std::string(WINDHOVER_SOURCE_DIR) + "/tools/scenarios/";

struct BadFile {
  const char* file;
  const char* where;  ///< "LINE:COLUMN: KEY" or "LINE:" for malformed TOML
  const char* what;   ///< a word of the message
};

class BadScenarioFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadScenarioFile, IsRefusedNamingFileLineAndKey) {
  const BadFile b = GetParam();
  const std::string path = kBad + b.file;
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  try {
    (void)tools::load_scenario_file(path);
    FAIL() << b.file << " was accepted";
  } catch (const ScenarioFileError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ":" + b.where, 0), 0u) << msg;
    EXPECT_NE(msg.find(b.what), std::string::npos) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, BadScenarioFile,
    ::testing::Values(BadFile{"unknown-key-root.toml", "3:1: durration_s", "unknown key"},
                      BadFile{"unknown-key-table.toml", "5:1: payload.onset", "unknown key in [payload]"},
                      BadFile{"unknown-key-waypoint.toml", "7:42: trajectory.waypoints[1].speed", "unknown key"},
                      BadFile{"unknown-table.toml", "3:2: vehicel", "unknown key"},
                      BadFile{"wrong-type-number.toml", "4:11: vehicle.mass_kg", "expected a number, got a string"},
                      BadFile{"wrong-type-string.toml", "4:11: wind.profile", "expected a string, got an integer"},
                      BadFile{"wrong-type-table.toml", "2:11: payload", "expected a table, got a string"},
                      BadFile{"wrong-type-vector.toml", "6:24: trajectory.waypoints[0].pos_m", "expected 3 numbers, got 2"},
                      BadFile{"wrong-type-bool.toml", "5:9: wind.noise", "expected true or false"},
                      BadFile{"out-of-range-mass.toml", "4:11: vehicle.mass_kg", "out of range: -0.5"},
                      BadFile{"out-of-range-duration.toml", "2:14: duration_s", "out of range"},
                      BadFile{"out-of-range-gain.toml", "4:6: gains.z.kp", "out of range"},
                      BadFile{"out-of-range-seeds.toml", "4:9: campaign.seeds", "out of range"},
                      BadFile{"bad-enum.toml", "4:8: trajectory.kind", "unknown value \"figure-eight\""},
                      BadFile{"missing-version.toml", "1:1: windhover_scenario", "required key missing"},
                      BadFile{"missing-kind.toml", "3:1: trajectory.kind", "required key missing in [trajectory]"},
                      BadFile{"missing-waypoint-time.toml", "7:3: trajectory.waypoints[1].t_s", "required key missing"},
                      BadFile{"missing-gusts.toml", "3:1: wind.gusts", "required key missing"},
                      BadFile{"unsupported-version.toml", "1:22: windhover_scenario", "not supported"},
                      BadFile{"waypoint-time-order.toml", "8:11: trajectory.waypoints[2].t_s", "must increase"},
                      BadFile{"malformed-unclosed.toml", "3:", "malformed TOML"},
                      BadFile{"malformed-duplicate.toml", "3:", "malformed TOML"},
                      BadFile{"malformed-value.toml", "2:", "malformed TOML"},
                      BadFile{"plant-scale-and-absolute.toml", "4:14: plant.mass_scale", "not both"},
                      BadFile{"packing-without-units.toml", "5:21: estimator.batch_tick_budget", "needs batch_rows"},
                      BadFile{"bad-fault-spec.toml", "2:28: faults[1]", "probability '1.5' is not a number in [0, 1]"},
                      BadFile{"wrong-type-fault.toml", "3:26: faults[1]", "expected a fault SPEC string, got an integer"}),
    [](const auto& param_info) {
      std::string n = param_info.param.file;
      n = n.substr(0, n.size() - 5);
      for (char& c : n) c = (c == '-') ? '_' : c;
      return n;
    });

TEST(ScenarioFile, ThePlantIsTheBelievedVehicleUnlessPlantSaysOtherwise) {
  const auto same = tools::parse_scenario_text(R"(windhover_scenario = 1
esc = "forward-only"
[vehicle]
mass_kg = 1.2
thrust_coeff_Ns2 = 5.5e-5
omega_max_radps = 900
)", "same.toml").scenario;
  EXPECT_EQ(same.plant.mass_kg, 1.2);
  EXPECT_EQ(same.plant.thrust_coeff_Ns2, 5.5e-5);
  EXPECT_EQ(same.plant.arm_m, same.vehicle.arm_m);
  EXPECT_EQ(same.plant.esc.full_scale_radps, 900.0);
  EXPECT_FALSE(same.plant.esc.reversible);

  const auto differs = tools::parse_scenario_text(R"(windhover_scenario = 1
[vehicle]
mass_kg = 1.0
ixx_kgm2 = 0.01
[plant]
mass_scale = 1.25
inertia_scale = 2
drag_coeff_Nms2 = 1e-6
[estimator]
mass_handover = true
)", "differs.toml").scenario;
  EXPECT_EQ(differs.vehicle.mass_kg, 1.0);  // the firmware's belief is untouched
  EXPECT_EQ(differs.plant.mass_kg, 1.25);
  EXPECT_EQ(differs.plant.ixx_kgm2, 0.02);
  EXPECT_EQ(differs.plant.drag_coeff_Nms2, 1e-6);
  EXPECT_EQ(differs.plant.thrust_coeff_Ns2, differs.vehicle.thrust_coeff_Ns2);
  EXPECT_TRUE(differs.estimator_settings.mass_handover);
  EXPECT_TRUE(tools::flight_config(differs).mass_handover);
}

// [estimator] bootstrap and mass_handover (issue 23): unset, the defaults (rls, on); a file may
// pin the paper's rule; a name the registry does not hold is refused, naming the key.
TEST(ScenarioFile, EstimatorBootstrapAndHandOver) {
  const auto unset = tools::parse_scenario_text("windhover_scenario = 1\n", "unset.toml").scenario;
  EXPECT_EQ(tools::flight_config(unset).estimators.bootstrap, estimation::Bootstrap::kRls);
  EXPECT_TRUE(tools::flight_config(unset).mass_handover);
  const auto paper = tools::parse_scenario_text(R"(windhover_scenario = 1
[estimator]
mode = "neuro"
bootstrap = "none"
mass_handover = false
)", "paper.toml").scenario;
  EXPECT_EQ(tools::flight_config(paper).estimators.bootstrap, estimation::Bootstrap::kNone);
  EXPECT_FALSE(tools::flight_config(paper).mass_handover);
  const auto dob = tools::parse_scenario_text("windhover_scenario = 1\n[estimator]\nbootstrap = \"dob\"\n",
                                              "dob.toml").scenario;
  EXPECT_EQ(dob.estimator_settings.bootstrap, estimation::Bootstrap::kDob);
  try {
    (void)tools::parse_scenario_text("windhover_scenario = 1\n[estimator]\nbootstrap = \"oracle\"\n", "bad.toml");
    ADD_FAILURE() << "an unknown bootstrap was accepted";
  } catch (const tools::ScenarioFileError& e) {
    EXPECT_NE(std::string(e.what()).find("bootstrap"), std::string::npos) << e.what();
  }
}

// The offline training's cut and packing (docs/timing.md) reach the bank; unset, the default
// schedule (period) is flown.
TEST(ScenarioFile, TimingFilesSetTheTrainingSchedule) {
  const tools::ScenarioFile f = tools::load_scenario_file(kScenarios + "timing/payload-step-packed.toml");
  const estimation::BankConfig b = tools::flight_config(f.scenario).estimators;
  EXPECT_EQ(b.batch_schedule.accumulate_rows, 4);
  EXPECT_EQ(b.batch_schedule.trial_rows, 10);
  EXPECT_EQ(b.batch_schedule.factor_macs, 10000);
  EXPECT_EQ(b.batch_schedule.tick_budget, 460000);
  EXPECT_EQ(b.online_trials_per_tick, 9);
  const tools::ScenarioFile fine = tools::load_scenario_file(kScenarios + "timing/payload-step-fine.toml");
  EXPECT_EQ(tools::flight_config(fine.scenario).estimators.batch_units_per_tick, 1);
  EXPECT_EQ(tools::flight_config(fine.scenario).estimators.batch_schedule.tick_budget, 0);
  // The paper's files fly the default, the period schedule; the coarse one is a key away.
  const tools::ScenarioFile paper = tools::load_scenario_file(kScenarios + "paper/2-payload-step.toml");
  const estimation::BankConfig d = tools::flight_config(paper.scenario).estimators;
  EXPECT_EQ(d.batch_schedule.accumulate_rows, 4);
  EXPECT_EQ(d.batch_schedule.trial_rows, 10);
  EXPECT_EQ(d.batch_schedule.factor_macs, 10000);
  EXPECT_EQ(d.batch_schedule.tick_budget, 2300000);
  EXPECT_EQ(d.online_trials_per_tick, 9);
  const tools::ScenarioFile coarse = tools::load_scenario_file(kScenarios + "timing/payload-step-coarse.toml");
  const estimation::BankConfig c = tools::flight_config(coarse.scenario).estimators;
  EXPECT_FALSE(c.batch_schedule.fine());
  EXPECT_EQ(c.batch_units_per_tick, 4);
  EXPECT_EQ(c.online_trials_per_tick, 0);
}

TEST(ScenarioFile, MissingFileIsAnError) {
  EXPECT_THROW((void)tools::load_scenario_file(kBad + "no-such-file.toml"), ScenarioFileError);
}

// The paper's files say what the code's defaults and the paper say.
TEST(ScenarioFile, PaperPayloadStepIsThePapersScenario) {
  const tools::ScenarioFile f = tools::load_scenario_file(kScenarios + "paper/2-payload-step.toml");
  EXPECT_EQ(f.name, "payload-step");
  EXPECT_EQ(f.scenario.payload.profile, sitl::PayloadProfile::kStep);
  EXPECT_EQ(f.scenario.wind.profile, sitl::WindProfile::kNone);
  EXPECT_DOUBLE_EQ(sitl::total_mass_kg(f.scenario.payload, 0.52, 5.0), 1.56);
  EXPECT_DOUBLE_EQ(sitl::total_mass_kg(f.scenario.payload, 0.52, 3.99), 0.52);
  EXPECT_EQ(f.campaign.trajectories.size(), 6u);
  EXPECT_EQ(f.campaign.estimators.size(), 5u);  // nominal, neuro, dob, rls, oracle
  EXPECT_EQ(f.campaign.seeds, 10u);
  EXPECT_EQ(f.campaign.paper, "payload-step");
  EXPECT_EQ(f.campaign.mse_table, "Table 3");
  EXPECT_EQ(f.scenario.duration_s, 15.0);
}

TEST(ScenarioFile, PaperGridHasFiveDisturbanceCases) {
  const auto& all = tools::paper_experiments();
  ASSERT_EQ(all.size(), 5u);
  EXPECT_EQ(all[0].name, "undisturbed");
  EXPECT_EQ(all[1].name, "payload-step");
  EXPECT_EQ(all[2].name, "payload-sine");
  EXPECT_EQ(all[3].name, "wind-step");
  EXPECT_EQ(all[4].name, "wind-sine");
  EXPECT_EQ(all[3].wind.profile, sitl::WindProfile::kStep);
  EXPECT_TRUE(all[3].wind.noise);
  EXPECT_DOUBLE_EQ(all[3].wind.snr_db, 10.0);
}

TEST(ScenarioFile, UserProfilesAndPathsAreRead) {
  const std::string text = R"(windhover_scenario = 1
duration_s = 12
seed = 7
esc = "forward-only"
[vehicle]
mass_kg = 1.2
[trajectory]
kind = "waypoints"
interpolation = "linear"
waypoints = [ { t_s = 0, pos_m = [0, 0, 20] }, { t_s = 4, pos_m = [2, 0, 20] } ]
[payload]
profile = "ramp"
onset_s = 2
ramp_s = 4
added_kg = 0.6
[wind]
profile = "gusts"
gusts = [ { start_s = 5, duration_s = 2, amplitude_mps = 8 } ]
[sensors]
pos_sigma_m = 0.01
[gains.x]
kp = 6
[estimator]
mode = "neuro"
mass_max_kg = 5
)";
  const tools::ScenarioFile f = tools::parse_scenario_text(text, "inline.toml");
  const tools::Scenario& sc = f.scenario;
  EXPECT_EQ(sc.duration_s, 12.0);
  EXPECT_EQ(sc.seed, 7u);
  EXPECT_FALSE(sc.vehicle.reversible_rotors);
  EXPECT_EQ(sc.vehicle.mass_kg, 1.2);
  EXPECT_EQ(sc.trajectory.kind, trajectory::Kind::kWaypoints);
  const auto mid = trajectory::reference_m(sc.trajectory, 2.0);
  EXPECT_DOUBLE_EQ(mid[0], 1.0);
  EXPECT_DOUBLE_EQ(sitl::total_mass_kg(sc.payload, 1.2, 4.0), 1.5);  // half way up the ramp
  EXPECT_DOUBLE_EQ(sitl::total_mass_kg(sc.payload, 1.2, 9.0), 1.8);
  EXPECT_EQ(sc.wind.profile, sitl::WindProfile::kGusts);
  EXPECT_EQ(sc.wind.gust_count, 1u);
  EXPECT_FALSE(sc.wind.noise);
  EXPECT_EQ(sc.sensor_noise.pos_m, 0.01);
  EXPECT_EQ(sc.gains.x.kp, 6.0);
  EXPECT_EQ(sc.estimator, estimation::Mode::kNeuro);
  EXPECT_EQ(sc.estimator_settings.mass_max_kg, 5.0);
}

// [[payload.breakpoints]] and [[wind.breakpoints]]: one reader for both (times strictly
// increasing, the value key required), read into the profiles' tables.
TEST(ScenarioFile, BreakpointsOfPayloadAndWindAreRead) {
  const tools::Scenario sc = tools::parse_scenario_text(R"(windhover_scenario = 1
[payload]
profile = "breakpoints"
breakpoints = [ { t_s = 1, added_kg = 0.2 }, { t_s = 3, added_kg = 0.6 } ]
[wind]
profile = "breakpoints"
breakpoints = [ { t_s = 0, v20_mps = 1 }, { t_s = 2, v20_mps = 4 }, { t_s = 5, v20_mps = -2 } ]
)", "bp.toml").scenario;
  ASSERT_EQ(sc.payload.breakpoint_count, 2u);
  EXPECT_EQ(sc.payload.breakpoints[1].t_s, 3.0);
  EXPECT_EQ(sc.payload.breakpoints[1].added_kg, 0.6);
  ASSERT_EQ(sc.wind.breakpoint_count, 3u);
  EXPECT_EQ(sc.wind.breakpoints[2].t_s, 5.0);
  EXPECT_EQ(sc.wind.breakpoints[2].v20_mps, -2.0);
  const struct {
    const char* body;
    const char* what;
  } bad[] = {
      {"[payload]\nprofile = \"breakpoints\"\nbreakpoints = [ { t_s = 2, added_kg = 1 }, { t_s = 2, added_kg = 2 } ]\n",
       "payload.breakpoints[1].t_s"},
      {"[wind]\nprofile = \"breakpoints\"\nbreakpoints = [ { t_s = 1 } ]\n", "wind.breakpoints[0].v20_mps"},
      {"[wind]\nprofile = \"breakpoints\"\nbreakpoints = [ { t_s = 1, v20_mps = 500 } ]\n", "out of range"},
  };
  for (const auto& b : bad) {
    try {
      (void)tools::parse_scenario_text(std::string("windhover_scenario = 1\n") + b.body, "bad.toml");
      ADD_FAILURE() << b.body << " was accepted";
    } catch (const ScenarioFileError& e) {
      EXPECT_NE(std::string(e.what()).find(b.what), std::string::npos) << e.what();
    }
  }
}

// faults: the fault-injection issue's specs, flown on the flight task's link (docs/faults.md).
TEST(ScenarioFile, FaultsAreReadAndFlown) {
  const std::string text = R"(windhover_scenario = 1
duration_s = 4
faults = ["burst@1-2", "sensor-bias:pos_z:0.5@0-0.5"]
)";
  const tools::Scenario sc = tools::parse_scenario_text(text, "inline.toml").scenario;
  ASSERT_EQ(sc.faults.size(), 2u);
  EXPECT_EQ(sitl::to_string(sc.faults[0]), "burst@1-2");
  EXPECT_EQ(sc.faults[1].kind, sitl::FaultKind::kSensorBias);
  const tools::RunResult r = tools::run_scenario(sc);
  // A second without sensor frames is beyond the sensor timeout: hold, for lost sensors.
  ASSERT_TRUE(r.failsafe.engaged());
  EXPECT_EQ(r.failsafe.transition(0).reason, safety::Reason::kSensorMissing);
  EXPECT_NEAR(static_cast<double>(r.failsafe.transition(0).tick) * 0.01, 1.25, 0.02);
  EXPECT_GT(r.faults.dropped, 0u);
  EXPECT_EQ(r.audit.out_of_range, 0u);
  // Without the faults the same file flies nominal throughout.
  tools::Scenario clean = sc;
  clean.faults.clear();
  EXPECT_FALSE(tools::run_scenario(clean).failsafe.engaged());
}

TEST(ScenarioFile, ShippedExamplesLoad) {
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(kScenarios + "examples")) {
    if (e.path().extension() != ".toml") continue;
    EXPECT_NO_THROW((void)tools::load_scenario_file(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GE(n, 1u);
}

// [sensors] profile and the overrides of its models (sitl/sensors/sensor_params.hpp).
TEST(ScenarioFile, SensorProfileAndOverrides) {
  const tools::Scenario none = tools::parse_scenario_text("windhover_scenario = 1\n", "none.toml").scenario;
  EXPECT_EQ(none.sensors.profile, sitl::SensorProfile::kIdeal);
  EXPECT_FALSE(none.sensors.any());

  const tools::Scenario sc = tools::parse_scenario_text(R"(windhover_scenario = 1
[sensors]
pos_sigma_m = 0.02
profile = "gnss"
[sensors.imu]
gyro_noise_density_radps_rthz = 8.727e-4
gyro_scale_error = [0.01, 0, -0.02]
[sensors.gnss]
rate_hz = 10
latency_s = 0.1
outages = [[5, 10], [12.5, 13]]
[sensors.baro]
enabled = false
[sensors.mocap]
enabled = true
)", "gnss.toml").scenario;
  EXPECT_EQ(sc.sensor_noise.pos_m, 0.02);  // the white-noise keys still work beside a profile
  EXPECT_EQ(sc.sensors.profile, sitl::SensorProfile::kGnss);
  EXPECT_TRUE(sc.sensors.imu.enabled);
  EXPECT_EQ(sc.sensors.imu.gyro_noise_density_radps_rthz, 8.727e-4);
  EXPECT_EQ(sc.sensors.imu.accel_noise_density_mps2_rthz, sitl::ImuParams{}.accel_noise_density_mps2_rthz);
  EXPECT_EQ(sc.sensors.imu.gyro_scale_error[2], -0.02);
  EXPECT_EQ(sc.sensors.gnss.rate_hz, 10.0);
  EXPECT_EQ(sc.sensors.gnss.latency_s, 0.1);
  ASSERT_EQ(sc.sensors.gnss.outage_count, 2u);
  EXPECT_EQ(sc.sensors.gnss.outages[1][0], 12.5);
  EXPECT_FALSE(sc.sensors.baro.enabled);
  EXPECT_TRUE(sc.sensors.mag.enabled);
  EXPECT_TRUE(sc.sensors.mocap.enabled);

  const tools::Scenario lab =
      tools::parse_scenario_text("windhover_scenario = 1\n[sensors]\nprofile = \"mocap\"\n", "lab.toml").scenario;
  EXPECT_TRUE(lab.sensors.imu.enabled && lab.sensors.mocap.enabled);
  EXPECT_FALSE(lab.sensors.gnss.enabled || lab.sensors.baro.enabled || lab.sensors.mag.enabled);
}

TEST(ScenarioFile, BadSensorValuesNameTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"[sensors]\nprofile = \"lidar\"\n", "3:11: sensors.profile: unknown value \"lidar\" (one of: ideal, mocap, gnss)"},
      {"[sensors]\nprofile = \"gnss\"\n[sensors.gnss]\nrate_hz = 7\n", "5:11: sensors.gnss.rate_hz: not a whole number"},
      {"[sensors]\nprofile = \"gnss\"\n[sensors.gnss]\nrate_hz = 20\n", "5:11: sensors.gnss.rate_hz: out of range"},
      {"[sensors]\nprofile = \"gnss\"\n[sensors.gnss]\nlatency_s = 0.125\n", "5:13: sensors.gnss.latency_s: not a whole number"},
      {"[sensors]\nprofile = \"gnss\"\n[sensors.gnss]\noutages = [[3, 2]]\n", "sensors.gnss.outages[0]: the window ends before it starts"},
      {"[sensors]\nprofile = \"mocap\"\n[sensors.imu]\ngyro_noise = 1\n", "5:1: sensors.imu.gyro_noise: unknown key"},
      {"[sensors]\nprofile = \"mocap\"\n[sensors.imu]\ngyro_scale_error = [0.1, 0]\n", "sensors.imu.gyro_scale_error: expected 3 numbers"},
      {"[sensors]\n[sensors.gnss]\nrate_hz = 5\n", "sensors.gnss: the ideal profile has no sensor models"},
      // A sensor model's fault needs its sensor; freeze needs the snapshot frames.
      {"faults = [\"gnss-outage@5-10\"]\n", "faults: fault 'gnss-outage@5-10' acts on a GNSS receiver, which sensor profile \"ideal\" does not have"},
      {"faults = [\"baro-step:5\"]\n[sensors]\nprofile = \"mocap\"\n", "acts on a barometer, which sensor profile \"mocap\" does not have"},
      {"faults = [\"freeze@6-15\"]\n[sensors]\nprofile = \"gnss\"\n", "acts on the perfect-state snapshot frames"},
  };
  for (const auto& [body, expected] : cases) {
    try {
      (void)tools::parse_scenario_text(std::string("windhover_scenario = 1\n") + body, "bad.toml");
      ADD_FAILURE() << "accepted: " << body;
    } catch (const ScenarioFileError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

TEST(ScenarioFile, SensorFaultsFlyWithTheirSensors) {
  const std::string text = "windhover_scenario = 1\nfaults = [\"gnss-outage@5-10\", \"gyro-stuck:x@6-7\"]\n"
                           "[sensors]\nprofile = \"gnss\"\n";
  const tools::ScenarioFile f = tools::parse_scenario_text(text, "outage.toml");
  ASSERT_EQ(f.scenario.faults.size(), 2u);
  EXPECT_EQ(f.scenario.faults[0].kind, windhover::sitl::FaultKind::kGnssOutage);
  EXPECT_EQ(f.scenario.faults[1].kind, windhover::sitl::FaultKind::kGyroStuck);
}

TEST(ScenarioFile, CampaignRefusesUnwiredSensorProfiles) {
  const std::string text = "windhover_scenario = 1\n[sensors]\nprofile = \"mocap\"\n";
  const tools::ScenarioFile f = tools::parse_scenario_text(text, "lab.toml");
  if (tools::kOnboardEstimatorWired) {
    EXPECT_EQ(tools::experiment_from_file(f, text).base.sensors.profile, sitl::SensorProfile::kMocap);
  } else {
    try {
      (void)tools::experiment_from_file(f, text);
      ADD_FAILURE() << "a mocap campaign was accepted before the estimator is wired";
    } catch (const ScenarioFileError& e) {
      EXPECT_NE(std::string(e.what()).find("not wired yet"), std::string::npos) << e.what();
    }
  }
}

// The plant a scenario builds carries its sensors, seeded from the scenario's seed.
TEST(ScenarioFile, PlantRigCarriesTheScenariosSensors) {
  const std::string text = "windhover_scenario = 1\nseed = 3\n[sensors]\nprofile = \"gnss\"\n[sensors.gnss]\nrate_hz = 10\n";
  const tools::Scenario sc = tools::parse_scenario_text(text, "gnss.toml").scenario;
  tools::Scenario other = sc;
  other.seed = 4;
  tools::PlantRig a(sc), b(sc), c(other), ideal(tools::Scenario{});
  EXPECT_TRUE(a.plant().sensors().active());
  EXPECT_FALSE(ideal.plant().sensors().active());
  EXPECT_EQ(a.plant().sensors().params().gnss.rate_hz, 10.0);
  int fixes = 0;
  for (int k = 0; k < 50; ++k) {
    for (tools::PlantRig* r : {&a, &b, &c}) r->plant().step_period();
    const sitl::SensorOutput& oa = a.plant().sensors().output();
    EXPECT_EQ(oa.imu.delta_velocity_mps, b.plant().sensors().output().imu.delta_velocity_mps);
    EXPECT_NE(oa.imu.delta_velocity_mps, c.plant().sensors().output().imu.delta_velocity_mps);
    fixes += oa.gnss.fresh ? 1 : 0;
  }
  EXPECT_EQ(fixes, 4);  // 10 Hz with 120 ms latency over ticks 1..50: ticks 20, 30, 40, 50
}

}  // namespace
