# A wall across the whole arena with one door, 22 wide: the leader fits
# (2 (r + eps) = 9.6), the triangle does not (29.6 wide), and there is no way
# round. With formation.reshape: scale the formation shrinks to pass (its
# spacing down to 7: 16.6 wide) and grows back after (docs/design.md §4.6);
# rigid, the route layer finds no way and the run ends as unreachable.
version: 1
name: door-reshape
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
  reshape: scale
  min_spacing: 7
  reshape_gain: 0.2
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
  # the wall at x = 140, from the bottom bound to the top, the door y in [99, 121]
  - box: {center: [140, 49.5], size: [4, 99]}
  - box: {center: [140, 170.5], size: [4, 99]}
expect:
  contacts: 0
  reached_goal: true
  outcome: reached
  circle_region:
    reached_goal: false
    reason: "the circle about the shrunk slots is 18.9 across: with the switch margin, 0.5 is left either side of the 22-wide door, and Table 1 does not line up for it"
