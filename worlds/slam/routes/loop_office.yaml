description: Once round the block of loop_office along the corridor's centre line, anticlockwise, back to the start (64 m)
waypoints: [[20.5, 1.5], [20.5, 14.5], [1.5, 14.5], [1.5, 1.5]]
