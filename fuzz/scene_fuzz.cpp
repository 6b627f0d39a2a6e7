// libFuzzer target for the scene loader: arbitrary bytes through
// load_scene_string (parse, strict read, validate_scene). Whatever loads must
// survive validate_scene again, save, and load back to a byte-identical save
// (the saver's contract, scene_io.hpp). The only allowed failure is a
// one-line SceneError; anything else (another exception, a crash, a
// sanitizer report, a hang caught by -timeout) is a finding.
#include "formsim/scene/scene_io.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "scene_fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

void check_one_line(const formsim::SceneError& e) {
  const std::string what = e.what();
  if (what.empty() || what.find('\n') != std::string::npos || what.find('\r') != std::string::npos)
    finding("SceneError message is not one line", what);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  formsim::LoadedScene loaded;
  try {
    loaded = formsim::load_scene_string(text, "fuzz.yaml");
  } catch (const formsim::SceneError& e) {
    check_one_line(e);
    return 0;
  } catch (const std::exception& e) {
    finding("load_scene_string threw a non-SceneError", e.what());
  }

  // It loaded: it is valid, and the round trip is byte-stable.
  try {
    formsim::validate_scene(loaded.scene, "fuzz.yaml", loaded.lines);
  } catch (const std::exception& e) {
    finding("a loaded scene fails validate_scene", e.what());
  }
  std::string saved;
  try {
    saved = formsim::save_scene_string(loaded.scene);
  } catch (const std::exception& e) {
    finding("save_scene_string threw", e.what());
  }
  std::string saved_again;
  try {
    saved_again = formsim::save_scene_string(formsim::load_scene_string(saved, "saved.yaml").scene);
  } catch (const std::exception& e) {
    finding("the saved text of a valid scene does not load", std::string(e.what()) + "\n" + saved);
  }
  if (saved_again != saved)
    finding("save(load(save(s))) != save(s)",
            "\n--- first save\n" + saved + "--- second save\n" + saved_again);
  return 0;
}
