name: minimal
room: {width_m: 4, height_m: 3}
robot: {start: [1, 1, 0]}
goal: {position: [3, 2]}
obstacles:
  - {type: polygon, points: [[2, 0.5], [2.5, 0.5], [2.2, 1.0]]}
  - {type: person, path: [[0.5, 2.5], [3.5, 2.5]], mode: loop, behavior: social}
