// placeholder until the renderer lands (issue 4)
#include <CLI/CLI.hpp>
#include "io/errors.h"
#include "render/render.h"
namespace talus::render {
void validate_settings(const nlohmann::json&, const std::string&) {}
nlohmann::json render_run(const std::filesystem::path&, const nlohmann::json&, const RenderRequest&) {
  throw Error("the renderer is not built yet");
}
void register_cli(CLI::App&, cli::Context&) {}
}  // namespace talus::render
