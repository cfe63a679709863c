// libFuzzer target: the estimator weights file reader (tools/lib/io/weights_file.hpp).
//
// The input is the file's text. Properties: no exception escapes; a refused file leaves the
// output as it was and says why; an accepted one has finite parameters only, writes back
// (weights_to_json) and reads back to the same bits.
#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "tests/fuzz/fuzz_check.hpp"
#include "tools/lib/io/weights_file.hpp"

namespace wt = windhover::tools;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  wt::EstimatorWeights w;
  w.mass.setConstant(7.0);
  std::string error;
  if (!wt::parse_weights_text(text, "fuzz.json", w, error)) {
    FUZZ_CHECK(!error.empty() && error.rfind("fuzz.json: ", 0) == 0);
    FUZZ_CHECK((w.mass.array() == 7.0).all() && w.dist_x.isZero() && w.dist_y.isZero());
    return 0;
  }
  FUZZ_CHECK(w.mass.allFinite() && w.dist_x.allFinite() && w.dist_y.allFinite());
  nlohmann::json doc;
  FUZZ_CHECK(wt::weights_to_json(w, doc, error));
  wt::EstimatorWeights back;
  FUZZ_CHECK(wt::parse_weights_text(doc.dump(), "again", back, error));
  FUZZ_CHECK(back.mass == w.mass && back.dist_x == w.dist_x && back.dist_y == w.dist_y);
  return 0;
}
