# A diamond of four: two equilateral triangles of side 20 sharing
# the A2-A3 edge, the leader in front and A4 at the back holding its
# separations from A2 and A3 (SSC).
version: 1
name: formation-diamond
time: {dt: 0.01, duration: 60, seed: 1}
bounds: [0, 0, 300, 200]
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
  - {id: A1, role: leader, pose: [50, 100, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [32.68, 110, 0]}
  - {id: A3, role: ssc, leaders: [A1, A2], pose: [32.68, 90, 0]}
  - {id: A4, role: ssc, leaders: [A2, A3], pose: [15.36, 100, 0]}
leader:
  speed: 5
  goal: [260, 100]
  goal_tolerance: 2
  planner: free_region
  sensor: {range: 60, rays: 90, rate_hz: 10}
  free_region_test: exact
  free_region_shape: rectangle
obstacles:
  - circle: {center: [110, 112], radius: 6}
  - box: {center: [195, 114], size: [10, 16], angle_deg: 20}
expect: {contacts: 0, reached_goal: true, max_formation_error_rms: 0.02, max_time_to_goal: 50}
