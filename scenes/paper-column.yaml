# The paper's scene with formation.reshape: column (docs/design.md §4.6):
# the route finds the way through the gates that the triangle cannot take
# whole, the followers fall in behind the leader for it and the triangle
# re-forms after, on a shorter path than the rigid formation's way over
# the gates.
version: 1
name: paper-column
time: {dt: 0.01, duration: 120, seed: 1}
bounds: [0, 0, 300, 220]
formation:
  spacing: 20
  epsilon: 3
  offset: 1
  agent_radius: 1.8
  max_speed: 10
  max_turn_rate_deg: 300
  gains: {k1: 1, k2: 1}
  settle_time: 5
  reshape: column
  # going round whole is about 17% longer than the way through the gates
  reshape_gain: 0.05
agents:
  - {id: A1, role: leader, pose: [22.3, 110, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [5, 120, 0]}
  - {id: A3, role: ssc, leaders: [A1, A2], pose: [5, 100, 0]}
leader:
  speed: 5
  goal: [280, 110]
  goal_tolerance: 2
  planner: free_region
  sensor: {range: 60, rays: 90, rate_hz: 10}
  free_region_test: exact
  free_region_shape: rectangle
  route: grid
obstacles:
  # gate 1 at x = 80: gap y in [103, 117]
  - circle: {center: [80, 121], radius: 4}
  - circle: {center: [80, 99], radius: 4}
  # gate 2 at x = 140: rotated boxes, gap y in ~[100.6, 116.0]
  - box: {center: [140, 124], size: [10, 14], angle_deg: 15}
  - box: {center: [140, 94], size: [8, 12], angle_deg: -10}
  # gate 3 at x = 200: polygons, gap y in [103, 117]
  - polygon: {points: [[195, 117], [210, 117], [206, 130], [197, 128]]}
  - polygon: {points: [[198, 103], [200, 92], [212, 96], [210, 103]]}
  # a lone post at x = 240 in the left follower's lane (y = 120)
  - circle: {center: [240, 124], radius: 5}
expect:
  contacts: 0
  reached_goal: true
  outcome: reached
  max_time_to_goal: 75
  circle_region:
    reached_goal: false
    reason: "the circle about the column goes round the gates by the top; before the goal, which then lies inside its turning circle, the leader turns in place and arrives after duration"
