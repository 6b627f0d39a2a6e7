# expect: 13 agents[3].leaders
version: 1
name: bad
time: {dt: 0.01, duration: 10}
bounds: [0, 0, 100, 100]
formation:
  spacing: 12
  epsilon: 3
agents:
  - {id: A1, role: leader, pose: [40, 50, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [28, 50, 0]}
  - {id: A3, role: sbc, leader: A2, pose: [16, 52, 0]}
  - {id: A4, role: ssc, leaders: [A2, A3], pose: [4, 58, 0]}
leader:
  goal: [90, 50]
  sensor: {range: 60, rays: 90}
obstacles:
  - circle: {center: [60, 70], radius: 5}
