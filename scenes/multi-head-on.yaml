# Several formations: two paper triangles on one line driving at
# each other. Each sees the other as a moving thing coming straight on and
# steps aside in time.
version: 1
name: multi-head-on
time: {dt: 0.01, duration: 70, seed: 1}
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
formations:
  - agents:
      - {id: A1, role: leader, pose: [22.3, 110, 0]}
      - {id: A2, role: sbc, leader: A1, pose: [5, 120, 0]}
      - {id: A3, role: ssc, leaders: [A1, A2], pose: [5, 100, 0]}
    leader:
      speed: 5
      goal: [260, 110]
      goal_tolerance: 2
      planner: free_region
      sensor: {range: 60, rays: 90, rate_hz: 10}
  - agents:
      - {id: B1, role: leader, pose: [277.7, 110, 180]}
      - {id: B2, role: sbc, leader: B1, pose: [295, 100, 180]}
      - {id: B3, role: ssc, leaders: [B1, B2], pose: [295, 120, 180]}
    leader:
      speed: 5
      goal: [40, 110]
      goal_tolerance: 2
      planner: free_region
      sensor: {range: 60, rays: 90, rate_hz: 10}
obstacles: []
expect:
  contacts: 0
  reached_goal: true
  max_formation_error_rms: 0.05
  max_time_to_goal: 72

