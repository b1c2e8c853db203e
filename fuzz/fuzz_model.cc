// libFuzzer target: arbitrary bytes as a model file, through the strict JSON reader and the whole
// model validation and system assembly. Any input must end in a model or a ConfigError, never a crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "runner/model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const talus::io::JsonDoc doc = talus::io::JsonDoc::parse(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    talus::runner::Errors errors;
    auto model = talus::runner::build_model(doc, doc.root(), errors);
    if (model) {
      // a valid model must also give finite accelerations or report a singular system
      Eigen::VectorXd q, v, vdot, lambda;
      model->system->initial_coordinates(q, v);
      talus::core::State s;
      talus::core::make_state(model->system->nb(), q.data(), v.data(), 0.0, s);
      model->system->accelerations(s, vdot, lambda);
    }
  } catch (const talus::ConfigError&) {
  }
  return 0;
}
