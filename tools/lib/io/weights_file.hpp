// The estimator weights file: the three networks of the estimator bank (mass, wind X, wind Y)
// as one versioned JSON document, written by windhover-train (from a recorded flight) and by
// `windhover-sim --save-weights`, read by `windhover-sim --weights`.
//
//   {
//     "format": "windhover-estimator-weights",
//     "format_version": 1,
//     "trained_for": {"input_layout_version": 1, "inputs": 4, "hidden_units": 20, "params": 121},
//     "networks": {"mass": [121 numbers], "dist_x": [...], "dist_y": [...]},
//     "provenance": {...}            (optional, free-form: what produced the file)
//   }
//
// A parameter vector is only meaningful for the network inputs and normalisation it was
// trained with, so the file names them (trained_for) and the reader refuses any mismatch with
// this build instead of flying with weights for other inputs.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <string_view>

#include "firmware/estimation/estimator_bank.hpp"

namespace windhover::tools {

inline constexpr const char* kWeightsFormat = "windhover-estimator-weights";
inline constexpr int kWeightsFormatVersion = 1;
/// The network input and target layout of firmware/estimation/estimator_bank.{hpp,cpp}: which
/// signals feed each network, their tapped delays and the fixed normalisation ranges. Bump it
/// whenever that layout changes, so weights trained for the old one are refused.
inline constexpr int kInputLayoutVersion = 1;

using NetParams = estimation::EstimatorNet::Params;

struct EstimatorWeights {
  NetParams mass = NetParams::Zero();
  NetParams dist_x = NetParams::Zero();
  NetParams dist_y = NetParams::Zero();
  /// Free-form description of what produced the weights (tool, data, training summary): the
  /// text of a JSON object (text, so that this header needs only json_fwd.hpp).
  std::string provenance = "{}";
};

/// The document above. Fails (error set) if a parameter is not finite: JSON has no NaN or
/// infinity, and a file the reader would refuse must not be written.
bool weights_to_json(const EstimatorWeights& weights, nlohmann::json& out, std::string& error);

/// Parses a document; on failure returns false, sets error to one line naming the first
/// problem (with its JSON path) and leaves out unchanged.
bool weights_from_json(const nlohmann::json& doc, EstimatorWeights& out, std::string& error);

/// Reads and parses path; errors are prefixed with the path. out is unchanged on failure.
bool read_weights_file(const std::string& path, EstimatorWeights& out, std::string& error);
/// Parses the text of a weights file (what read_weights_file does after reading it); errors
/// are prefixed with source. out is unchanged on failure.
bool parse_weights_text(std::string_view text, const std::string& source, EstimatorWeights& out,
                        std::string& error);

/// Writes path (pretty-printed, numbers with round-trip precision).
bool write_weights_file(const std::string& path, const EstimatorWeights& weights,
                        std::string& error);

/// The bank's current networks (provenance left empty).
EstimatorWeights weights_of(const estimation::EstimatorBank& bank);

/// Starts the bank's networks from weights (EstimatorBank::load_weights): ready at once,
/// learning online from the first tick. False if the bank refuses them (not finite).
bool apply_weights(const EstimatorWeights& weights, estimation::EstimatorBank& bank,
                   std::string& error);

}  // namespace windhover::tools
