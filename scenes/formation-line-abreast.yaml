# Line abreast: three agents side by side, 15 apart, the leader in
# the middle and one SBC follower on each flank (an SSC follower would be
# collinear with its leaders here, which the validator refuses). The free
# region is the slots' bounding box: wide and shallow.
version: 1
name: formation-line-abreast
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
  - {id: A1, role: leader, pose: [20, 100, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [20, 115, 0]}
  - {id: A3, role: sbc, leader: A1, pose: [20, 85, 0]}
leader:
  speed: 5
  goal: [260, 100]
  goal_tolerance: 2
  planner: free_region
  sensor: {range: 60, rays: 90, rate_hz: 10}
  free_region_test: exact
  free_region_shape: rectangle
obstacles:
  - circle: {center: [100, 110], radius: 6}
  - box: {center: [185, 116], size: [10, 20], angle_deg: 0}
expect: {contacts: 0, reached_goal: true, max_formation_error_rms: 0.01, max_time_to_goal: 54}
