// Runs a scene file with the planners this program registers besides the
// shipped ones (beeline_planner.cpp), and says how far the leader drove.
//   custom_planner SCENE.yaml [KEY=VALUE ...]   (each KEY=VALUE as formsim's --set)
#include <formsim/scene/scene_io.hpp>
#include <formsim/sim/simulation.hpp>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: custom_planner SCENE.yaml [KEY=VALUE ...]\n");
    return 2;
  }
  try {
    const std::vector<std::string> sets(argv + 2, argv + argc);
    formsim::Simulation sim(formsim::load_scene_file(argv[1], sets).scene);
    const formsim::Vec2 start = sim.frame().agents.front().p;
    sim.run();
    const formsim::Vec2 end = sim.frame().agents.front().p;
    std::printf("%s: the leader drove %.3f in %.2f s\n", sim.planner_name().c_str(),
                (end - start).norm(), sim.frame().time);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
