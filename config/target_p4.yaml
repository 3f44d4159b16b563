# The paper's target with four of its five features: the frame's three and the one standing
# 31 mm above them (offline studies of p = 4 only). Units: m.
features:
  - {label: 1, position: [0.06334, 0.0, 0.0], dot_diameter: 0.0060}
  - {label: 3, position: [0.03259, -0.00206, 0.03084], dot_diameter: 0.0110}
  - {label: 4, position: [0.02508, 0.03757, 0.0], dot_diameter: 0.0080}
  - {label: 5, position: [0.0, 0.0, 0.0], dot_diameter: 0.0090}
frame: {origin: 5, axis: 1, plane: 4}
