# A wall across the way with one door: the leader fits through it (14 wide
# against the leader's 2 (r + eps) = 9.6), the formation (29.6 wide) does
# not. Table 1 alone heads for the door, the direction of the goal; the route
# layer plans on the leader's map for the formation's width and goes round
# the wall's end instead (docs/design.md §4.5).
version: 1
name: wall-door
time: {dt: 0.01, duration: 150, seed: 1}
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
agents:
  - {id: A1, role: leader, pose: [22.3, 110, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [5, 120, 0]}
  - {id: A3, role: ssc, leaders: [A1, A2], pose: [5, 100, 0]}
leader:
  speed: 5
  goal: [270, 110]
  goal_tolerance: 2
  planner: free_region
  sensor: {range: 60, rays: 90, rate_hz: 10}
  route: grid
obstacles:
  # the wall at x = 140 from y = 45 to y = 175, the door y in [103, 117]
  - box: {center: [140, 74], size: [4, 58]}
  - box: {center: [140, 146], size: [4, 58]}
expect:
  contacts: 0
  reached_goal: true
  outcome: reached
