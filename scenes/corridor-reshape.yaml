# A corridor 18 wide and 80 long through a block that fills the arena from
# wall to wall: the leader fits (2 (r + eps) = 9.6), the triangle does not
# (29.6 wide), and there is no way round. With formation.reshape: column the
# followers fall in behind the leader one by one, the column passes and the
# triangle re-forms after (docs/design.md §4.6); rigid, the route layer
# finds no way and the run ends as unreachable.
version: 1
name: corridor-reshape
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
  reshape: column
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
  # the block from x = 110 to 190, the corridor y in [101, 119]
  - box: {center: [150, 50.5], size: [80, 101]}
  - box: {center: [150, 169.5], size: [80, 101]}
expect:
  contacts: 0
  reached_goal: true
  outcome: reached
  circle_region:
    reached_goal: false
    reason: "the circle about the column's slots is 49.6 across: it never fits the 18-wide corridor"
  paper_test:
    reached_goal: false
    reason: "under eq. (7) the leader does not line up with the corridor's mouth: it circles before the block until duration"
