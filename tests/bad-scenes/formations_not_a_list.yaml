# expect: 15 formations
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
formations: {agents: []}
obstacles: []
