# Several formations: two paper triangles whose straight routes
# cross at right angles, A's reaching the crossing some 12 s before B's.
# Each leader senses the other formation's agents as moving things and
# keeps its free region out of where it predicts them. (Timed to arrive
# together, the two reactive planners dodge the same way and drift side by
# side for a long time: there is no right-of-way rule yet.)
version: 1
name: multi-crossing
time: {dt: 0.01, duration: 70, seed: 1}
bounds: [0, 0, 300, 300]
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
      - {id: A1, role: leader, pose: [22.3, 200, 0]}
      - {id: A2, role: sbc, leader: A1, pose: [5, 210, 0]}
      - {id: A3, role: ssc, leaders: [A1, A2], pose: [5, 190, 0]}
    leader:
      speed: 5
      goal: [260, 200]
      goal_tolerance: 2
      planner: free_region
      sensor: {range: 60, rays: 90, rate_hz: 10}
  - agents:
      - {id: B1, role: leader, pose: [140, 22.3, 90]}
      - {id: B2, role: sbc, leader: B1, pose: [130, 5, 90]}
      - {id: B3, role: ssc, leaders: [B1, B2], pose: [150, 5, 90]}
    leader:
      speed: 5
      goal: [140, 280]
      goal_tolerance: 2
      planner: free_region
      sensor: {range: 60, rays: 90, rate_hz: 10}
obstacles: []
expect: {contacts: 0, reached_goal: true, max_formation_error_rms: 0.05, max_time_to_goal: 60}
