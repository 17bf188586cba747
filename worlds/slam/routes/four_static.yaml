description: four_static's room round its walls, 0.7 m from them, and back to the start (18.4 m)
waypoints: [[5.3, 0.7], [5.3, 5.3], [0.7, 5.3], [0.7, 0.8]]
