version: 1
name: corridor
time: {dt: 0.01, duration: 120, seed: 1}
bounds: [0, 0, 260, 220]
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
  - {id: A1, role: leader, pose: [22.3, 45, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [5, 55, 0]}
  - {id: A3, role: ssc, leaders: [A1, A2], pose: [5, 35, 0]}
leader:
  speed: 5
  goal: [222, 200]
  goal_tolerance: 2
  planner: free_region
  sensor: {range: 60, rays: 90, rate_hz: 10}
obstacles:
  - box: {center: [120, 12], size: [250, 4], angle_deg: 0}
  - box: {center: [95, 78], size: [190, 4], angle_deg: 0}
  - box: {center: [252, 110], size: [4, 220], angle_deg: 0}
  - box: {center: [188, 150], size: [4, 140], angle_deg: 0}
expect:
  contacts: 0
  reached_goal: true
  max_formation_error_rms: 0.03
  max_time_to_goal: 85
