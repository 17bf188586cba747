description: two_static's room round its walls, 0.8 m from them, and back to the start (17.6 m)
waypoints: [[0.8, 0.8], [5.2, 0.8], [5.2, 5.2], [0.8, 5.2], [0.8, 3.0]]
