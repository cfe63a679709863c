#include "tools/lib/io/weights_file.hpp"
#include "tools/lib/io/input_file.hpp"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "tools/lib/io/output_file.hpp"

namespace windhover::tools {

namespace {

using estimation::EstimatorNet;
using nlohmann::json;

constexpr const char* kNetNames[3] = {"mass", "dist_x", "dist_y"};

NetParams* net_slot(EstimatorWeights& w, int i) {
  return i == 0 ? &w.mass : (i == 1 ? &w.dist_x : &w.dist_y);
}
const NetParams* net_slot(const EstimatorWeights& w, int i) {
  return i == 0 ? &w.mass : (i == 1 ? &w.dist_x : &w.dist_y);
}

/// One required member of an object, with the expected JSON type; error names the path.
const json* member(const json& obj, const char* parent, const char* key, json::value_t type,
                   std::string& error) {
  const auto it = obj.find(key);
  if (it == obj.end()) {
    error = std::string(parent) + key + " is missing";
    return nullptr;
  }
  const bool ok = type == json::value_t::number_integer ? it->is_number_integer()
                                                         : it->type() == type;
  if (!ok) {
    const char* want = type == json::value_t::object   ? "an object"
                       : type == json::value_t::array  ? "an array"
                       : type == json::value_t::string ? "a string"
                                                       : "an integer";
    error = std::string(parent) + key + " is " + it->type_name() + ", expected " + want;
    return nullptr;
  }
  return &*it;
}

bool expect_int(const json& obj, const char* parent, const char* key, long long want,
                std::string& error) {
  const json* v = member(obj, parent, key, json::value_t::number_integer, error);
  if (v == nullptr) return false;
  const long long got = v->get<long long>();
  if (got != want) {
    error = std::string(parent) + key + " is " + std::to_string(got) + ", this build needs " +
            std::to_string(want);
    return false;
  }
  return true;
}

bool parse_params(const json& arr, const std::string& path, NetParams& out, std::string& error) {
  if (arr.size() != static_cast<std::size_t>(EstimatorNet::kParams)) {
    error = path + " has " + std::to_string(arr.size()) + " values, expected " +
            std::to_string(EstimatorNet::kParams);
    return false;
  }
  for (int i = 0; i < EstimatorNet::kParams; ++i) {
    const json& v = arr[static_cast<std::size_t>(i)];
    const std::string at = path + "[" + std::to_string(i) + "]";
    if (v.is_null()) {
      // nlohmann::json (and others) write NaN and infinity as null.
      error = at + " is null: not a finite number";
      return false;
    }
    if (!v.is_number()) {
      error = at + " is " + v.type_name() + ", expected a number";
      return false;
    }
    const double d = v.get<double>();
    if (!std::isfinite(d)) {
      error = at + " is not finite";
      return false;
    }
    out(i) = d;
  }
  return true;
}

}  // namespace

bool weights_to_json(const EstimatorWeights& w, json& out, std::string& error) {
  json nets = json::object();
  for (int n = 0; n < 3; ++n) {
    const NetParams& p = *net_slot(w, n);
    if (!p.allFinite()) {
      error = std::string("network ") + kNetNames[n] + " has a non-finite parameter";
      return false;
    }
    json arr = json::array();
    for (int i = 0; i < EstimatorNet::kParams; ++i) arr.push_back(p(i));
    nets[kNetNames[n]] = std::move(arr);
  }
  json doc;
  doc["format"] = kWeightsFormat;
  doc["format_version"] = kWeightsFormatVersion;
  doc["trained_for"] = {{"input_layout_version", kInputLayoutVersion},
                        {"inputs", EstimatorNet::kInputs},
                        {"hidden_units", EstimatorNet::kHidden},
                        {"params", EstimatorNet::kParams}};
  doc["networks"] = std::move(nets);
  const json provenance = json::parse(w.provenance, nullptr, /*allow_exceptions=*/false);
  doc["provenance"] = provenance.is_object() ? provenance : json::object();
  out = std::move(doc);
  return true;
}

bool weights_from_json(const json& doc, EstimatorWeights& out, std::string& error) {
  if (!doc.is_object()) {
    error = std::string("the document is ") + doc.type_name() + ", expected an object";
    return false;
  }
  const json* fmt = member(doc, "", "format", json::value_t::string, error);
  if (fmt == nullptr) return false;
  if (fmt->get<std::string>() != kWeightsFormat) {
    error = "format is \"" + fmt->get<std::string>() + "\", expected \"" + kWeightsFormat + "\"";
    return false;
  }
  if (!expect_int(doc, "", "format_version", kWeightsFormatVersion, error)) return false;
  const json* tf = member(doc, "", "trained_for", json::value_t::object, error);
  if (tf == nullptr) return false;
  if (!expect_int(*tf, "trained_for.", "input_layout_version", kInputLayoutVersion, error) ||
      !expect_int(*tf, "trained_for.", "inputs", EstimatorNet::kInputs, error) ||
      !expect_int(*tf, "trained_for.", "hidden_units", EstimatorNet::kHidden, error) ||
      !expect_int(*tf, "trained_for.", "params", EstimatorNet::kParams, error)) {
    return false;
  }
  const json* nets = member(doc, "", "networks", json::value_t::object, error);
  if (nets == nullptr) return false;
  // Parse into a copy so that out stays as it was if any network is refused.
  EstimatorWeights w;
  for (int n = 0; n < 3; ++n) {
    const json* arr = member(*nets, "networks.", kNetNames[n], json::value_t::array, error);
    if (arr == nullptr) return false;
    if (!parse_params(*arr, std::string("networks.") + kNetNames[n], *net_slot(w, n), error)) {
      return false;
    }
  }
  const auto prov = doc.find("provenance");
  if (prov != doc.end() && prov->is_object()) w.provenance = prov->dump();
  out = std::move(w);
  return true;
}

bool read_weights_file(const std::string& path, EstimatorWeights& out, std::string& error) {
  std::string text;
  if (!read_input_file(path, InputKind::kWeights, text, error)) return false;
  return parse_weights_text(text, path, out, error);
}

bool parse_weights_text(std::string_view text, const std::string& source, EstimatorWeights& out,
                        std::string& error) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    // parse_error carries the byte offset; out_of_range 406 is a number beyond double (1e999).
    error = source + ": not a valid weights file: " + e.what();
    return false;
  }
  std::string why;
  if (!weights_from_json(doc, out, why)) {
    error = source + ": " + why;
    return false;
  }
  return true;
}

bool write_weights_file(const std::string& path, const EstimatorWeights& w, std::string& error) {
  json doc;
  std::string why;
  if (!weights_to_json(w, doc, why)) {
    error = path + ": not written: " + why;
    return false;
  }
  // Under a temporary name, renamed when complete: a failed write leaves no file behind.
  const std::string partial = partial_name(path);
  std::ofstream out(partial, std::ios::binary | std::ios::trunc);
  if (!out) {
    error = path + ": cannot open for writing: " + std::strerror(errno);
    return false;
  }
  // nlohmann::json prints doubles with the shortest text that reads back to the same bits.
  out << doc.dump(1) << '\n';
  out.close();
  if (!out) {
    discard_file(partial, path);
    error = path + ": write error";
    return false;
  }
  return publish_file(partial, path, error);
}

EstimatorWeights weights_of(const estimation::EstimatorBank& bank) {
  EstimatorWeights w;
  w.mass = bank.mass().net().params();
  w.dist_x = bank.dist_x().net().params();
  w.dist_y = bank.dist_y().net().params();
  return w;
}

bool apply_weights(const EstimatorWeights& w, estimation::EstimatorBank& bank, std::string& error) {
  if (!bank.load_weights(w.mass, w.dist_x, w.dist_y)) {
    error = "the estimator bank refused the weights (a parameter is not finite)";
    return false;
  }
  return true;
}

}  // namespace windhover::tools
