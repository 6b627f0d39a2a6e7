# expect: 15 leader.nearer_heading_deg
version: 1
name: bad
time: {dt: 0.01, duration: 10}
bounds: [0, 0, 100, 100]
formation:
  spacing: 20
  epsilon: 3
agents:
  - {id: A1, role: leader, pose: [30, 50, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [13, 60, 0]}
  - {id: A3, role: ssc, leaders: [A1, A2], pose: [13, 40, 0]}
leader:
  goal: [90, 50]
  nearer_heading_deg: 200
obstacles:
  - circle: {center: [60, 50], radius: 5}
