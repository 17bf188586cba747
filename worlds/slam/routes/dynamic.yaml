description: dynamic's room round its walls, 0.8 m from them, clockwise so the walking person is elsewhere when the robot crosses its path, and back to the start (19.6 m)
waypoints: [[0.8, 5.2], [6.2, 5.2], [6.2, 0.8], [0.8, 0.8], [0.8, 3.0]]
