# A column of four, 12 apart. Every SSC follower would be collinear
# with its leaders, so the column is a chain of SBC followers, each behind
# the one ahead. Its free region is one lane wide, and it threads a gap the
# paper's triangle could not.
# The oracle sensor model: with the points model the gap's edges are mapped
# a little into the gap, the leader's heading flickers at its mouth, and the
# chain of SBC followers swings into the wall (docs/design.md).
version: 1
name: formation-column
time: {dt: 0.01, duration: 60, seed: 1}
bounds: [0, 0, 300, 200]
formation:
  spacing: 12
  epsilon: 3
  offset: 1
  agent_radius: 1.8
  max_speed: 10
  max_turn_rate_deg: 300
  gains: {k1: 1, k2: 1}
  settle_time: 5
agents:
  - {id: A1, role: leader, pose: [50, 100, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [38, 100, 0]}
  - {id: A3, role: sbc, leader: A2, pose: [26, 100, 0]}
  - {id: A4, role: sbc, leader: A3, pose: [14, 100, 0]}
leader:
  speed: 5
  goal: [260, 100]
  goal_tolerance: 2
  planner: free_region
  sensor: {range: 60, rays: 90, rate_hz: 10, model: oracle}
  free_region_test: exact
  free_region_shape: rectangle
obstacles:
  - box: {center: [140, 70], size: [8, 44], angle_deg: 0}
  - box: {center: [140, 130], size: [8, 44], angle_deg: 0}
expect:
  contacts: 0
  reached_goal: true
  max_formation_error_rms: 0.01
  max_time_to_goal: 46
  circle_region:
    reached_goal: false
    reason: "the circle about a column is as wide as the column is long, wider than the gap"
