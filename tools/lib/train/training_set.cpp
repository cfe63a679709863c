#include "tools/lib/train/training_set.hpp"

#include <cmath>
#include <memory>

#include "firmware/app/period_recorder.hpp"

namespace windhover::tools {

namespace {

// Rows are one control period apart when their times differ by Ts; the CSV prints t with two
// decimals, so allow for that rounding.
constexpr double kPeriodTolerance_s = 1e-6;

EstimatorNet::Input normalise(const std::array<nn::Range, EstimatorNet::kInputs>& range,
                              const std::array<double, EstimatorNet::kInputs>& phys) {
  EstimatorNet::Input x;
  for (std::size_t i = 0; i < phys.size(); ++i) x(static_cast<int>(i)) = range[i].to_unit(phys[i]);
  return x;
}

void add_target(const estimation::Target& t, const EstimatorNet::Input& x, const nn::Range& range,
                NetData& d) {
  switch (t.status) {
    case estimation::TargetStatus::kValid:
      d.samples.push_back(NetSample{x, range.to_unit(t.value)});
      return;
    case estimation::TargetStatus::kSingular: ++d.dropped.singular; return;
    case estimation::TargetStatus::kImplausible: ++d.dropped.implausible; return;
    case estimation::TargetStatus::kNonFinite: ++d.dropped.non_finite; return;
  }
}

}  // namespace

estimation::BankConfig default_bank_config() {
  return estimation::BankConfig{};  // the paper's vehicle (control::VehicleParams defaults)
}

BankNormalisation bank_normalisation(const estimation::BankConfig& cfg) {
  // The firmware's own configuration: the same ranges by construction.
  const auto m = estimation::mass_estimator_config(cfg);
  const auto d = estimation::dist_estimator_config(cfg, cfg.seed);
  BankNormalisation n;
  n.mass.input = m.input_range;
  n.mass.target = m.target_range;
  n.dist.input = d.input_range;
  n.dist.target = d.target_range;
  return n;
}

InputBuilder::InputBuilder(const estimation::BankConfig& cfg) : norm_(bank_normalisation(cfg)) {}

InputBuilder::Inputs InputBuilder::push(const estimation::PeriodData& p) {
  const estimation::InputTaps::Inputs phys = taps_.push(p);
  Inputs in;
  in.mass = normalise(norm_.mass.input, phys.mass);
  in.dist_x = normalise(norm_.dist.input, phys.dist_x);
  in.dist_y = normalise(norm_.dist.input, phys.dist_y);
  return in;
}

FlightPeriods periods_of(const RecordedFlight& f, const control::VehicleParams& vehicle) {
  FlightPeriods out;
  app::PeriodRecorder recorder(vehicle.omega_max_radps);
  bool gap = true;
  for (std::size_t k = 0; k + 1 < f.rows.size(); ++k) {
    const FlightRow& a = f.rows[k];
    const FlightRow& b = f.rows[k + 1];
    if (!a.commanded || std::fabs((b.t_s - a.t_s) - control::kTs_s) > kPeriodTolerance_s) {
      ++out.skipped;
      // Without a command the vehicle's bank holds its delay lines (it is not fed); a time gap
      // means the rows are not one flight, so the lines restart.
      if (a.commanded) gap = true;
      continue;
    }
    // The flight task's own record of the period, from the CSV's values: the sensor model's
    // acceleration is the mean over the period, dv / Ts.
    RecordedPeriod p;
    p.row = k;
    std::array<double, 3> acc{};
    for (std::size_t i = 0; i < 3; ++i) acc[i] = (b.vel_mps[i] - a.vel_mps[i]) / control::kTs_s;
    recorder.begin(a.roll_rad, a.pitch_rad, a.esc_cmd, a.mass_est_kg);
    p.data = *recorder.end(acc, b.roll_rad, b.pitch_rad);
    out.periods.push_back(p);
    out.new_segment.push_back(gap);
    gap = false;
  }
  // The last row never starts a period: it is the end of the last one.
  return out;
}

void add_flight(const RecordedFlight& flight, const estimation::BankConfig& cfg, TrainingSet& set) {
  const FlightPeriods fp = periods_of(flight);
  const estimation::ModelLimits lim = estimation::model_limits(cfg);
  InputBuilder inputs(cfg);
  const BankNormalisation& norm = inputs.normalisation();
  for (std::size_t i = 0; i < fp.periods.size(); ++i) {
    if (fp.new_segment[i]) inputs.reset();
    const estimation::PeriodData& p = fp.periods[i].data;
    const InputBuilder::Inputs in = inputs.push(p);
    add_target(estimation::mass_target(p, lim), in.mass, norm.mass.target, set.mass);
    add_target(estimation::dist_x_target(p, lim), in.dist_x, norm.dist.target, set.dist_x);
    add_target(estimation::dist_y_target(p, lim), in.dist_y, norm.dist.target, set.dist_y);
  }
  set.periods += fp.periods.size();
  set.skipped_periods += fp.skipped;
}

TrainResult train_network(EstimatorNet& net, const std::vector<NetSample>& data, std::uint64_t seed,
                          const nn::LmConfig& lm) {
  // Rows per work unit only sets how the J'J accumulation is chunked; on the host the whole
  // training runs at once, so any size gives the same step.
  using Trainer = nn::BatchTrainer<EstimatorNet, 50>;
  // The trainer holds two 121 x 121 matrices: on the heap, not the stack.
  const auto trainer = std::make_unique<Trainer>();
  net.initialize(seed);
  TrainResult r;
  r.samples = data.size();
  trainer->start(net, data.data(), static_cast<int>(data.size()), lm);
  while (!trainer->work(1000)) {
  }
  r.epochs = trainer->stats().epochs;
  r.sse_initial = trainer->stats().sse_initial;
  r.sse_final = trainer->stats().sse_final;
  r.outcome = trainer->stats().last;
  r.finite = net.finite();
  return r;
}

const char* outcome_name(nn::LmOutcome o) {
  switch (o) {
    case nn::LmOutcome::kImproved: return "improved";
    case nn::LmOutcome::kNoImprovement: return "no_improvement";
    case nn::LmOutcome::kMuLimit: return "mu_limit";
    case nn::LmOutcome::kNonFinite: return "non_finite";
  }
  return "unknown";
}

}  // namespace windhover::tools
