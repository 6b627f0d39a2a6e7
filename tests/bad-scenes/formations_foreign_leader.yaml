# expect: 28 formations[1].agents[1].leader
version: 1
name: multi-crossing
time: {dt: 0.01, duration: 70, seed: 1}
bounds: [0, 0, 300, 260]
formation:
  spacing: 20
  epsilon: 3
  offset: 1
  agent_radius: 1.8
  max_speed: 10
  max_turn_rate_deg: 300
  gains: {k1: 1, k2: 1}
  settle_time: 5
formations:
  - agents:
      - {id: A1, role: leader, pose: [22.3, 130, 0]}
      - {id: A2, role: sbc, leader: A1, pose: [5, 140, 0]}
      - {id: A3, role: ssc, leaders: [A1, A2], pose: [5, 120, 0]}
    leader:
      speed: 5
      goal: [260, 130]
      goal_tolerance: 2
      planner: free_region
      sensor: {range: 60, rays: 90, rate_hz: 10}
  - agents:
      - {id: B1, role: leader, pose: [140, 22.3, 90]}
      - {id: B2, role: sbc, leader: A1, pose: [130, 5, 90]}
      - {id: B3, role: ssc, leaders: [B1, B2], pose: [150, 5, 90]}
    leader:
      speed: 5
      goal: [140, 240]
      goal_tolerance: 2
      planner: free_region
      sensor: {range: 60, rays: 90, rate_hz: 10}
obstacles: []
expect: {contacts: 0, reached_goal: true}
