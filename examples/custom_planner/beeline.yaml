# The custom planner example's scene: the paper's triangle on open ground,
# its leader driven by `beeline` (beeline_planner.cpp) at half its speed.
version: 1
name: beeline
time: {dt: 0.01, duration: 10, seed: 1}
formation:
  spacing: 20
  epsilon: 3
  agent_radius: 1.8
  max_speed: 10
agents:
  - {id: A1, role: leader, pose: [22.3, 110, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [5, 120, 0]}
  - {id: A3, role: ssc, leaders: [A1, A2], pose: [5, 100, 0]}
leader:
  speed: 5
  goal: [300, 150]
  planner: beeline
  planner_options: {speed_share: 0.5}
