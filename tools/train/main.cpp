// windhover-train: trains the three estimator networks (mass, wind X, wind Y) offline on
// recorded flights and writes a weights file that `windhover-sim --weights` starts from.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "tools/lib/io/input_file.hpp"
#include "tools/lib/io/output_file.hpp"
#include "tools/lib/io/weights_file.hpp"
#include "tools/train/options.hpp"
#include "tools/lib/train/recorded_flight.hpp"
#include "tools/lib/train/training_set.hpp"

namespace wt = windhover::tools;
using nlohmann::json;

namespace {

json drop_json(const wt::DropCounts& d) {
  return {{"singular", d.singular}, {"implausible", d.implausible}, {"non_finite", d.non_finite}};
}

}  // namespace

int main(int argc, char** argv) {
  wt::TrainOptions o;
  if (const wt::CliParse p = wt::parse_train_options(argc, argv, o); !p.run) return wt::finish(p);
  const std::vector<std::string>& csv_paths = o.csv_paths;
  const std::string& out_path = o.out_path;
  const int epochs = o.epochs;
  const std::uint64_t seed = o.seed;
  const bool json_out = o.json;
  const double from_s = o.from_s;
  const double to_s = o.to_s;
  // The output path is checked before the training (minutes on long flights).
  {
    std::vector<wt::NamedPath> flights;
    for (const std::string& path : csv_paths) flights.push_back({"flight", path});
    std::string error;
    if (!wt::check_output_paths(flights, {{"--out", out_path}}, error)) {
      std::fprintf(stderr, "windhover-train: cannot write %s\n", error.c_str());
      return 2;
    }
  }

  const windhover::estimation::BankConfig bank = wt::default_bank_config();
  wt::TrainingSet set;
  for (const std::string& path : csv_paths) {
    wt::RecordedFlight flight;
    std::string error;
    if (!wt::read_flight_csv(path, flight, error)) {
      std::fprintf(stderr, "windhover-train: %s\n", error.c_str());
      return 2;
    }
    if (flight.cut) {
      std::fprintf(stderr, "windhover-train: %s:%zu: cut short (no newline after the last line); using the %zu rows before it\n",
                   path.c_str(), flight.cut_line, flight.rows.size());
    }
    // A window keeps the rows within [from, to]: the periods that start and end inside it.
    std::erase_if(flight.rows, [&](const wt::FlightRow& r) { return r.t_s < from_s - 1e-9 || r.t_s > to_s + 1e-9; });
    wt::add_flight(flight, bank, set);
  }

  // The vehicle refuses to train on fewer samples than this; so does the host.
  const int min_samples = windhover::estimation::NeuralEstimatorConfig<wt::EstimatorNet::kInputs>{}.min_samples;
  struct Job {
    const char* name;
    const wt::NetData* data;
    windhover::tools::NetParams* out;
    double half_range;  ///< normalised error -> physical units
    const char* unit;
  };
  wt::EstimatorWeights weights;
  const wt::BankNormalisation norm = wt::bank_normalisation(bank);
  const Job jobs[3] = {
      {"mass", &set.mass, &weights.mass, 0.5 * (norm.mass.target.hi - norm.mass.target.lo), "kg"},
      {"dist_x", &set.dist_x, &weights.dist_x, 0.5 * (norm.dist.target.hi - norm.dist.target.lo), "mps2"},
      {"dist_y", &set.dist_y, &weights.dist_y, 0.5 * (norm.dist.target.hi - norm.dist.target.lo), "mps2"}};

  windhover::nn::LmConfig lm = bank.lm;
  lm.max_epochs = epochs;
  json nets = json::object();
  for (std::size_t i = 0; i < 3; ++i) {
    const Job& j = jobs[i];
    if (j.data->samples.size() < static_cast<std::size_t>(min_samples)) {
      std::fprintf(stderr,
                   "windhover-train: %zu valid %s samples in %zu periods (%zu dropped), "
                   "at least %d are needed\n",
                   j.data->samples.size(), j.name, set.periods, j.data->dropped.total(), min_samples);
      return 2;
    }
    wt::EstimatorNet net;
    // The same seed offsets as the vehicle's bank: mass seed, X seed + 1, Y seed + 2.
    const wt::TrainResult r = wt::train_network(net, j.data->samples, seed + i, lm);
    if (!r.finite || r.outcome == windhover::nn::LmOutcome::kNonFinite) {
      std::fprintf(stderr, "windhover-train: training of %s diverged (non-finite weights)\n", j.name);
      return 2;
    }
    *j.out = net.params();
    const double n = static_cast<double>(r.samples);
    nets[j.name] = {{"samples", r.samples},
                    {"dropped", drop_json(j.data->dropped)},
                    {"epochs", r.epochs},
                    {"outcome", wt::outcome_name(r.outcome)},
                    {"sse_initial", r.sse_initial},
                    {"sse_final", r.sse_final},
                    {std::string("rms_final_") + j.unit, std::sqrt(r.sse_final / n) * j.half_range}};
  }

  json summary = {{"flights", csv_paths},
                  {"out", out_path},
                  {"periods", set.periods},
                  {"skipped_periods", set.skipped_periods},
                  {"from_s", from_s},
                  {"to_s", o.given_to ? json(to_s) : json(nullptr)},
                  {"epochs_max", epochs},
                  {"seed", seed},
                  {"networks", nets}};
  weights.provenance = json{{"tool", "windhover-train"}, {"training", summary}}.dump();
  // The report first: a failing standard output leaves no weights file.
  if (json_out) {
    std::printf("%s\n", summary.dump().c_str());
  } else {
    std::printf("windhover-train: %zu periods from %zu flight(s) (%zu rows skipped) -> %s\n",
                set.periods, csv_paths.size(), set.skipped_periods, out_path.c_str());
    for (const Job& j : jobs) {
      const json& s = nets[j.name];
      std::printf("  %-6s %5zu samples, %4zu dropped, %3d epochs (%s), SSE %.4g -> %.4g, RMS %.4g %s\n",
                  j.name, s["samples"].get<std::size_t>(), j.data->dropped.total(),
                  s["epochs"].get<int>(), s["outcome"].get<std::string>().c_str(),
                  s["sse_initial"].get<double>(), s["sse_final"].get<double>(),
                  s[std::string("rms_final_") + j.unit].get<double>(), j.unit);
    }
  }
  if (!wt::stdout_ok("windhover-train")) return 2;
  if (std::string error; !wt::write_weights_file(out_path, weights, error)) {
    std::fprintf(stderr, "windhover-train: %s\n", error.c_str());
    return 2;
  }
  return 0;
}
