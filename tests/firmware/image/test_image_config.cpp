// The flight image's start-up configuration: every key, exact doubles, bad tokens refused.
#include <gtest/gtest.h>

#include <cstring>

#include "firmware/image/image_config.hpp"

namespace wb = windhover::board;
using windhover::app::FlightConfig;

TEST(ImageConfig, AppliesEveryKey) {
  FlightConfig cfg;
  std::string_view bad;
  ASSERT_EQ(wb::apply_command_line("windhover-fw trajectory=linear estimator=neuro seed=42 "
                                   "reversible=0 mass=3FF8000000000000",
                                   cfg, bad),
            wb::ConfigStatus::kOk);
  EXPECT_EQ(cfg.trajectory, windhover::trajectory::Kind::kLinear);
  EXPECT_EQ(cfg.estimator, windhover::estimation::Mode::kNeuro);
  EXPECT_EQ(cfg.estimators.seed, 42u);
  EXPECT_FALSE(cfg.vehicle.reversible_rotors);
  EXPECT_EQ(cfg.vehicle.mass_kg, windhover::Real(1.5));
}

// The learning's schedule: by name (the default is period), then field by field.
TEST(ImageConfig, CarriesTheLearningSchedule) {
  namespace est = windhover::estimation;
  FlightConfig cfg;
  EXPECT_EQ(cfg.estimators.batch_schedule.tick_budget, est::kPeriodTickBudget);
  std::string_view bad;
  EXPECT_TRUE(cfg.mass_handover);  // the defaults since issue 23
  EXPECT_EQ(cfg.estimators.bootstrap, est::Bootstrap::kRls);
  ASSERT_EQ(wb::apply_command_line("fw schedule=coarse mass_handover=0 bootstrap=none", cfg, bad), wb::ConfigStatus::kOk);
  EXPECT_FALSE(cfg.estimators.batch_schedule.fine());
  EXPECT_EQ(cfg.estimators.online_trials_per_tick, 0);
  EXPECT_FALSE(cfg.mass_handover);
  EXPECT_EQ(cfg.estimators.bootstrap, est::Bootstrap::kNone);
  ASSERT_EQ(wb::apply_command_line("fw bootstrap=dob", cfg, bad), wb::ConfigStatus::kOk);
  EXPECT_EQ(cfg.estimators.bootstrap, est::Bootstrap::kDob);
  ASSERT_EQ(wb::apply_command_line("fw batch_units=2 batch_rows=5 batch_trial_rows=7 batch_factor_macs=9000 "
                                   "batch_tick_budget=1200000 online_trials=3",
                                   cfg, bad),
            wb::ConfigStatus::kOk);
  EXPECT_EQ(cfg.estimators.batch_units_per_tick, 2);
  EXPECT_EQ(cfg.estimators.batch_schedule.accumulate_rows, 5);
  EXPECT_EQ(cfg.estimators.batch_schedule.trial_rows, 7);
  EXPECT_EQ(cfg.estimators.batch_schedule.factor_macs, 9000);
  EXPECT_EQ(cfg.estimators.batch_schedule.tick_budget, 1200000);
  EXPECT_EQ(cfg.estimators.online_trials_per_tick, 3);
}

TEST(ImageConfig, CarriesDoublesBitExactly) {
  const double v = 3.13e-5;
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  char token[64];
  std::snprintf(token, sizeof token, "thrust=%016llX", static_cast<unsigned long long>(bits));
  FlightConfig cfg;
  ASSERT_EQ(wb::apply_config_token(token, cfg), wb::ConfigStatus::kOk);
  EXPECT_EQ(cfg.vehicle.thrust_coeff_Ns2, static_cast<windhover::Real>(v));
}

TEST(ImageConfig, CarriesTheNavigationConfig) {
  // Every NavConfig field the host writes (tools/lib/pil/pil_flight.cpp, image_args) arrives
  // bit-exactly; nav= and nav_horizon= are checked.
  FlightConfig cfg;
  EXPECT_FALSE(cfg.nav.enabled);
  ASSERT_EQ(wb::apply_config_token("nav=1", cfg), wb::ConfigStatus::kOk);
  ASSERT_EQ(wb::apply_config_token("nav_horizon=3", cfg), wb::ConfigStatus::kOk);
  double v = 0.125;
  for (const wb::NavField& f : wb::kNavFields) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    char token[64];
    std::snprintf(token, sizeof token, "%s=%016llX", std::string(f.key).c_str(), static_cast<unsigned long long>(bits));
    ASSERT_EQ(wb::apply_config_token(token, cfg), wb::ConfigStatus::kOk) << token;
    const double got = wb::nav_field(cfg.nav, f.slot);
    EXPECT_EQ(got, v) << f.key;
    v += 1.0;
  }
  EXPECT_TRUE(cfg.nav.enabled);
  EXPECT_EQ(cfg.nav.horizon_periods, 3);
  EXPECT_EQ(cfg.nav.init_pos_m[2], windhover::Real(2.125));
  EXPECT_EQ(cfg.nav.origin.height_m, 16.125);
  for (const char* bad : {"nav=yes", "nav_horizon=33", "nav_pos_x=1.0"}) {
    FlightConfig c;
    EXPECT_EQ(wb::apply_config_token(bad, c), wb::ConfigStatus::kBadValue) << bad;
    EXPECT_FALSE(c.nav.enabled);
  }
}

TEST(ImageConfig, TheTimerPeriodIsTheImagesOwnSetting) {
  FlightConfig cfg;
  wb::ImageOptions image;
  std::string_view bad;
  EXPECT_EQ(image.timer_period_us, 10'000u);  // Ts unless told otherwise
  ASSERT_EQ(wb::apply_command_line("fw estimator=neuro timer_period_us=40000", cfg, image, bad), wb::ConfigStatus::kOk);
  EXPECT_EQ(image.timer_period_us, 40'000u);
  EXPECT_EQ(cfg.estimator, windhover::estimation::Mode::kNeuro);
  for (const char* line : {"fw timer_period_us=999", "fw timer_period_us=1000001", "fw timer_period_us=",
                           "fw timer_period_us=4e4"}) {
    wb::ImageOptions before;
    EXPECT_EQ(wb::apply_command_line(line, cfg, before, bad), wb::ConfigStatus::kBadValue) << line;
    EXPECT_EQ(std::string(bad), std::string(line).substr(3)) << line;
    EXPECT_EQ(before.timer_period_us, 10'000u) << line;
  }
}

TEST(ImageConfig, RefusesBadTokensAndNamesThem) {
  const char* lines[] = {"fw estimator=psychic", "fw seed=-1", "fw seed=12x", "fw mass=1.5",
                         "fw mass=3FF800000000000", "fw reversible=2", "fw colour=blue",
                         "fw trajectory", "fw schedule=fast", "fw batch_rows=51", "fw mass_handover=yes",
                         "fw online_trials=x", "fw bootstrap=neuro", "fw bootstrap="};
  for (const char* line : lines) {
    FlightConfig cfg;
    const FlightConfig before = cfg;
    std::string_view bad;
    EXPECT_NE(wb::apply_command_line(line, cfg, bad), wb::ConfigStatus::kOk) << line;
    EXPECT_EQ(std::string(bad), std::string(line).substr(3)) << line;
    EXPECT_EQ(cfg.vehicle.mass_kg, before.vehicle.mass_kg);
    EXPECT_EQ(cfg.estimator, before.estimator);
  }
}
