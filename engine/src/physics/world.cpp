#include "formsim/physics/world.hpp"

#include "moving_obstacles.hpp"
#include "obstacle_fixtures.hpp"

#include "formsim/scene/formations.hpp"

#include <box2d/b2_distance.h>
#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace formsim {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr float kWallThickness = 1.0f;

uintptr_t encode(FixtureTag::Kind kind, int index) {
  return (static_cast<uintptr_t>(index) << 2) | static_cast<uintptr_t>(kind);
}

}  // namespace

void add_fixture(b2Body* body, const b2Shape& shape, FixtureTag::Kind kind, int index) {
  b2FixtureDef def;
  def.shape = &shape;
  def.friction = 0.0f;
  def.restitution = 0.0f;
  def.density = 1.0f;
  def.userData.pointer = encode(kind, index);
  body->CreateFixture(&def);
}

void add_obstacle(b2Body* body, const Obstacle& o, int index) {
  switch (o.kind) {
    case Obstacle::Kind::Circle: {
      b2CircleShape c;
      c.m_p.Set(static_cast<float>(o.center.x()), static_cast<float>(o.center.y()));
      c.m_radius = static_cast<float>(o.radius);
      add_fixture(body, c, FixtureTag::Kind::Obstacle, index);
      break;
    }
    case Obstacle::Kind::Box: {
      b2PolygonShape p;
      p.SetAsBox(static_cast<float>(o.size.x() / 2), static_cast<float>(o.size.y() / 2),
                 b2Vec2(static_cast<float>(o.center.x()), static_cast<float>(o.center.y())),
                 static_cast<float>(o.angle_deg * kDegToRad));
      add_fixture(body, p, FixtureTag::Kind::Obstacle, index);
      break;
    }
    case Obstacle::Kind::Polygon: {
      // The validator guarantees a convex polygon of 3..8 vertices.
      b2Vec2 pts[b2_maxPolygonVertices];
      const int n = std::min<int>(static_cast<int>(o.points.size()), b2_maxPolygonVertices);
      for (int i = 0; i < n; ++i)
        pts[i].Set(static_cast<float>(o.points[i].x()), static_cast<float>(o.points[i].y()));
      b2PolygonShape p;
      p.Set(pts, n);
      add_fixture(body, p, FixtureTag::Kind::Obstacle, index);
      break;
    }
  }
}

namespace {

void add_walls(b2Body* body, const Bounds& b) {
  // Four boxes just outside the bounds: bottom, right, top, left.
  const float w = static_cast<float>(b.xmax - b.xmin), h = static_cast<float>(b.ymax - b.ymin);
  const float cx = static_cast<float>(b.xmin) + w / 2, cy = static_cast<float>(b.ymin) + h / 2;
  const float t = kWallThickness;
  const b2Vec2 centers[4] = {{cx, static_cast<float>(b.ymin) - t / 2},
                             {static_cast<float>(b.xmax) + t / 2, cy},
                             {cx, static_cast<float>(b.ymax) + t / 2},
                             {static_cast<float>(b.xmin) - t / 2, cy}};
  const b2Vec2 halves[4] = {
      {w / 2 + t, t / 2}, {t / 2, h / 2 + t}, {w / 2 + t, t / 2}, {t / 2, h / 2 + t}};
  for (int i = 0; i < 4; ++i) {
    b2PolygonShape p;
    p.SetAsBox(halves[i].x, halves[i].y, centers[i], 0.0f);
    add_fixture(body, p, FixtureTag::Kind::Wall, i);
  }
}

}  // namespace

FixtureTag fixture_tag(const b2Fixture* fixture) {
  const uintptr_t v = const_cast<b2Fixture*>(fixture)->GetUserData().pointer;
  return {static_cast<FixtureTag::Kind>(v & 3u), static_cast<int>(v >> 2)};
}

// Records every contact that begins touching and involves an agent.
class PhysicsWorld::ContactRecorder : public b2ContactListener {
 public:
  explicit ContactRecorder(std::vector<ContactEvent>& out) : out_(out) {}
  std::uint64_t step = 0;
  double time = 0;

  void BeginContact(b2Contact* contact) override {
    FixtureTag a = fixture_tag(contact->GetFixtureA());
    FixtureTag b = fixture_tag(contact->GetFixtureB());
    if (a.kind != FixtureTag::Kind::Agent) std::swap(a, b);
    if (a.kind != FixtureTag::Kind::Agent) return;
    ContactEvent ev;
    ev.step = step;
    ev.time = time;
    ev.agent = a.index;
    ev.other = b.index;
    ev.other_kind = b.kind == FixtureTag::Kind::Agent      ? ContactEvent::Other::Agent
                    : b.kind == FixtureTag::Kind::Obstacle ? ContactEvent::Other::Obstacle
                                                           : ContactEvent::Other::Wall;
    if (b.kind == FixtureTag::Kind::Agent && b.index < a.index) std::swap(ev.agent, ev.other);
    b2WorldManifold wm;
    contact->GetWorldManifold(&wm);
    ev.point =
        contact->GetManifold()->pointCount > 0 ? Vec2(wm.points[0].x, wm.points[0].y) : Vec2(0, 0);
    out_.push_back(ev);
  }

 private:
  std::vector<ContactEvent>& out_;
};

PhysicsWorld::PhysicsWorld(const Scene& scene)
    : world_(std::make_unique<b2World>(b2Vec2(0.0f, 0.0f))),
      recorder_(std::make_unique<ContactRecorder>(new_contacts_)),
      agent_radius_(scene.formations.front().formation.agent_radius) {
  world_->SetContactListener(recorder_.get());
  b2BodyDef sdef;
  sdef.type = b2_staticBody;
  static_body_ = world_->CreateBody(&sdef);
  // Moving obstacles are kinematic bodies of their own (moving_obstacles.cpp).
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i)
    if (!scene.obstacles[i].motion)
      add_obstacle(static_body_, scene.obstacles[i], static_cast<int>(i));
  moving_ = std::make_unique<MovingObstacles>(*world_, scene);
  if (scene.bounds) add_walls(static_body_, *scene.bounds);

  const std::vector<AgentSpec> agents = all_agents(scene);
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const AgentSpec& a = agents[i];
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position.Set(static_cast<float>(a.x), static_cast<float>(a.y));
    def.angle = static_cast<float>(a.theta_deg * kDegToRad);
    b2Body* body = world_->CreateBody(&def);
    b2CircleShape c;
    c.m_radius = static_cast<float>(agent_radius_);
    add_fixture(body, c, FixtureTag::Kind::Agent, static_cast<int>(i));
    agents_.push_back(body);
  }
  new_contacts_.reserve(16);
}

PhysicsWorld::~PhysicsWorld() = default;

Pose PhysicsWorld::agent_pose(int agent) const {
  const b2Body* b = agents_[agent];
  return {Vec2(b->GetPosition().x, b->GetPosition().y), b->GetAngle()};
}

void PhysicsWorld::set_command(int agent, const Command& u) {
  b2Body* b = agents_[agent];
  // The body's rotation holds cosf and sinf of its angle already (Box2D sets
  // it from the angle whenever either changes): no trigonometry per command.
  const b2Rot& q = b->GetTransform().q;
  const float v = static_cast<float>(u.v);
  b->SetLinearVelocity(b2Vec2(v * q.c, v * q.s));
  b->SetAngularVelocity(static_cast<float>(u.w));
}

void PhysicsWorld::step(double dt, std::uint64_t step_index, double time_after) {
  new_contacts_.clear();
  recorder_->step = step_index;
  recorder_->time = time_after;
  moving_->drive(time_after, dt);
  world_->Step(static_cast<float>(dt), 8, 3);
}

void PhysicsWorld::obstacle_shifts(std::vector<ObstacleShift>& out) const { moving_->shifts(out); }

double PhysicsWorld::clearance(int agent, double upto) const {
  const b2Body* body = agents_[agent];
  const b2Fixture* agent_fixture = body->GetFixtureList();
  const b2Vec2 c = body->GetPosition();
  const float reach = static_cast<float>(agent_radius_ + upto);

  struct Query : b2QueryCallback {
    std::vector<b2Fixture*>* hits;
    bool ReportFixture(b2Fixture* f) override {
      const FixtureTag t = fixture_tag(f);
      if (t.kind != FixtureTag::Kind::Agent) hits->push_back(f);
      return true;
    }
  };
  thread_local std::vector<b2Fixture*> hits;
  hits.clear();
  Query q;
  q.hits = &hits;
  b2AABB box;
  box.lowerBound = c - b2Vec2(reach, reach);
  box.upperBound = c + b2Vec2(reach, reach);
  world_->QueryAABB(&q, box);

  double best = upto;
  for (const b2Fixture* f : hits) {
    b2DistanceInput in;
    in.proxyA.Set(agent_fixture->GetShape(), 0);
    in.proxyB.Set(f->GetShape(), 0);
    in.transformA = body->GetTransform();
    in.transformB = f->GetBody()->GetTransform();
    in.useRadii = false;  // core shapes: a polygon's core is its exact outline
    b2SimplexCache cache;
    cache.count = 0;
    b2DistanceOutput out;
    b2Distance(&out, &cache, &in);
    // Subtract the real radii only: a polygon's m_radius is Box2D's collision
    // skin (b2_polygonRadius), not part of the obstacle.
    const b2Shape* shape = f->GetShape();
    const double obstacle_radius =
        shape->GetType() == b2Shape::e_circle ? static_cast<double>(shape->m_radius) : 0.0;
    best = std::min(best, static_cast<double>(out.distance) - agent_radius_ - obstacle_radius);
  }
  return std::max(best, 0.0);
}

}  // namespace formsim
