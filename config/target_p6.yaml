# The paper's target with a sixth feature 12 mm above the plate on the far side of the
# others (offline studies of p = 6 only: its dot size is not chosen for the dot tracker's
# labelling by size). Units: m.
features:
  - {label: 1, position: [0.06334, 0.0, 0.0], dot_diameter: 0.0060}
  - {label: 2, position: [0.06017, 0.015, -0.01171], dot_diameter: 0.0070}
  - {label: 3, position: [0.03259, -0.00206, 0.03084], dot_diameter: 0.0110}
  - {label: 4, position: [0.02508, 0.03757, 0.0], dot_diameter: 0.0080}
  - {label: 5, position: [0.0, 0.0, 0.0], dot_diameter: 0.0090}
  - {label: 6, position: [0.00500, 0.03200, 0.01200], dot_diameter: 0.0100}
frame: {origin: 5, axis: 1, plane: 4}
