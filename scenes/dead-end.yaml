version: 1
name: dead-end
time: {dt: 0.01, duration: 120, seed: 1}
bounds: [0, 0, 300, 220]
formation:
  spacing: 20
  epsilon: 3
  offset: 1.0
  agent_radius: 1.8
  max_speed: 10
  max_turn_rate_deg: 300
  gains: {k1: 1.0, k2: 1.0}
  settle_time: 5
agents:
  - {id: A1, role: leader, pose: [22.3, 110, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [5, 120, 0]}
  - {id: A3, role: ssc, leaders: [A1, A2], pose: [5, 100, 0]}
leader:
  speed: 5
  goal: [280, 110]
  goal_tolerance: 2
  planner: free_region
  sensor: {range: 100, rays: 120, rate_hz: 10}
obstacles:
  - box: {center: [160, 142], size: [44, 4], angle_deg: 0}
  - box: {center: [160, 78], size: [44, 4], angle_deg: 0}
  - box: {center: [180, 110], size: [4, 60], angle_deg: 0}
expect: {contacts: 0, reached_goal: true, max_formation_error_rms: 0.03, max_time_to_goal: 80}
