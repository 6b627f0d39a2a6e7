version: 1
name: cluttered
time: {dt: 0.01, duration: 240, seed: 1}
bounds: [0, 0, 420, 260]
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
  - {id: A1, role: leader, pose: [22.3, 130, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [5, 140, 0]}
  - {id: A3, role: ssc, leaders: [A1, A2], pose: [5, 120, 0]}
leader:
  speed: 5
  goal: [400, 130]
  goal_tolerance: 2
  planner: free_region
  sensor: {range: 60, rays: 90, rate_hz: 10}
obstacles:
  - circle: {center: [208.1, 144.1], radius: 6.2}
  - box: {center: [92.4, 83.6], size: [4.6, 4.6], angle_deg: 75}
  - circle: {center: [266.9, 152.5], radius: 4.4}
  - box: {center: [330.6, 26.9], size: [4.4, 4.4], angle_deg: 60}
  - circle: {center: [334.1, 134.5], radius: 5.2}
  - box: {center: [384.2, 247], size: [8.3, 8.3], angle_deg: 30}
  - circle: {center: [243.9, 37.5], radius: 3.4}
  - circle: {center: [83.6, 16], radius: 5.4}
  - circle: {center: [291, 111.1], radius: 5}
  - circle: {center: [105.5, 178.9], radius: 3}
  - circle: {center: [226.4, 244.5], radius: 5.7}
  - box: {center: [62.2, 216], size: [9, 9], angle_deg: 0}
  - circle: {center: [168.3, 81.9], radius: 3.3}
  - box: {center: [326.2, 70.9], size: [5.1, 5.1], angle_deg: 60}
  - box: {center: [125.5, 236.2], size: [8.5, 8.5], angle_deg: 45}
  - circle: {center: [357.5, 188.8], radius: 3.2}
  - box: {center: [142.4, 23], size: [5.6, 5.6], angle_deg: 15}
  - box: {center: [168.9, 185], size: [6.8, 6.8], angle_deg: 60}
  - box: {center: [288.4, 239.2], size: [4.3, 4.3], angle_deg: 45}
  - circle: {center: [338.9, 234.8], radius: 3.1}
  - box: {center: [379.8, 39.2], size: [4.7, 4.7], angle_deg: 75}
  - circle: {center: [126.4, 124.1], radius: 3.6}
  - box: {center: [283.3, 16.2], size: [5.2, 5.2], angle_deg: 30}
  - circle: {center: [302.5, 195.6], radius: 5.9}
  - circle: {center: [230.5, 192.5], radius: 4.4}
  - circle: {center: [274.4, 68.1], radius: 3}
  - circle: {center: [67.7, 129.1], radius: 4.5}
  - box: {center: [199.1, 30.1], size: [4.4, 4.4], angle_deg: 75}
  - box: {center: [352.1, 92.9], size: [8.1, 8.1], angle_deg: 30}
  - circle: {center: [237.7, 105], radius: 3.8}
  - box: {center: [176.2, 241.5], size: [6, 6], angle_deg: 75}
  - box: {center: [391.7, 182.5], size: [4.3, 4.3], angle_deg: 60}
expect:
  contacts: 0
  reached_goal: true
  max_formation_error_rms: 0.03
  max_time_to_goal: 120
