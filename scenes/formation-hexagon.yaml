# A hexagon of seven: a regular hexagon of side 12 with an agent at
# its centre, the leader at the front vertex. Every follower after A2 holds
# two separations (SSC) from agents ahead of it or beside it.
version: 1
name: formation-hexagon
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
  - {id: A2, role: sbc, leader: A1, pose: [44, 110.392, 0]}
  - {id: A3, role: ssc, leaders: [A1, A2], pose: [44, 89.608, 0]}
  - {id: A4, role: ssc, leaders: [A2, A3], pose: [38, 100, 0]}
  - {id: A5, role: ssc, leaders: [A2, A4], pose: [32, 110.392, 0]}
  - {id: A6, role: ssc, leaders: [A3, A4], pose: [32, 89.608, 0]}
  - {id: A7, role: ssc, leaders: [A5, A6], pose: [26, 100, 0]}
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
  - box: {center: [190, 90], size: [10, 16], angle_deg: -15}
expect: {contacts: 0, reached_goal: true, max_formation_error_rms: 0.04, max_time_to_goal: 50}
