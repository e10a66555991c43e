window_height: 4
window_width: 2
b: 1.5
weights: [0.1, -0.2, 0.3]
