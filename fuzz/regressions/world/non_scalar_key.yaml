name: x
room: {[3, 2]: 1}
