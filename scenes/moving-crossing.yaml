# A moving obstacle: a disk crossing the paper triangle's track at 3 units/s,
# timed to reach the track as the formation does. The leader senses it like
# any obstacle, estimates its velocity from successive scans and keeps the
# free region out of where the disk will be when the formation could meet it.
# From its returns alone (the points model) the disk's speed is told from
# zero only once it is near: the formation stops short of the disk's line
# and crosses behind it. With the oracle model it turns early and crosses
# ahead of it.
version: 1
name: moving-crossing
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
  - circle: {center: [130, 40], radius: 6}
    motion: {velocity: [0, 3]}
expect: {contacts: 0, reached_goal: true}
