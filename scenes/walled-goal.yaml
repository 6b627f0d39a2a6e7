# A goal walled in on every side: no way in for the formation or anyone.
# The leader learns so only by looking: the back of the enclosure is hidden
# behind its front until the route has led round it. The route layer then
# finds no route on its own map and says the goal is unreachable, ending
# the run early instead of wandering until `duration` (docs/design.md §4.5).
version: 1
name: walled-goal
time: {dt: 0.01, duration: 200, seed: 1}
bounds: [0, 0, 320, 240]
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
  - {id: A1, role: leader, pose: [22.3, 120, 0]}
  - {id: A2, role: sbc, leader: A1, pose: [5, 130, 0]}
  - {id: A3, role: ssc, leaders: [A1, A2], pose: [5, 110, 0]}
leader:
  speed: 5
  goal: [200, 120]
  goal_tolerance: 2
  planner: free_region
  sensor: {range: 60, rays: 90, rate_hz: 10}
  route: grid
  # Stuck for 8 s (not the default 10) counts as a dead end here.
  stall_time: 8
obstacles:
  # a square enclosure of side 40 about the goal
  - box: {center: [180, 120], size: [4, 44]}
  - box: {center: [220, 120], size: [4, 44]}
  - box: {center: [200, 140], size: [44, 4]}
  - box: {center: [200, 100], size: [44, 4]}
expect:
  contacts: 0
  reached_goal: false
  outcome: unreachable
