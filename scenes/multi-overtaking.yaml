# The oracle sensor model: with the points model the fast formation's
# estimates of the slow one's agents, seen close as it passes them, waver;
# it swings wide past its own goal and circles back (docs/limits.md).
# Several formations: a faster formation (leader.speed 6) behind a
# slower one (3) on the same line. The faster leader sees the slower
# formation as a moving thing ahead, passes it to one side and goes on.
version: 1
name: multi-overtaking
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
      - {id: S1, role: leader, pose: [82.3, 110, 0]}
      - {id: S2, role: sbc, leader: S1, pose: [65, 120, 0]}
      - {id: S3, role: ssc, leaders: [S1, S2], pose: [65, 100, 0]}
    leader:
      speed: 3
      goal: [240, 120]
      goal_tolerance: 2
      planner: free_region
      sensor: {range: 60, rays: 90, rate_hz: 10, model: oracle}
  - agents:
      - {id: F1, role: leader, pose: [22.3, 110, 0]}
      - {id: F2, role: sbc, leader: F1, pose: [5, 120, 0]}
      - {id: F3, role: ssc, leaders: [F1, F2], pose: [5, 100, 0]}
    leader:
      speed: 6
      goal: [280, 110]
      goal_tolerance: 2
      planner: free_region
      sensor: {range: 60, rays: 90, rate_hz: 10, model: oracle}
obstacles: []
expect:
  contacts: 0
  reached_goal: true
  max_formation_error_rms: 0.05
  max_time_to_goal: 66
