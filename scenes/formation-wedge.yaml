# A wedge of five: the paper's triangle with a second rank, side
# d = 15. A2 follows the leader by SBC; A3, A4 and A5 hold two separations
# each (SSC), never from two agents in a line with them.
version: 1
name: formation-wedge
time: {dt: 0.01, duration: 60, seed: 1}
bounds: [0, 0, 300, 200]
formation:
  spacing: 15
  epsilon: 3
  offset: 1
  agent_radius: 1.8
  max_speed: 10
  max_turn_rate_deg: 300
  gains: {k1: 1, k2: 1}
  settle_time: 5
agents:
  - {id: A1, role: leader, pose: [40, 100, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [27.01, 107.5, 0]}
  - {id: A3, role: ssc, leaders: [A1, A2], pose: [27.01, 92.5, 0]}
  - {id: A4, role: ssc, leaders: [A2, A3], pose: [14.02, 115, 0]}
  - {id: A5, role: ssc, leaders: [A3, A2], pose: [14.02, 85, 0]}
leader:
  speed: 5
  goal: [260, 100]
  goal_tolerance: 2
  planner: free_region
  sensor: {range: 60, rays: 90, rate_hz: 10}
  free_region_test: exact
  free_region_shape: rectangle
obstacles:
  - circle: {center: [110, 106], radius: 6}
  - polygon: {points: [[185, 88], [198, 88], [195, 100], [187, 99]]}
expect:
  contacts: 0
  reached_goal: true
  max_formation_error_rms: 0.03
  max_time_to_goal: 54
