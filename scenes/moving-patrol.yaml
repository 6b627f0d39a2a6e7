# Moving obstacles on waypoints: a box and then a disk patrol up
# and down across the paper triangle's track, out of step. The
# leader knows nothing of their paths: it sees each one with its rays,
# estimates its velocity from successive scans and keeps the free region out
# of where that velocity takes it in the next few seconds.
version: 1
name: moving-patrol
time: {dt: 0.01, duration: 60, seed: 1}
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
  goal: [260, 110]
  goal_tolerance: 2
  planner: free_region
  sensor: {range: 60, rays: 90, rate_hz: 10}
  free_region_test: exact
  free_region_shape: rectangle
obstacles:
  - box: {center: [110, 170], size: [10, 10]}
    motion: {waypoints: [[110, 50]], speed: 4, loop: true}
  - circle: {center: [200, 40], radius: 6}
    motion: {waypoints: [[200, 180]], speed: 3, loop: true}
expect: {contacts: 0, reached_goal: true}
