// Runs the scene file argv[1] with the installed formsim and prints its
// metrics' summary.
#include <formsim/scene/scene_io.hpp>
#include <formsim/sim/simulation.hpp>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  try {
    formsim::Simulation sim(formsim::load_scene_file(argv[1]).scene);
    sim.run();
    const formsim::Metrics m = sim.metrics();
    std::cout << m.scene << ": contacts " << m.contacts << ", reached_goal "
              << (m.reached_goal ? "true" : "false") << '\n';
    return 0;
  } catch (const formsim::SceneError& e) {
    std::cerr << e.what() << '\n';
    return 2;
  }
}
