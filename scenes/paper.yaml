# The paper's scene (docs/design.md §2): the AmigoBot triangle of side 20 heading
# +x from (22.3, 110). The paper does not give its obstacle layout (Figure 4);
# this is a reconstruction: gates across y = 110 between x = 60 and x = 250
# that a single disk (radius 1.8, clearance 3) passes straight through, but
# that the 20-wide triangle cannot. To be tuned against Figures 5 and 6.
version: 1
name: paper-figure-4
time: {dt: 0.01, duration: 120, seed: 1}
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
  goal: [280, 110]
  goal_tolerance: 2
  planner: free_region
  sensor: {range: 60, rays: 90, rate_hz: 10}
  free_region_test: exact
  free_region_shape: rectangle
obstacles:
  # gate 1 at x = 80: gap y in [103, 117]
  - circle: {center: [80, 121], radius: 4}
  - circle: {center: [80, 99], radius: 4}
  # gate 2 at x = 140: rotated boxes, gap y in ~[100.6, 116.0]
  - box: {center: [140, 124], size: [10, 14], angle_deg: 15}
  - box: {center: [140, 94], size: [8, 12], angle_deg: -10}
  # gate 3 at x = 200: polygons, gap y in [103, 117]
  - polygon: {points: [[195, 117], [210, 117], [206, 130], [197, 128]]}
  - polygon: {points: [[198, 103], [200, 92], [212, 96], [210, 103]]}
  # a lone post at x = 240 in the left follower's lane (y = 120)
  - circle: {center: [240, 124], radius: 5}
expect:
  contacts: 0
  reached_goal: true
  max_formation_error_rms: 0.03
  max_time_to_goal: 75
