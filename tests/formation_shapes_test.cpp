// Formation shapes through slots: the shipped shape scenes get the
// free region of their own slots, and the validator refuses SSC followers
// that are singular at the desired shape.
#include "formsim/control/formation.hpp"
#include "formsim/planning/free_region_planner.hpp"
#include "formsim/registry.hpp"
#include "formsim/scene/scene_io.hpp"
#include "formsim/scene/slots.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace formsim {
namespace {

struct Box {
  double xmin, xmax, ymin, ymax;
};

// The slots' bounding box in the leader's frame, worked out by hand from each
// scene's start poses (all heading +x), before growing by r + epsilon.
struct ShapeCase {
  const char* stem;
  Box slots;
};

const ShapeCase kShapes[] = {
    {"formation-line-abreast", {0, 0, -15, 15}},       // three abreast, 15 apart
    {"formation-wedge", {-25.98, 0, -15, 15}},         // two ranks of sqrt(3)/2 * 15
    {"formation-diamond", {-34.64, 0, -10, 10}},       // two triangles of side 20
    {"formation-hexagon", {-24, 0, -10.392, 10.392}},  // side 12, leader at a vertex
    {"formation-column", {-36, 0, 0, 0}},              // four, 12 apart
};

class ShapeScene : public testing::TestWithParam<ShapeCase> {};

TEST_P(ShapeScene, FreeRegionIsTheSlotsBoxGrownByRadiusAndEpsilon) {
  const ShapeCase& c = GetParam();
  const Scene scene = registry::shipped(c.stem);
  const Formation formation(scene.formations[0]);
  const FreeRegionPlanner planner(scene, scene.formations[0], formation, false);
  const FreeRegion& r = planner.region();
  const double grow =
      scene.formations[0].formation.agent_radius + scene.formations[0].formation.epsilon;
  ASSERT_EQ(grow, 4.8);
  EXPECT_NEAR(r.xmin, c.slots.xmin - grow, 1e-9);
  EXPECT_NEAR(r.xmax, c.slots.xmax + grow, 1e-9);
  EXPECT_NEAR(r.ymin, c.slots.ymin - grow, 1e-9);
  EXPECT_NEAR(r.ymax, c.slots.ymax + grow, 1e-9);
}

TEST_P(ShapeScene, EverySscFollowerIsWellConditioned) {
  const Scene scene = registry::shipped(GetParam().stem);
  const std::vector<Vec2> slots = formation_slots(scene.formations[0].agents);
  auto index = [&](const std::string& id) {
    for (std::size_t k = 0; k < scene.formations[0].agents.size(); ++k)
      if (scene.formations[0].agents[k].id == id) return k;
    ADD_FAILURE() << id;
    return std::size_t{0};
  };
  for (std::size_t k = 0; k < scene.formations[0].agents.size(); ++k) {
    const AgentSpec& a = scene.formations[0].agents[k];
    if (a.role != Role::Ssc) continue;
    const double s = ssc_conditioning(slots[index(a.leaders[0])], slots[index(a.leaders[1])],
                                      slots[k], scene.formations[0].formation.offset);
    EXPECT_GE(std::abs(s), 0.45) << a.id;  // every SSC angle of these shapes is >= 30 degrees
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, ShapeScene, testing::ValuesIn(kShapes), [](const auto& info) {
  std::string s = info.param.stem;
  for (char& ch : s)
    if (ch == '-') ch = '_';
  return s;
});

// The column's gap is narrower than the paper triangle's free region but
// wider than the column's own: only the column can thread it in formation.
TEST(ColumnScene, GapFitsTheColumnButNotTheTriangle) {
  const Scene column = registry::shipped("formation-column");
  ASSERT_EQ(column.obstacles.size(), 2u);
  const Obstacle& low = column.obstacles[0];
  const Obstacle& high = column.obstacles[1];
  const double gap = (high.center.y() - high.size.y() / 2) - (low.center.y() + low.size.y() / 2);
  EXPECT_EQ(gap, 16);
  const FreeRegionPlanner narrow(column, column.formations[0], Formation(column.formations[0]),
                                 false);
  EXPECT_LT(narrow.region().ymax - narrow.region().ymin, gap);
  const Scene paper = registry::shipped("paper");
  const FreeRegionPlanner wide(paper, paper.formations[0], Formation(paper.formations[0]), false);
  EXPECT_GT(wide.region().ymax - wide.region().ymin, gap);
}

TEST(SscConditioning, PaperTriangleIsSixtyDegrees) {
  const double d = 20, h = std::sqrt(3.0) / 2 * d;
  // Without the offset point it is the triangle's own angle at A3.
  EXPECT_NEAR(std::abs(ssc_conditioning({0, 0}, {-h, d / 2}, {-h, -d / 2}, 0)), std::sin(M_PI / 3),
              1e-12);
  EXPECT_GT(std::abs(ssc_conditioning({0, 0}, {-h, d / 2}, {-h, -d / 2}, 1)), kSscGuard);
}

TEST(SscConditioning, ZeroWhenCollinearOrCoinciding) {
  EXPECT_EQ(ssc_conditioning({0, 0}, {-10, 0}, {-20, 0}, 1), 0);  // a column
  EXPECT_EQ(ssc_conditioning({0, 0}, {0, 0}, {-10, 5}, 1), 0);    // leaders coincide
  EXPECT_EQ(ssc_conditioning({-9, 0}, {0, 8}, {-10, 0}, 1), 0);   // a leader at q_k
}

// The same line abreast, but A3 made an SSC of A1 and A2, all three on one line.
TEST(Validate, RefusesSscCollinearWithItsLeaders) {
  Scene s = registry::shipped("formation-line-abreast");
  ASSERT_NO_THROW(validate_scene(s, "s.yaml"));
  s.formations[0].agents[2].role = Role::Ssc;
  s.formations[0].agents[2].leaders = {"A1", "A2"};
  try {
    validate_scene(s, "s.yaml");
    FAIL() << "accepted a collinear SSC follower";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key_path(), "agents[2].leaders");
    EXPECT_NE(e.message().find("singular"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("sbc"), std::string::npos) << e.what();
  }
}

// Two agents given the same explicit slot would leave SBC without a separation.
TEST(Validate, RefusesCoincidingSlots) {
  Scene s = registry::shipped("formation-diamond");
  s.formations[0].agents[3].slot = Vec2(-17.32, 10);  // A2's place
  try {
    validate_scene(s, "s.yaml");
    FAIL() << "accepted two agents in one slot";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key_path(), "agents[3].slot");
  }
}

}  // namespace
}  // namespace formsim
